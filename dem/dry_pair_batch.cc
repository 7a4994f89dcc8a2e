// The dry pair loop batched across rows (see dry_pair_batch.h). Compiled with
// -ffp-contract=off (dem/CMakeLists.txt): every fused multiply-add here is an explicit std::fma,
// placed where GCC fuses the per-row kernel's expressions (pair_interaction<false>), so both
// round alike.

#include "dem/dry_pair_batch.h"

#include <algorithm>
#include <cmath>

namespace viscol::dem
{
// The open row's sums into its force and torque (the per-row kernel's end of row; a row without
// contacts adds nothing, where that kernel adds zeros).
[[gnu::always_inline]] inline void DryPairBatch::close_row(const DryPairOutput& out)
{
  if (row == no_row)
    return;
  out.Fx[row] += fxi; out.Fy[row] += fyi; out.Fz[row] += fzi;
  out.Tx[row] += txi; out.Ty[row] += tyi; out.Tz[row] += tzi;
  fxi = fyi = fzi = txi = tyi = tzi = 0;
  row = no_row;
}

void DryPairBatch::finish(const DryPairInput& in, const DryPairOutput& out)
{
  evaluate(in, out);
  close_row(out);
}

// Contact q of the batch: pair_interaction<false> with the branch-free kernels. (A function, so
// that its locals are the inlined function's and not per-lane arrays of the simd loop, which made
// the vectoriser give up.)
[[gnu::always_inline]] inline void DryPairBatch::contact(const DryPairInput& in, std::uint32_t q)
{
  const std::int32_t i = bi[q], j = bj[q], e = be[q];
  const double ri = in.rad[i], rj = in.rad[j];
  const double rs = ri + rj;
  const double dist = std::sqrt(br2[q]);
  const double inv = 1.0 / dist;
  const Vec3 n{bdx[q] * inv, bdy[q] * inv, bdz[q] * inv};
  const double overlap = rs - dist;
  // Lever arms a = R - overlap/2; contact-point velocity v_i - v_j - (a_i w_i + a_j w_j) x n.
  const double a_i = std::fma(-overlap, 0.5, ri);
  const double a_j = std::fma(-overlap, 0.5, rj);
  const Vec3 s{std::fma(a_i, in.wx[i], a_j * in.wx[j]), std::fma(a_i, in.wy[i], a_j * in.wy[j]),
               std::fma(a_i, in.wz[i], a_j * in.wz[j])};
  const Vec3 sxn{std::fma(-s.z, n.y, s.y * n.z), std::fma(-s.x, n.z, s.z * n.x),
                 std::fma(-s.y, n.x, s.x * n.y)};
  const Vec3 v{(in.vx[i] - in.vx[j]) - sxn.x, (in.vy[i] - in.vy[j]) - sxn.y,
               (in.vz[i] - in.vz[j]) - sxn.z};
  const double vn = std::fma(v.z, n.z, std::fma(v.y, n.y, v.x * n.x));
  const Vec3 vt{std::fma(-vn, n.x, v.x), std::fma(-vn, n.y, v.y), std::fma(-vn, n.z, v.z)};
  const HertzMindlinPair pc = hertz_mindlin_pair_from(in.hm, in.kn[e], in.eta_n[e]);
  const double sd = std::sqrt(overlap);
  const double fn = hertz_tsuji_normal_select(pc, overlap, sd, -vn, in.hm.clip);
  Vec3 xi{in.hx[e], in.hy[e], in.hz[e]};
  const Vec3 ft = mindlin_tangential_select(pc, in.hm, xi, n, vt, sd, fn, in.dt);
  // overlap <= 0 (r^2 just below (R_i + R_j)^2, rounding): no force, the history cleared.
  const bool touching = overlap > 0;
  const Vec3 f{touching ? ft.x : 0.0, touching ? ft.y : 0.0, touching ? ft.z : 0.0};
  ofx[q] = touching ? std::fma(n.x, fn, ft.x) : 0.0;
  ofy[q] = touching ? std::fma(n.y, fn, ft.y) : 0.0;
  ofz[q] = touching ? std::fma(n.z, fn, ft.z) : 0.0;
  onx[q] = std::fma(f.z, n.y, -(f.y * n.z));  // n x F_t
  ony[q] = std::fma(f.x, n.z, -(f.z * n.x));
  onz[q] = std::fma(f.y, n.x, -(f.x * n.y));
  ohx[q] = touching ? xi.x : 0.0;
  ohy[q] = touching ? xi.y : 0.0;
  ohz[q] = touching ? xi.z : 0.0;
  oai[q] = a_i;
  oaj[q] = a_j;
  oov[q] = overlap;
  omn[q] = std::min(ri, rj);
}

void DryPairBatch::evaluate(const DryPairInput& in, const DryPairOutput& out)
{
  // Pass 2, to a multiple of `lanes` (no remainder loop; the slots past m are evaluated and
  // left unused).
  const std::uint32_t mm = m, padded = (m + lanes - 1) / lanes * lanes;
#pragma omp simd
  for (std::uint32_t q = 0; q < padded; ++q)
    contact(in, q);
  // Pass 3: in list order, as the per-row kernel.
  double *Fx = out.Fx, *Fy = out.Fy, *Fz = out.Fz, *Tx = out.Tx, *Ty = out.Ty, *Tz = out.Tz;
  for (std::uint32_t q = 0; q < mm; ++q)
  {
    const std::uint32_t i = static_cast<std::uint32_t>(bi[q]), j = static_cast<std::uint32_t>(bj[q]),
                        e = static_cast<std::uint32_t>(be[q]);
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
    const double ai = oai[q], aj = oaj[q];
    txi = std::fma(-ai, onx[q], txi);
    tyi = std::fma(-ai, ony[q], tyi);
    tzi = std::fma(-ai, onz[q], tzi);
    Tx[j] = std::fma(-aj, onx[q], Tx[j]);
    Ty[j] = std::fma(-aj, ony[q], Ty[j]);
    Tz[j] = std::fma(-aj, onz[q], Tz[j]);
    in.hx[e] = ohx[q];
    in.hy[e] = ohy[q];
    in.hz[e] = ohz[q];
  }
  m = 0;
}

}  // namespace viscol::dem
