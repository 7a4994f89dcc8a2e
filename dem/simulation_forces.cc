// The force evaluation of the DEM step: the pair loop (dry or lubricated), flat walls, body forces
// (gravity, optional drag) and the per-thread reduction. See simulation.h.

#include "dem/simulation.h"

#include <omp.h>

#include <algorithm>
#include <cmath>

namespace viscol::dem
{
namespace
{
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
  double k_n, eta_n, R_eff;  // per-pair constants (cached at rebuild)
};

struct PairOutput
{
  Vec3 fc, fl, n_cross_ft;
  double ai, aj, overlap;
};

template <bool Lubricated>
[[gnu::always_inline]] inline void pair_interaction(const PairInput& in, const HertzMindlinCoefficients& hm,
                             const Lubrication& lub, double V, double dt, double& hx, double& hy,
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
  const double R_eff = in.R_eff;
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
    const LubricationCoefficients c = lubrication_coefficients(lub, V, R_eff, -overlap);
    const Vec3 flt = -c.tangential * vt;
    out.fl = (-c.normal * vn) * n + flt;
    ft += flt;
  }
  out.n_cross_ft = cross(n, ft);
}
}  // namespace

template <bool Lubricated>
void Simulation::pair_forces()
{
  const std::size_t n = p.size();
  const double* x = p.x.data(); const double* y = p.y.data(); const double* z = p.z.data();
  const double* vx = p.vx.data(); const double* vy = p.vy.data(); const double* vz = p.vz.data();
  const double* wx = p.wx.data(); const double* wy = p.wy.data(); const double* wz = p.wz.data();
  const double* rad = p.radius.data();
  const double* pk = pair_kn.data();
  const double* pe = pair_eta_n.data();
  const double* pr = pair_r_eff.data();
  const std::uint32_t* off = list.offset.data();
  const std::uint32_t* nb = list.neighbour.data();
  const std::uint8_t* img = list.image.data();
  double* hx = list.hx.data(); double* hy = list.hy.data(); double* hz = list.hz.data();
  const Vec3* shift = list.shift.data();
  const Lubrication lub = s.lubrication;
  const HertzMindlinCoefficients hmc = hm;
  const double V = lub_volume, dt = s.dt, gap_max = lub.gap_max;
  const double frac = s.max_overlap_fraction;

#pragma omp parallel if (n_threads > 1) num_threads(n_threads)
  {
    const int tid = omp_get_thread_num();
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
    std::fill(Fx, Fx + n, 0.0); std::fill(Fy, Fy + n, 0.0); std::fill(Fz, Fz + n, 0.0);
    std::fill(Tx, Tx + n, 0.0); std::fill(Ty, Ty + n, 0.0); std::fill(Tz, Tz + n, 0.0);
    if constexpr (Lubricated)
      std::fill(Lx, Lx + 3 * n, 0.0);
    OverlapFlag flag;

#pragma omp for schedule(static) nowait
    for (std::size_t i = 0; i < n; ++i)
    {
      const double xi = x[i], yi = y[i], zi = z[i], ri = rad[i];
      double fxi = 0, fyi = 0, fzi = 0, txi = 0, tyi = 0, tzi = 0, lxi = 0, lyi = 0, lzi = 0;
      for (std::uint32_t e = off[i]; e < off[i + 1]; ++e)
      {
        const std::uint32_t j = nb[e];
        const Vec3& sh = shift[img[e]];
        const double dx = xi - x[j] + sh.x, dy = yi - y[j] + sh.y, dz = zi - z[j] + sh.z;
        const double r2 = dx * dx + dy * dy + dz * dz;
        const double rj = rad[j];
        const double reach = Lubricated ? ri + rj + gap_max : ri + rj;
        if (r2 >= reach * reach)
        {
          if (hx[e] != 0 || hy[e] != 0 || hz[e] != 0)
            hx[e] = hy[e] = hz[e] = 0;
          continue;
        }
        PairInput in{{dx, dy, dz}, r2, ri, rj,
                     {vx[i], vy[i], vz[i]}, {vx[j], vy[j], vz[j]},
                     {wx[i], wy[i], wz[i]}, {wx[j], wy[j], wz[j]}, pk[e], pe[e], pr[e]};
        PairOutput o;
        pair_interaction<Lubricated>(in, hmc, lub, V, dt, hx[e], hy[e], hz[e], o);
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
        }
        txi -= o.ai * o.n_cross_ft.x; tyi -= o.ai * o.n_cross_ft.y; tzi -= o.ai * o.n_cross_ft.z;
        Tx[j] -= o.aj * o.n_cross_ft.x; Ty[j] -= o.aj * o.n_cross_ft.y;
        Tz[j] -= o.aj * o.n_cross_ft.z;
      }
      Fx[i] += fxi; Fy[i] += fyi; Fz[i] += fzi;
      Tx[i] += txi; Ty[i] += tyi; Tz[i] += tzi;
      if constexpr (Lubricated)
      {
        Lx[i] += lxi; Ly[i] += lyi; Lz[i] += lzi;
      }
    }
    overlap_flags[tid] = flag;
  }
}

void Simulation::reduce_and_sum_groups()
{
  const std::size_t n = p.size();
  const bool lub = s.lubrication.active();
  const int T = n_threads;
  double* l0 = buffers[0].data() + 6 * n;
  if (T > 1 || lub)  // one thread and dry: the forces are already in place
  {
#pragma omp parallel for schedule(static) if (n_threads > 1) num_threads(n_threads)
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
        for (int t = 0; t < T; ++t)
        {
          const double* b = buffers[t].data() + 6 * n;
          for (int c = 0; c < 3; ++c)
            l[c] += b[c * n + i];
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
#pragma omp parallel for schedule(static) if (n_threads > 1) num_threads(n_threads)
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
  pair_kn.resize(n_e);
  pair_eta_n.resize(n_e);
  pair_r_eff.resize(n_e);
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t e = list.offset[i]; e < list.offset[i + 1]; ++e)
    {
      const std::uint32_t j = list.neighbour[e];
      const double R_eff = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
      const double m_eff = 1.0 / (p.inv_mass[i] + p.inv_mass[j]);
      const HertzMindlinPair pc = hertz_mindlin_pair(hm, R_eff, m_eff);
      pair_kn[e] = pc.k_n;
      pair_eta_n[e] = pc.eta_n;
      pair_r_eff[e] = R_eff;
    }
}

template void Simulation::pair_forces<false>();
template void Simulation::pair_forces<true>();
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
                   pair_kn[e], pair_eta_n[e], pair_r_eff[e]};
      // The history is advanced by one step inside the kernel; use a copy rolled back by v_t dt
      // being negligible for output. Forces are those of a kernel call on the stored history.
      double hx = list.hx[e], hy = list.hy[e], hz = list.hz[e];
      PairOutput o;
      if (s.lubrication.active())
        pair_interaction<true>(in, hm, s.lubrication, lub_volume, 0.0, hx, hy, hz, o);
      else
        pair_interaction<false>(in, hm, s.lubrication, lub_volume, 0.0, hx, hy, hz, o);
      out.push_back({i, j, d, o.fc, s.lubrication.active() ? o.fl : Vec3{}, o.overlap});
    }
  return out;
}

}  // namespace viscol::dem
