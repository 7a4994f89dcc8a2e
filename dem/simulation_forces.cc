// The force evaluation of the DEM step: the pair loop (dry or lubricated), flat walls, body forces
// (gravity, optional drag) and the per-thread reduction. See simulation.h.

#include "dem/simulation.h"

#include "dem/dry_pair_batch.h"
#include "dem/lubricated_pair_batch.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace viscol::dem
{
namespace
{
// Exact lubrication: the sweep holds its pairs' impulse factors while the fastest relative gap
// change |v_n| / gap x steps x dt stays below this (lubrication_sweep).
constexpr double exact_hold_accuracy = 0.01;
/// Contact + lubrication of one listed pair. Returns false when the pair does not interact.
/// F_c: contact force on i; F_l: lubrication force on i; torque_arm_force: n x (tangential
/// forces), the torques being -a_i (n x F_t) on i and -a_j (n x F_t) on j with the lever arms
/// a_i = R_i - overlap/2 (a_i + a_j = |x_i - x_j|: angular momentum is conserved exactly).
struct PairInput
{
  Vec3 d;            // x_i - x_j (image)
  double r2;
  double ri, rj;
  Vec3 vi, vj, wi, wj;
  double k_n, eta_n;  // per-pair constants (cached at rebuild)
  const LubricationPairConstants* lub = nullptr;  // with lubrication: cached at rebuild
};

struct PairOutput
{
  Vec3 fc, fl, n_cross_ft;
  double ai, aj, overlap;
  LubricationCoefficients lub;  // with lubrication
};

template <bool Lubricated, bool Tangential = true>
[[gnu::always_inline]] inline void pair_interaction(const PairInput& in, const HertzMindlinCoefficients& hm,
                             const Lubrication& lub, double dt, double& hx, double& hy,
                             double& hz, PairOutput& out)
{
  const double rs = in.ri + in.rj;
  const double dist = std::sqrt(in.r2);
  const Vec3 n = (1.0 / dist) * in.d;
  const double overlap = rs - dist;
  out.overlap = overlap;
  out.ai = in.ri - 0.5 * overlap;
  out.aj = in.rj - 0.5 * overlap;
  const Vec3 v = in.vi - in.vj - cross(out.ai * in.wi + out.aj * in.wj, n);
  const double vn = dot(v, n);
  const Vec3 vt = v - vn * n;
  Vec3 ft;
  if (overlap > 0)
  {
    const HertzMindlinPair pc = hertz_mindlin_pair_from(hm, in.k_n, in.eta_n);
    const double sd = std::sqrt(overlap);
    const double fn = hertz_tsuji_normal(pc, overlap, sd, -vn, hm.clip);
    Vec3 xi{hx, hy, hz};
    ft = mindlin_tangential(pc, hm, xi, n, vt, sd, fn, dt);
    hx = xi.x;
    hy = xi.y;
    hz = xi.z;
    out.fc = fn * n + ft;
  }
  else
  {
    if (hx != 0 || hy != 0 || hz != 0)
      hx = hy = hz = 0;
    out.fc = {};
  }
  if constexpr (Lubricated)
  {
    // From the pair's cached constants (no library log; the caller has checked gap < gap_max);
    // in contact the gap is clamped to gap_min, whose coefficients are cached too (the same
    // numbers: lubrication_coefficients_cached at gap_min).
    LubricationCoefficients c;
    if (overlap > 0)
      c = {in.lub->normal_at_min, in.lub->tangential_at_min};
    else
      c = lubrication_coefficients_cached(*in.lub, lub.gap_min, -overlap, Tangential,
                                          lub.tangential_G_f);
    if constexpr (!Tangential)
      c.tangential = 0;
    out.lub = c;
    const Vec3 flt = -c.tangential * vt;
    out.fl = (-c.normal * vn) * n + flt;
    ft += flt;
  }
  out.n_cross_ft = cross(n, ft);
}

/// A far pair's lubrication (Eq. 2.2/2.3 with the coefficients c_n, c_t, normal n, lever arms
/// a_i, a_j) from the relative centre velocity u = v_i - v_j and the two spins, added to i's row
/// sums (force gl, torque gt) and subtracted from j's far buffers (GL, GT: force, torque).
/// Returns v_n.
struct FarBuffers
{
  double *GLx, *GLy, *GLz, *GTx, *GTy, *GTz;
};
template <bool Tangential>
[[gnu::always_inline]] inline double add_far_pair(
    double cn, double ct, double nx, double ny, double nz, double ai, double aj, double ux,
    double uy, double uz, double wxi, double wyi, double wzi, double wxj, double wyj, double wzj,
    std::uint32_t j, const FarBuffers& b, double& glx, double& gly, double& glz, double& gtx,
    double& gty, double& gtz)
{
  if constexpr (Tangential)
  {
    // Contact-point velocity: u - (a_i w_i + a_j w_j) x n.
    const double sx = ai * wxi + aj * wxj, sy = ai * wyi + aj * wyj, sz = ai * wzi + aj * wzj;
    ux -= sy * nz - sz * ny;
    uy -= sz * nx - sx * nz;
    uz -= sx * ny - sy * nx;
  }
  const double un = ux * nx + uy * ny + uz * nz;
  if constexpr (Tangential)
  {
    const double tx = ux - un * nx, ty = uy - un * ny, tz = uz - un * nz;
    const double ftx = -ct * tx, fty = -ct * ty, ftz = -ct * tz;
    const double fx = -cn * un * nx + ftx, fy = -cn * un * ny + fty, fz = -cn * un * nz + ftz;
    glx += fx; gly += fy; glz += fz;
    b.GLx[j] -= fx; b.GLy[j] -= fy; b.GLz[j] -= fz;
    const double cx = ny * ftz - nz * fty, cy = nz * ftx - nx * ftz,
                 cz = nx * fty - ny * ftx;  // n x F_t
    gtx -= ai * cx; gty -= ai * cy; gtz -= ai * cz;
    b.GTx[j] -= aj * cx; b.GTy[j] -= aj * cy; b.GTz[j] -= aj * cz;
  }
  else
  {
    const double fn = -cn * un;
    glx += fn * nx; gly += fn * ny; glz += fn * nz;
    b.GLx[j] -= fn * nx; b.GLy[j] -= fn * ny; b.GLz[j] -= fn * nz;
  }
  return un;
}
}  // namespace

template <bool Lubricated, bool Indexed, bool Tangential>
void Simulation::pair_forces()
{
  // Indexed: the rows are the `near` entries of a lubricated list (the far entries follow in a
  // second loop when Lubricated); otherwise every list entry (dry list: all at contact range).
  const std::size_t n = p.size();
  const double* x = p.x.data(); const double* y = p.y.data(); const double* z = p.z.data();
  const double* vx = p.vx.data(); const double* vy = p.vy.data(); const double* vz = p.vz.data();
  const double* wx = p.wx.data(); const double* wy = p.wy.data(); const double* wz = p.wz.data();
  const double* rad = p.radius.data();
  const double* im = p.inv_mass.data();
  const double* ii = p.inv_inertia.data();
  // Rows of the kernel below: every list entry (dry), or the near entries (Indexed), whose
  // read-only pair data come packed in near order (index k; the histories by list entry e).
  const double* pk = Indexed ? near_kn.data() : pair_kn.data();
  const double* pe = Indexed ? near_eta_n.data() : pair_eta_n.data();
  const LubricationPairConstants* pl = Indexed ? near_lub.data() : pair_lub.data();
  const LubricationPairConstants* pl_all = pair_lub.data();  // by entry (far pairs)
  const std::uint32_t* off = Indexed ? near_offset.data() : list.offset.data();
  const std::uint32_t* far_off = far_offset.data();
  const std::uint32_t* far_idx = far_entry.data();
  const std::uint32_t* nb = list.neighbour.data();
  const std::uint8_t* img = list.image.data();
  const std::uint32_t* rnb = Indexed ? near_neighbour.data() : nb;  // by row slot k
  const std::uint8_t* rimg = Indexed ? near_image.data() : img;
  // Histories by row slot: the list's (dry), the near entries' packed copy (Indexed).
  double* hx = Indexed ? near_hx.data() : list.hx.data();
  double* hy = Indexed ? near_hy.data() : list.hy.data();
  double* hz = Indexed ? near_hz.data() : list.hz.data();
  const Vec3* shift = list.shift.data();
  const Lubrication lub = s.lubrication;
  const HertzMindlinCoefficients hmc = hm;
  const double dt = s.dt, gap_max = lub.gap_max, gap_min = lub.gap_min;
  const bool tangential_G_f = lub.tangential_G_f;
  const double frac = s.max_overlap_fraction;
  const bool far = far_now;  // evaluate the far pairs in this call (else their held forces count)
  // With far_now: refresh (and, when held, store) the far pairs' geometry, or use the stored one.
  const bool geo_fresh = geo_now, geo_store = geo_hold;
  double* geo = far_geo.data();

  // Partition tid (of n_threads: rows and buffers) is run by thread tid mod active_threads, so
  // the sums do not depend on how many threads run (thread_governor.h).
#pragma omp parallel if (active_threads > 1) num_threads(active_threads)
  for (int tid = omp_get_thread_num(); tid < n_threads; tid += omp_get_num_threads())
  {
    double* buf = buffers[tid].data();
    double* Fx = tid == 0 ? p.fx.data() : buf;
    double* Fy = tid == 0 ? p.fy.data() : buf + n;
    double* Fz = tid == 0 ? p.fz.data() : buf + 2 * n;
    double* Tx = tid == 0 ? p.tx.data() : buf + 3 * n;
    double* Ty = tid == 0 ? p.ty.data() : buf + 4 * n;
    double* Tz = tid == 0 ? p.tz.data() : buf + 5 * n;
    double* Lx = buf + 6 * n;
    double* Ly = buf + 7 * n;
    double* Lz = buf + 8 * n;
    double* GLx = buf + 9 * n;  // far pairs (lubricated, when evaluated): force, torque
    double* GLy = buf + 10 * n;
    double* GLz = buf + 11 * n;
    double* GTx = buf + 12 * n;
    double* GTy = buf + 13 * n;
    double* GTz = buf + 14 * n;
    double* SF = buf + 15 * n;  // per grain: summed damping rates of its far / near pairs (1/s)
    double* SN = buf + 16 * n;
    const FarBuffers far_out{GLx, GLy, GLz, GTx, GTy, GTz};
    std::fill(Fx, Fx + n, 0.0); std::fill(Fy, Fy + n, 0.0); std::fill(Fz, Fz + n, 0.0);
    std::fill(Tx, Tx + n, 0.0); std::fill(Ty, Ty + n, 0.0); std::fill(Tz, Tz + n, 0.0);
    if constexpr (Lubricated)
    {
      std::fill(Lx, Lx + 3 * n, 0.0);
      if (far)
        std::fill(GLx, GLx + 8 * n, 0.0);
    }
    OverlapFlag flag;
    // The dry kernel: batched across rows (dry_pair_batch.h), the per-row code below unused.
    constexpr bool dry_batched = !Lubricated && !Indexed;
    const DryPairInput dry_in{x, y, z, vx, vy, vz, wx, wy, wz, rad, pk, pe, off, nb, img, shift,
                              hx, hy, hz, hmc, dt, frac};
    const DryPairOutput dry_out{Fx, Fy, Fz, Tx, Ty, Tz, &flag.ratio, &flag.i};
    std::conditional_t<dry_batched, DryPairBatch, char> dry{};  // nothing for the others
    // The lubricated near entries: batched across rows too (lubricated_pair_batch.h), unless the
    // per-row kernel is asked for (tests). The far loop below stays per row. The largest near c/m
    // of the batch (near_rate, its row) joins the far rows' flag.lub_rate after the last row.
    const bool near_batched = Lubricated && !lubricated_per_row;
    double near_rate = 0;
    std::size_t near_rate_i = 0;
    const LubricatedPairInput near_in{x,  y,   z,   vx,    vy, vz, wx, wy,  wz,   rad,
                                      im, ii,  pk,  pe,    pl, off, rnb, rimg, shift,
                                      hx, hy,  hz,  hmc,   dt, frac, gap_min, gap_max,
                                      tangential_G_f};
    const LubricatedPairOutput near_out{Fx, Fy, Fz, Tx, Ty, Tz, Lx, Ly, Lz, SN, far,
                                        &flag.ratio, &flag.i, &near_rate, &near_rate_i};
    std::conditional_t<Lubricated, LubricatedPairBatch<Tangential>, char> near{};

    const auto [row_begin, row_end] = static_partition(n, n_threads, tid);
    for (std::size_t i = row_begin; i < row_end; ++i)
    {
      if constexpr (dry_batched)
      {
        dry.add_row(dry_in, static_cast<std::uint32_t>(i), dry_out);
        continue;
      }
      if constexpr (Lubricated)
        if (near_batched)
          near.add_row(near_in, static_cast<std::uint32_t>(i), near_out);
      const double xi = x[i], yi = y[i], zi = z[i], ri = rad[i];
      const double vxi = vx[i], vyi = vy[i], vzi = vz[i], wxi = wx[i], wyi = wy[i], wzi = wz[i];
      const double imi = im[i], iii = ii[i];
      double fxi = 0, fyi = 0, fzi = 0, txi = 0, tyi = 0, tzi = 0, lxi = 0, lyi = 0, lzi = 0;
      double sni = 0;  // summed damping rate of i's near pairs (far-evaluation calls only)
      // Two passes over the row, in chunks: the first finds the interacting entries without a
      // branch and clears the history of the others, the second evaluates the interacting ones
      // in list order. A third of the dry list is not in contact, and which is as good as random
      // from one entry to the next: a branch on it mispredicted and flushed the work of the
      // following pairs (docs/dem.md). Row slot k indexes the pair data and the history.
      constexpr std::uint32_t chunk = 32;
      std::uint32_t live_k[chunk];
      double live_d[4 * chunk];
      for (std::uint32_t c0 = off[i]; c0 < (near_batched ? off[i] : off[i + 1]); c0 += chunk)
      {
        const std::uint32_t c1 = std::min(off[i + 1], c0 + chunk);
        std::uint32_t m = 0;
        for (std::uint32_t k = c0; k < c1; ++k)
        {
          const std::uint32_t j = rnb[k];
          const Vec3& sh = shift[rimg[k]];
          const double dx = xi - x[j] + sh.x, dy = yi - y[j] + sh.y, dz = zi - z[j] + sh.z;
          const double r2 = dx * dx + dy * dy + dz * dz;
          const double rj = rad[j];
          const double reach = Lubricated ? ri + rj + gap_max : ri + rj;
          const bool inside = r2 < reach * reach;
          live_k[m] = k;
          live_d[4 * m] = dx;
          live_d[4 * m + 1] = dy;
          live_d[4 * m + 2] = dz;
          live_d[4 * m + 3] = r2;
          m += inside ? 1 : 0;
          const double keep = inside ? 1.0 : 0.0;  // no history outlives its pair's reach
          hx[k] *= keep;
          hy[k] *= keep;
          hz[k] *= keep;
        }
        for (std::uint32_t q = 0; q < m; ++q)
        {
          const std::uint32_t k = live_k[q];
          const std::uint32_t j = rnb[k];
          const double dx = live_d[4 * q], dy = live_d[4 * q + 1], dz = live_d[4 * q + 2],
                       r2 = live_d[4 * q + 3];
          const double rj = rad[j];
          PairInput in{{dx, dy, dz}, r2, ri, rj,
                       {vxi, vyi, vzi}, {vx[j], vy[j], vz[j]},
                       {wxi, wyi, wzi}, {wx[j], wy[j], wz[j]}, pk[k], pe[k],
                       Lubricated ? pl + k : nullptr};
          PairOutput o;
          pair_interaction<Lubricated, Tangential>(in, hmc, lub, dt, hx[k], hy[k], hz[k], o);
          if (o.overlap > frac * std::min(ri, rj) && o.overlap > flag.ratio * std::min(ri, rj))
          {
            flag.ratio = o.overlap / std::min(ri, rj);
            flag.i = i;
          }
          fxi += o.fc.x; fyi += o.fc.y; fzi += o.fc.z;
          Fx[j] -= o.fc.x; Fy[j] -= o.fc.y; Fz[j] -= o.fc.z;
          if constexpr (Lubricated)
          {
            lxi += o.fl.x; lyi += o.fl.y; lzi += o.fl.z;
            Lx[j] -= o.fl.x; Ly[j] -= o.fl.y; Lz[j] -= o.fl.z;
            const double rate = std::max(o.lub.normal * pl[k].inv_m_n,
                                         o.lub.tangential * pl[k].inv_m_t);
            if (rate > flag.lub_rate)
            {
              flag.lub_rate = rate;
              flag.lub_i = i;
            }
            if (far)
            {
              // Grain damping rates (Gershgorin row of M^-1 C, see check_blow_up): translation of
              // both modes plus the spin of the tangential one.
              const double cs = o.lub.normal + o.lub.tangential;
              sni += cs * imi + o.lub.tangential * o.ai * o.ai * iii;
              SN[j] += cs * im[j] + o.lub.tangential * o.aj * o.aj * ii[j];
            }
          }
          txi -= o.ai * o.n_cross_ft.x; tyi -= o.ai * o.n_cross_ft.y; tzi -= o.ai * o.n_cross_ft.z;
          Tx[j] -= o.aj * o.n_cross_ft.x; Ty[j] -= o.aj * o.n_cross_ft.y;
          Tz[j] -= o.aj * o.n_cross_ft.z;
        }
      }
      if (Lubricated && far)
      {
        // Lubrication-only pairs (never in contact before the next rebuild): Eq. 2.2/2.3 from the
        // cached constants, no contact kernel, no history. Branch-free (pairs past gap_max are
        // weighted by 0) so that the row vectorises; the j of one row are distinct (a periodic
        // box is at least 3 cut-offs long), so the scatter has no conflicts. Into the far
        // buffers (held between evaluations, see simulation.h).
        double rate_row = 0, gap_row = 0;
        double glx = 0, gly = 0, glz = 0, gtx = 0, gty = 0, gtz = 0, sfi = 0;
        if (!geo_fresh)
        {
          // The held geometry (refreshed at most 50 steps ago, while the fastest
          // relative gap change stayed below far_geometry_accuracy): the same forces as below
          // from the stored normal, lever arms and coefficients, with this step's velocities.
          // The damping rates are the refresh's (far_sf, held_far_rate).
          for (std::uint32_t k = far_off[i]; k < far_off[i + 1]; ++k)
          {
            const std::uint32_t j = nb[far_idx[k]];
            const double* q = geo + 7 * static_cast<std::size_t>(k);
            add_far_pair<Tangential>(q[0], q[1], q[2], q[3], q[4], q[5], q[6], vxi - vx[j],
                                     vyi - vy[j], vzi - vz[j], wxi, wyi, wzi, wx[j], wy[j], wz[j],
                                     j, far_out, glx, gly, glz, gtx, gty, gtz);
          }
        }
        else
        {
#pragma omp simd reduction(+ : glx, gly, glz, gtx, gty, gtz, sfi) reduction(max : rate_row, gap_row)
          for (std::uint32_t k = far_off[i]; k < far_off[i + 1]; ++k)
          {
            const std::uint32_t e = far_idx[k];
            const std::uint32_t j = nb[e];
            const Vec3& sh = shift[img[e]];
            const double dx = xi - x[j] + sh.x, dy = yi - y[j] + sh.y, dz = zi - z[j] + sh.z;
            const double r2 = dx * dx + dy * dy + dz * dz;
            const double rj = rad[j];
            const double reach = ri + rj + gap_max;
            const double live = r2 < reach * reach ? 1.0 : 0.0;
            const double dist = std::sqrt(r2);
            const double inv = 1.0 / dist;
            const double nx = dx * inv, ny = dy * inv, nz = dz * inv;
            const double gap = dist - ri - rj;
            const LubricationPairConstants& kc = pl_all[e];
            const double g = std::max(gap, gap_min);
            const double inv_g = 1.0 / g;
            const double G = 1.0 - 1.0 / std::sqrt(1.0 + kc.v_over * inv_g * inv_g);
            const double G2 = kc.v_over > 0 ? G * G : 1.0;
            const double cn = live * kc.normal0 * G2 * inv_g;
            double ct = 0, ai = 0, aj = 0;
            if constexpr (Tangential)
            {
              ct = live * lubrication_tangential_cached(kc, log_branch_free(g), G2, tangential_G_f);
              rate_row = std::max(rate_row, std::max(cn * kc.inv_m_n, ct * kc.inv_m_t));
              // Lever arms a = R + gap/2 (= R - overlap/2).
              ai = ri + 0.5 * gap;
              aj = rj + 0.5 * gap;
              sfi += (cn + ct) * imi + ct * ai * ai * iii;
              SF[j] += (cn + ct) * im[j] + ct * aj * aj * ii[j];
            }
            else
            {
              rate_row = std::max(rate_row, cn * kc.inv_m_n);
              sfi += cn * imi;
              SF[j] += cn * im[j];
            }
            const double un = add_far_pair<Tangential>(
                cn, ct, nx, ny, nz, ai, aj, vxi - vx[j], vyi - vy[j], vzi - vz[j], wxi, wyi, wzi,
                wx[j], wy[j], wz[j], j, far_out, glx, gly, glz, gtx, gty, gtz);
            if (geo_store)
            {
              double* q = geo + 7 * static_cast<std::size_t>(k);
              q[0] = cn; q[1] = ct; q[2] = nx; q[3] = ny; q[4] = nz; q[5] = ai; q[6] = aj;
              // How fast the held geometry goes stale: the gap's relative change |v_n| / gap
              // and the normal's rotation, below |v_i - v_j| / dist (the lever arms follow the
              // gap).
              const double ux = vxi - vx[j], uy = vyi - vy[j], uz = vzi - vz[j];
              const double turn = std::sqrt(ux * ux + uy * uy + uz * uz) * inv;
              gap_row = std::max(gap_row, live * std::max(std::abs(un) * inv_g, turn));
            }
          }
        }
        GLx[i] += glx; GLy[i] += gly; GLz[i] += glz;
        GTx[i] += gtx; GTy[i] += gty; GTz[i] += gtz;
        SF[i] += sfi;
        if (!near_batched)  // else in the batch's row sums
          SN[i] += sni;
        if (rate_row > flag.lub_rate)
        {
          flag.lub_rate = rate_row;
          flag.lub_i = i;
        }
        if (rate_row > flag.far_lub_rate)
        {
          flag.far_lub_rate = rate_row;
          flag.far_lub_i = i;
        }
        flag.gap_rate = std::max(flag.gap_rate, gap_row);
      }
      if (near_batched)  // the batch closes the row
        continue;
      Fx[i] += fxi; Fy[i] += fyi; Fz[i] += fzi;
      Tx[i] += txi; Ty[i] += tyi; Tz[i] += tzi;
      if constexpr (Lubricated)
      {
        Lx[i] += lxi; Ly[i] += lyi; Lz[i] += lzi;
      }
    }
    if constexpr (dry_batched)
      dry.finish(dry_in, dry_out);
    if constexpr (Lubricated)
      if (near_batched)
      {
        near.finish(near_in, near_out);
        // The per-row kernel meets row r's near pairs, then its far pairs, row after row, and
        // keeps the first largest c/m: the larger of the two maxima, on a tie the earlier row
        // (the near pairs first within one row).
        if (near_rate > flag.lub_rate ||
            (near_rate == flag.lub_rate && near_rate > 0 && near_rate_i <= flag.lub_i))
        {
          flag.lub_rate = near_rate;
          flag.lub_i = near_rate_i;
        }
      }
    overlap_flags[tid] = flag;
  }
}

template <bool Tangential>
void Simulation::lubrication_sweep()
{
  // Two parts. (1) Refresh, when far_wait has run out (and after every rebuild), in parallel:
  // per listed pair in reach, the exact impulse's factors (exact_lubrication_factors: they
  // depend on the gap and the masses only), packed at the front of the pair's row
  // (sweep_entry, sweep_factor, sweep_count), and the fastest relative gap change
  // |v_n| / max(gap, gap_min), which sets how many steps the factors are held: a factor is
  // ~ c dt for a weak pair and ~ -m (complete decay, insensitive to c) for a stiff one, and
  // c ~ 1/gap, so holding them k steps changes any pair's decay by < exact_hold_accuracy
  // (rate x k x dt <= 1 %), k <= lubrication_far_interval. A pair that comes into reach
  // between refreshes starts at the next one (<= k steps, at gap_max where it is weakest).
  // (2) Every step, sequential over the packed pairs (Gauss-Seidel order of the list: each
  // pair sees the velocities left by the previous ones), one thread: deterministic and the same
  // for any thread count. The geometry (normal, lever arms, the cut-off) is the step's own;
  // each pair's relative velocity decays exactly over dt. The impulses / dt are kept in
  // sweep_force for the rigid groups' lubrication force.
  const std::size_t n = p.size();
  const double* x = p.x.data(); const double* y = p.y.data(); const double* z = p.z.data();
  double* vx = p.vx.data(); double* vy = p.vy.data(); double* vz = p.vz.data();
  double* wx = p.wx.data(); double* wy = p.wy.data(); double* wz = p.wz.data();
  const double* rad = p.radius.data();
  const double* im = p.inv_mass.data();
  const double* ii = p.inv_inertia.data();
  const double* fx = p.fx.data(); const double* fy = p.fy.data(); const double* fz = p.fz.data();
  const double* tx = p.tx.data(); const double* ty = p.ty.data(); const double* tz = p.tz.data();
  const LubricationPairConstants* pl = pair_lub.data();
  const std::uint32_t* off = list.offset.data();
  const std::uint32_t* nb = list.neighbour.data();
  const std::uint8_t* img = list.image.data();
  const Vec3* shift = list.shift.data();
  const double gap_max = s.lubrication.gap_max, gap_min = s.lubrication.gap_min, dt = s.dt;
  const double inv_dt = 1.0 / dt;
  std::uint32_t* SE = sweep_entry.data();  // per packed pair: its list entry
  double* SF = sweep_factor.data();        // per packed pair: A_n, B_n, A_t, B_t
  std::uint32_t* count = sweep_count.data();
  // Separation d = x_i - x_j (periodic image of list entry e) and whether the pair is within
  // the lubrication range.
  const auto in_reach = [&](const Vec3& xi, double ri, std::uint32_t e, Vec3& d) {
    const std::uint32_t j = nb[e];
    const Vec3& sh = shift[img[e]];
    d = Vec3{xi.x - x[j] + sh.x, xi.y - y[j] + sh.y, xi.z - z[j] + sh.z};
    const double reach = ri + rad[j] + gap_max;
    return norm2(d) < reach * reach;
  };

  if (far_wait <= 0)
  {
    double rate = 0;
#pragma omp parallel for schedule(static) reduction(max : rate) if (active_threads > 1) num_threads(active_threads)
    for (std::size_t i = 0; i < n; ++i)
    {
      const double ri = rad[i], iii = ii[i];
      const Vec3 xi{x[i], y[i], z[i]}, vi{vx[i], vy[i], vz[i]};
      std::uint32_t k = off[i];
      for (std::uint32_t e = off[i]; e < off[i + 1]; ++e)
      {
        const std::uint32_t j = nb[e];
        Vec3 d;
        if (!in_reach(xi, ri, e, d))
          continue;
        const double rj = rad[j];
        const double dist = std::sqrt(norm2(d));
        const double gap = dist - ri - rj;
        const LubricationCoefficients c =
            gap < 0 ? LubricationCoefficients{pl[e].normal_at_min, pl[e].tangential_at_min}
                    : lubrication_coefficients_cached(pl[e], gap_min, gap, Tangential,
                                                      s.lubrication.tangential_G_f);
        const double ai = ri + 0.5 * gap, aj = rj + 0.5 * gap;
        const double inv_m_n = pl[e].inv_m_n;
        const double inv_m_t = inv_m_n + ai * ai * iii + aj * aj * ii[j];
        const ExactLubricationFactors f =
            exact_lubrication_factors(c, inv_m_n, Tangential ? inv_m_t : 0.0, dt);
        const double vn = dot(vi - Vec3{vx[j], vy[j], vz[j]}, d) / dist;
        rate = std::max(rate, std::abs(vn) / std::max(gap, gap_min));
        SE[k] = e;
        double* q = SF + 4 * static_cast<std::size_t>(k);
        q[0] = f.A_n; q[1] = f.B_n; q[2] = f.A_t; q[3] = f.B_t;
        ++k;
      }
      count[i] = k - off[i];
    }
    const long cap = s.lubrication.far_interval;
    const double by_rate = rate > 0 ? exact_hold_accuracy / (rate * dt) : double(cap);
    far_k = std::clamp(static_cast<long>(std::min(by_rate, double(cap))), 1L, cap);
    far_wait = far_k - 1;
  }
  else
    --far_wait;

  double* L = sweep_force.data();
  std::fill(sweep_force.begin(), sweep_force.end(), 0.0);
  for (std::size_t i = 0; i < n; ++i)
  {
    if (count[i] == 0)
      continue;
    const double ri = rad[i], imi = im[i], iii = ii[i];
    // Grain i's state stays in registers over its row (j > i: the row never meets i again).
    const Vec3 xi{x[i], y[i], z[i]};
    Vec3 vi{vx[i], vy[i], vz[i]}, wi{wx[i], wy[i], wz[i]};
    const Vec3 ai_f{imi * fx[i], imi * fy[i], imi * fz[i]};
    const Vec3 ti{iii * tx[i], iii * ty[i], iii * tz[i]};
    Vec3 Li;
    const std::uint32_t end = off[i] + count[i];
    for (std::uint32_t k = off[i]; k < end; ++k)
    {
      const std::uint32_t e = SE[k];
      const std::uint32_t j = nb[e];
      Vec3 d;
      if (!in_reach(xi, ri, e, d))  // left the lubrication range since the refresh
        continue;
      const double rj = rad[j];
      const double dist = std::sqrt(norm2(d));
      const Vec3 nrm = (1.0 / dist) * d;
      const double* q = SF + 4 * static_cast<std::size_t>(k);
      const double imj = im[j];
      // Contact-point relative velocity and the other forces' kick of this step (F^n, without
      // lubrication) at the contact point.
      Vec3 v = vi - Vec3{vx[j], vy[j], vz[j]};
      Vec3 dv = ai_f - Vec3{imj * fx[j], imj * fy[j], imj * fz[j]};
      double ai = 0, aj = 0;
      if constexpr (Tangential)
      {
        const double gap = dist - ri - rj;
        ai = ri + 0.5 * gap;
        aj = rj + 0.5 * gap;
        const double iij = ii[j];
        v -= cross(ai * wi + aj * Vec3{wx[j], wy[j], wz[j]}, nrm);
        dv -= cross(ai * ti + aj * Vec3{iij * tx[j], iij * ty[j], iij * tz[j]}, nrm);
      }
      dv = dt * dv;
      const double vn = dot(v, nrm), dvn = dot(dv, nrm);
      Vec3 Jsum = (q[0] * vn + q[1] * dvn) * nrm;
      Vec3 Jt;
      if constexpr (Tangential)
      {
        Jt = q[2] * (v - vn * nrm) + q[3] * (dv - dvn * nrm);
        Jsum += Jt;
      }
      vi += imi * Jsum;
      vx[j] -= imj * Jsum.x; vy[j] -= imj * Jsum.y; vz[j] -= imj * Jsum.z;
      Li += inv_dt * Jsum;
      L[3 * j] -= inv_dt * Jsum.x; L[3 * j + 1] -= inv_dt * Jsum.y; L[3 * j + 2] -= inv_dt * Jsum.z;
      if constexpr (Tangential)
      {
        const Vec3 nJ = cross(nrm, Jt);
        const double iij = ii[j];
        wi -= (iii * ai) * nJ;
        wx[j] -= iij * aj * nJ.x; wy[j] -= iij * aj * nJ.y; wz[j] -= iij * aj * nJ.z;
      }
    }
    vx[i] = vi.x; vy[i] = vi.y; vz[i] = vi.z;
    wx[i] = wi.x; wy[i] = wi.y; wz[i] = wi.z;
    L[3 * i] += Li.x; L[3 * i + 1] += Li.y; L[3 * i + 2] += Li.z;
  }
  // Glued grains keep their group's motion (their inverse mass and inertia are zero).
}

void Simulation::reduce_and_sum_groups()
{
  const std::size_t n = p.size();
  const bool lub = s.lubrication.active() && sweep_force.empty();  // explicit lubrication forces
  const int T = n_threads;
  double* l0 = buffers[0].data() + 6 * n;
  double* held = far_held.data();
  const bool refresh = far_now;
  if (T > 1 || lub)  // one thread and dry: the forces are already in place
  {
#pragma omp parallel for schedule(static) if (active_threads > 1) num_threads(active_threads)
    for (std::size_t i = 0; i < n; ++i)
    {
      double f[6] = {p.fx[i], p.fy[i], p.fz[i], p.tx[i], p.ty[i], p.tz[i]};
      double l[3] = {0, 0, 0};
      for (int t = 1; t < T; ++t)
      {
        const double* b = buffers[t].data();
        for (int c = 0; c < 6; ++c)
          f[c] += b[c * n + i];
      }
      if (lub)
      {
        for (int t = 0; t < T; ++t)
        {
          const double* b = buffers[t].data() + 6 * n;
          for (int c = 0; c < 3; ++c)
            l[c] += b[c * n + i];
        }
        if (refresh)  // the far pairs were evaluated: hold their sum
          for (int c = 0; c < 6; ++c)
          {
            double g = 0;
            for (int t = 0; t < T; ++t)
              g += buffers[t][(9 + c) * n + i];
            held[c * n + i] = g;
          }
        for (int c = 0; c < 3; ++c)
        {
          l[c] += held[c * n + i];
          f[3 + c] += held[(3 + c) * n + i];
        }
      }
      p.fx[i] = f[0] + l[0]; p.fy[i] = f[1] + l[1]; p.fz[i] = f[2] + l[2];
      p.tx[i] = f[3]; p.ty[i] = f[4]; p.tz[i] = f[5];
      if (lub)
      {
        l0[i] = l[0]; l0[n + i] = l[1]; l0[2 * n + i] = l[2];
      }
    }
  }
  for (auto& g : groups)
  {
    Vec3 total, lubrication;
    for (std::size_t i : g.members)
    {
      total += p.force(i);
      if (lub)
        lubrication += Vec3{l0[i], l0[n + i], l0[2 * n + i]};
    }
    if (!sweep_force.empty())  // exact lubrication: not in the forces, from the sweep
    {
      for (std::size_t i : g.members)
        lubrication += Vec3{sweep_force[3 * i], sweep_force[3 * i + 1], sweep_force[3 * i + 2]};
      g.lubrication_force = lubrication;
      g.contact_force = total;
      continue;
    }
    g.lubrication_force = lubrication;
    g.contact_force = total - lubrication;
  }
}

void Simulation::wall_forces()
{
  for (std::size_t w = 0; w < walls.size(); ++w)
  {
    FlatWall& wall = walls[w];
    HertzMindlinCoefficients c = hm;
    c.mu_p = wall.mu;
    Vec3 total;
    double* h = wall_hist[w].data();
    for (std::uint32_t i : wall_near[w])
    {
      const double r = p.radius[i];
      const double overlap = r - dot(p.position(i) - wall.point, wall.normal);
      if (overlap <= 0)
      {
        h[3 * i] = h[3 * i + 1] = h[3 * i + 2] = 0;
        continue;
      }
      const Vec3& nrm = wall.normal;
      const double a = r - overlap;
      const Vec3 v = p.velocity(i) - wall.velocity - cross(a * p.omega(i), nrm);
      const double vn = dot(v, nrm);
      const Vec3 vt = v - vn * nrm;
      const HertzMindlinPair pc = hertz_mindlin_pair(c, r, p.mass[i]);
      const double sd = std::sqrt(overlap);
      const double fn = hertz_tsuji_normal(pc, overlap, sd, -vn, c.clip);
      Vec3 xi{h[3 * i], h[3 * i + 1], h[3 * i + 2]};
      const Vec3 ft = mindlin_tangential(pc, c, xi, nrm, vt, sd, fn, s.dt);
      h[3 * i] = xi.x; h[3 * i + 1] = xi.y; h[3 * i + 2] = xi.z;
      const Vec3 f = fn * nrm + ft;
      const Vec3 tq = -a * cross(nrm, ft);
      p.fx[i] += f.x; p.fy[i] += f.y; p.fz[i] += f.z;
      p.tx[i] += tq.x; p.ty[i] += tq.y; p.tz[i] += tq.z;
      total -= f;
    }
    wall.force = total;
  }
}

template <bool Drag>
void Simulation::body_forces()
{
  const std::size_t n = p.size();
  const Vec3 g = s.gravity;
  const StokesDrag drag = s.drag;
#pragma omp parallel for schedule(static) if (active_threads > 1) num_threads(active_threads)
  for (std::size_t i = 0; i < n; ++i)
  {
    if (p.group[i] != free_particle)
      continue;
    Vec3 f = p.mass[i] * g;
    if constexpr (Drag)
      f += stokes_drag(drag, p.radius[i], p.position(i), p.velocity(i));
    p.fx[i] += f.x; p.fy[i] += f.y; p.fz[i] += f.z;
  }
}

void Simulation::update_pair_constants()
{
  const std::size_t n_e = list.n_entries();
  const bool lubricated = s.lubrication.active();
  pair_kn.resize(n_e);
  pair_eta_n.resize(n_e);
  pair_lub.resize(lubricated ? n_e : 0);
  if (sweep_kernel)  // exact lubrication: the sweep's held factors (kept when resuming)
  {
    sweep_entry.resize(n_e);
    sweep_factor.resize(4 * n_e);
    sweep_count.resize(p.size());
  }
  const std::size_t n = p.size();
  if (lubricated)
  {
    near_offset.resize(n + 1);
    far_offset.resize(n + 1);
    near_offset[0] = far_offset[0] = 0;
    near_entry.clear();
    far_entry.clear();
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    for (std::uint32_t e = list.offset[i]; e < list.offset[i + 1]; ++e)
    {
      const std::uint32_t j = list.neighbour[e];
      const double R_eff = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
      const double m_eff = 1.0 / (p.inv_mass[i] + p.inv_mass[j]);
      const HertzMindlinPair pc = hertz_mindlin_pair(hm, R_eff, m_eff);
      pair_kn[e] = pc.k_n;
      pair_eta_n[e] = pc.eta_n;
      if (!lubricated)
        continue;
      pair_lub[e] =
          LubricationPairConstants::from(s.lubrication, lub_volume, p.radius[i], p.radius[j]);
      pair_lub[e].inv_m_n = p.inv_mass[i] + p.inv_mass[j];
      pair_lub[e].inv_m_t = pair_lub[e].inv_m_n + p.radius[i] * p.radius[i] * p.inv_inertia[i] +
                            p.radius[j] * p.radius[j] * p.inv_inertia[j];
      // Near or far from the reference positions: between rebuilds every grain stays within
      // skin/2 of its reference, so a pair whose reference gap is >= skin never touches.
      const Vec3 d = Vec3{ref_x[3 * i], ref_x[3 * i + 1], ref_x[3 * i + 2]} -
                     Vec3{ref_x[3 * j], ref_x[3 * j + 1], ref_x[3 * j + 2]} +
                     list.shift[list.image[e]];
      const double touch = p.radius[i] + p.radius[j] + s.skin;
      (norm2(d) < touch * touch ? near_entry : far_entry).push_back(e);
    }
    if (lubricated)
    {
      near_offset[i + 1] = static_cast<std::uint32_t>(near_entry.size());
      far_offset[i + 1] = static_cast<std::uint32_t>(far_entry.size());
    }
  }
  const std::size_t n_near = lubricated ? near_entry.size() : 0;
  near_neighbour.resize(n_near);
  near_image.resize(n_near);
  near_kn.resize(n_near);
  near_eta_n.resize(n_near);
  near_lub.resize(n_near);
  for (std::size_t k = 0; k < n_near; ++k)
  {
    const std::uint32_t e = near_entry[k];
    near_neighbour[k] = list.neighbour[e];
    near_image[k] = list.image[e];
    near_kn[k] = pair_kn[e];
    near_eta_n[k] = pair_eta_n[e];
    near_lub[k] = pair_lub[e];
  }
  near_hx.resize(n_near);
  near_hy.resize(n_near);
  near_hz.resize(n_near);
  for (std::size_t k = 0; k < n_near; ++k)
  {
    const std::uint32_t e = near_entry[k];
    near_hx[k] = list.hx[e];
    near_hy[k] = list.hy[e];
    near_hz[k] = list.hz[e];
  }
  far_geo.resize(geo_hold ? 7 * far_entry.size() : 0);
  geo_wait = 0;  // the far slots changed
}

void Simulation::store_near_history()
{
  // Far entries never touch before the next rebuild: their histories stay zero in the list.
  for (std::size_t k = 0; k < near_hx.size(); ++k)
  {
    const std::uint32_t e = near_entry[k];
    list.hx[e] = near_hx[k];
    list.hy[e] = near_hy[k];
    list.hz[e] = near_hz[k];
  }
}

template void Simulation::pair_forces<false, false, false>();
template void Simulation::pair_forces<false, true, false>();
template void Simulation::pair_forces<true, true, true>();
template void Simulation::pair_forces<true, true, false>();
template void Simulation::lubrication_sweep<true>();
template void Simulation::lubrication_sweep<false>();
template void Simulation::body_forces<false>();
template void Simulation::body_forces<true>();

std::vector<int> Simulation::contact_counts() const
{
  std::vector<int> c(p.size(), 0);
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t e = list.offset[i]; e < list.offset[i + 1]; ++e)
    {
      const std::uint32_t j = list.neighbour[e];
      const Vec3 d = p.position(i) - p.position(j) + list.shift[list.image[e]];
      const double rs = p.radius[i] + p.radius[j];
      if (norm2(d) < rs * rs)
      {
        ++c[i];
        ++c[j];
      }
    }
  for (const auto& w : walls)
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.group[i] == free_particle && dot(p.position(i) - w.point, w.normal) < p.radius[i])
        ++c[i];
  return c;
}

std::vector<PairRecord> Simulation::pairs() const
{
  std::vector<PairRecord> out;
  const double reach_extra = s.lubrication.active() ? s.lubrication.gap_max : 0;
  // The histories of the near entries are their packed copies (near_hx), by entry here.
  std::vector<std::int64_t> slot(near_hx.empty() ? 0 : list.n_entries(), -1);
  for (std::size_t k = 0; k < near_hx.size(); ++k)
    slot[near_entry[k]] = static_cast<std::int64_t>(k);
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t e = list.offset[i]; e < list.offset[i + 1]; ++e)
    {
      const std::uint32_t j = list.neighbour[e];
      const Vec3 d = p.position(i) - p.position(j) + list.shift[list.image[e]];
      const double reach = p.radius[i] + p.radius[j] + reach_extra;
      if (norm2(d) >= reach * reach)
        continue;
      PairInput in{d, norm2(d), p.radius[i], p.radius[j],
                   p.velocity(i), p.velocity(j), p.omega(i), p.omega(j),
                   pair_kn[e], pair_eta_n[e],
                   s.lubrication.active() ? &pair_lub[e] : nullptr};
      // The history is advanced by one step inside the kernel; use a copy rolled back by v_t dt
      // being negligible for output. Forces are those of a kernel call on the stored history.
      const bool packed = !slot.empty() && slot[e] >= 0;
      double hx = packed ? near_hx[slot[e]] : list.hx[e];
      double hy = packed ? near_hy[slot[e]] : list.hy[e];
      double hz = packed ? near_hz[slot[e]] : list.hz[e];
      PairOutput o;
      if (s.lubrication.active() && s.lubrication.tangential)
        pair_interaction<true, true>(in, hm, s.lubrication, 0.0, hx, hy, hz, o);
      else if (s.lubrication.active())
        pair_interaction<true, false>(in, hm, s.lubrication, 0.0, hx, hy, hz, o);
      else
        pair_interaction<false>(in, hm, s.lubrication, 0.0, hx, hy, hz, o);
      out.push_back({i, j, d, o.fc, s.lubrication.active() ? o.fl : Vec3{}, o.overlap});
    }
  return out;
}

}  // namespace viscol::dem
