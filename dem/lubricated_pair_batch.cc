// The lubricated near pairs batched across rows (see lubricated_pair_batch.h). Compiled with
// -ffp-contract=off (dem/CMakeLists.txt): every fused multiply-add here is an explicit std::fma,
// placed where GCC fuses the per-row kernel's expressions (pair_interaction<true> inlined into
// Simulation::pair_forces<true, true, T>), so both round alike. (That instantiation fuses some
// sums differently from the dry one: a_i w_i + a_j w_j, (.) x n and v.n below differ from
// dry_pair_batch.cc.)

#include "dem/lubricated_pair_batch.h"

#include <algorithm>
#include <cmath>

namespace viscol::dem
{
// The open row's sums into its forces, torques, lubrication force and damping rate (the per-row
// kernel's end of row; a row without pairs adds nothing, where that kernel adds zeros).
template <bool Tangential>
[[gnu::always_inline]] inline void LubricatedPairBatch<Tangential>::close_row(
    const LubricatedPairOutput& out)
{
  if (row == no_row)
    return;
  out.Fx[row] += fxi; out.Fy[row] += fyi; out.Fz[row] += fzi;
  out.Tx[row] += txi; out.Ty[row] += tyi; out.Tz[row] += tzi;
  out.Lx[row] += lxi; out.Ly[row] += lyi; out.Lz[row] += lzi;
  if (out.rates)
    out.SN[row] += sni;
  fxi = fyi = fzi = txi = tyi = tzi = lxi = lyi = lzi = sni = 0;
  row = no_row;
}

template <bool Tangential>
void LubricatedPairBatch<Tangential>::finish(const LubricatedPairInput& in,
                                             const LubricatedPairOutput& out)
{
  evaluate(in, out);
  close_row(out);
}

// The pair geometry both kernels share (pair_interaction<true>): unit normal, overlap, lever
// arms a = R - overlap/2 and the contact-point velocity v_i - v_j - (a_i w_i + a_j w_j) x n, its
// normal and tangential parts.
namespace
{
struct Geometry
{
  Vec3 n, vt;
  double overlap, a_i, a_j, vn;
};

[[gnu::always_inline]] inline Geometry geometry(const LubricatedPairInput& in, std::int32_t i,
                                                std::int32_t j, double ri, double rj, double dx,
                                                double dy, double dz, double dist)
{
  Geometry g;
  const double inv = 1.0 / dist;
  g.n = {dx * inv, dy * inv, dz * inv};
  g.overlap = (ri + rj) - dist;
  g.a_i = std::fma(-g.overlap, 0.5, ri);
  g.a_j = std::fma(-g.overlap, 0.5, rj);
  const Vec3& n = g.n;
  const Vec3 s{std::fma(in.wx[j], g.a_j, in.wx[i] * g.a_i), std::fma(in.wy[j], g.a_j, in.wy[i] * g.a_i),
               std::fma(in.wz[j], g.a_j, in.wz[i] * g.a_i)};
  const Vec3 sxn{std::fma(s.y, n.z, -(s.z * n.y)), std::fma(s.z, n.x, -(s.x * n.z)),
                 std::fma(s.x, n.y, -(s.y * n.x))};
  const Vec3 v{(in.vx[i] - in.vx[j]) - sxn.x, (in.vy[i] - in.vy[j]) - sxn.y,
               (in.vz[i] - in.vz[j]) - sxn.z};
  g.vn = std::fma(v.z, n.z, std::fma(v.x, n.x, v.y * n.y));
  g.vt = {std::fma(-g.vn, n.x, v.x), std::fma(-g.vn, n.y, v.y), std::fma(-g.vn, n.z, v.z)};
  return g;
}
}  // namespace

// Pair q of the batch: pair_interaction<true, Tangential> with the branch-free kernels. Contact
// (overlap > 0): Hertz-Tsuji + Mindlin and the lubrication coefficients cached at gap_min;
// otherwise lubrication at max(gap, gap_min) only, no contact force, the history cleared where
// it is not zero already (a signed zero stays, as in the per-row kernel). F_l = -c_n v_n n -
// c_t v_t, its tangential part added to the contact's in the torque n x F_t. Rates: the pair's
// largest c/m and, at far-pair evaluations, both grains' (c_n + c_t)/m + c_t a^2/I.
template <bool Tangential>
template <bool Rates>
[[gnu::always_inline]] inline void LubricatedPairBatch<Tangential>::pair(
    const LubricatedPairInput& in, std::uint32_t q)
{
  const std::int32_t i = bi[q], j = bj[q], k = bk[q];
  const double ri = in.rad[i], rj = in.rad[j];
  const Geometry g = geometry(in, i, j, ri, rj, bdx[q], bdy[q], bdz[q], std::sqrt(br2[q]));
  const bool touching = g.overlap > 0;
  // Contact (evaluated for every pair, kept where touching).
  const HertzMindlinPair pc = hertz_mindlin_pair_from(in.hm, in.kn[k], in.eta_n[k]);
  const double sd = std::sqrt(g.overlap);
  const double fn = hertz_tsuji_normal_select(pc, g.overlap, sd, -g.vn, in.hm.clip);
  const double h0x = in.hx[k], h0y = in.hy[k], h0z = in.hz[k];
  Vec3 xi{h0x, h0y, h0z};
  const Vec3 ft = mindlin_tangential_select(pc, in.hm, xi, g.n, g.vt, sd, fn, in.dt);
  const Vec3 fc{touching ? ft.x : 0.0, touching ? ft.y : 0.0, touching ? ft.z : 0.0};
  ofx[q] = touching ? std::fma(g.n.x, fn, ft.x) : 0.0;
  ofy[q] = touching ? std::fma(g.n.y, fn, ft.y) : 0.0;
  ofz[q] = touching ? std::fma(g.n.z, fn, ft.z) : 0.0;
  const bool clear = h0x != 0 || h0y != 0 || h0z != 0;
  ohx[q] = touching ? xi.x : (clear ? 0.0 : h0x);
  ohy[q] = touching ? xi.y : (clear ? 0.0 : h0y);
  ohz[q] = touching ? xi.z : (clear ? 0.0 : h0z);
  // Lubrication.
  const LubricationPairConstants& kc = in.lub[k];
  const LubricationCoefficients free_gap =
      lubrication_coefficients_select(kc, in.gap_min, -g.overlap, Tangential, in.tangential_G_f);
  const double cn = touching ? kc.normal_at_min : free_gap.normal;
  const double ct = Tangential ? (touching ? kc.tangential_at_min : free_gap.tangential) : 0.0;
  const double cnvn = -cn * g.vn;
  olx[q] = std::fma(-ct, g.vt.x, cnvn * g.n.x);
  oly[q] = std::fma(-ct, g.vt.y, cnvn * g.n.y);
  olz[q] = std::fma(-ct, g.vt.z, cnvn * g.n.z);
  const Vec3 f{std::fma(-ct, g.vt.x, fc.x), std::fma(-ct, g.vt.y, fc.y),
               std::fma(-ct, g.vt.z, fc.z)};
  onx[q] = std::fma(g.n.y, f.z, -(g.n.z * f.y));  // n x F_t
  ony[q] = std::fma(g.n.z, f.x, -(g.n.x * f.z));
  onz[q] = std::fma(g.n.x, f.y, -(g.n.y * f.x));
  oai[q] = g.a_i;
  oaj[q] = g.a_j;
  oov[q] = g.overlap;
  omn[q] = std::min(ri, rj);
  const double rate_n = kc.inv_m_n * cn, rate_t = kc.inv_m_t * ct;
  orate[q] = rate_n < rate_t ? rate_t : rate_n;
  if constexpr (Rates)
  {
    const double cs = cn + ct;
    osi[q] = std::fma(in.im[i], cs, in.ii[i] * ((g.a_i * ct) * g.a_i));
    osj[q] = std::fma(cs, in.im[j], ((g.a_j * ct) * g.a_j) * in.ii[j]);
  }
}

template <bool Tangential>
void LubricatedPairBatch<Tangential>::evaluate(const LubricatedPairInput& in,
                                               const LubricatedPairOutput& out)
{
  // Pass 2, to a multiple of `lanes` (no remainder loop; the slots past m are evaluated and
  // left unused).
  const std::uint32_t mm = m, padded = (m + lanes - 1) / lanes * lanes;
  if (out.rates)
  {
#pragma omp simd
    for (std::uint32_t q = 0; q < padded; ++q)
      pair<true>(in, q);
  }
  else
  {
#pragma omp simd
    for (std::uint32_t q = 0; q < padded; ++q)
      pair<false>(in, q);
  }
  // Pass 3: in list order, as the per-row kernel.
  double *Fx = out.Fx, *Fy = out.Fy, *Fz = out.Fz, *Tx = out.Tx, *Ty = out.Ty, *Tz = out.Tz;
  double *Lx = out.Lx, *Ly = out.Ly, *Lz = out.Lz, *SN = out.SN;
  for (std::uint32_t q = 0; q < mm; ++q)
  {
    const std::uint32_t i = static_cast<std::uint32_t>(bi[q]), j = static_cast<std::uint32_t>(bj[q]),
                        k = static_cast<std::uint32_t>(bk[q]);
    if (i != row)
    {
      close_row(out);
      row = i;
    }
    const double overlap = oov[q], mn = omn[q];
    if (overlap > in.frac * mn && overlap > *out.flag_ratio * mn)
    {
      *out.flag_ratio = overlap / mn;
      *out.flag_i = i;
    }
    fxi += ofx[q]; fyi += ofy[q]; fzi += ofz[q];
    Fx[j] -= ofx[q]; Fy[j] -= ofy[q]; Fz[j] -= ofz[q];
    lxi += olx[q]; lyi += oly[q]; lzi += olz[q];
    Lx[j] -= olx[q]; Ly[j] -= oly[q]; Lz[j] -= olz[q];
    if (orate[q] > *out.lub_rate)
    {
      *out.lub_rate = orate[q];
      *out.lub_i = i;
    }
    if (out.rates)
    {
      sni += osi[q];
      SN[j] += osj[q];
    }
    const double ai = oai[q], aj = oaj[q];
    txi = std::fma(-ai, onx[q], txi);
    tyi = std::fma(-ai, ony[q], tyi);
    tzi = std::fma(-ai, onz[q], tzi);
    Tx[j] = std::fma(-aj, onx[q], Tx[j]);
    Ty[j] = std::fma(-aj, ony[q], Ty[j]);
    Tz[j] = std::fma(-aj, onz[q], Tz[j]);
    in.hx[k] = ohx[q];
    in.hy[k] = ohy[q];
    in.hz[k] = ohz[q];
  }
  m = 0;
}

template class LubricatedPairBatch<true>;
template class LubricatedPairBatch<false>;

}  // namespace viscol::dem
