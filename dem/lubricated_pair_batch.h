#pragma once
// The near entries of the explicit lubricated pair loop (contacts and the lubrication-only pairs
// that may touch before the next rebuild), vectorised across rows as the dry loop is
// (dry_pair_batch.h):
//   pass 1 (add_row, per row, branch-free): separation and r^2 of every near entry; the entries
//          within the lubrication range R_i + R_j + gap_max are kept (row, neighbour, near slot,
//          x_i - x_j, r^2), the others' history cleared;
//   pass 2 (one simd loop per batch): per pair the Hertz-Tsuji normal and Mindlin tangential
//          forces where the grains overlap (the branch-free twins of hertz_mindlin.h) and the
//          lubrication of Eq. 2.2a,b / 2.3 / 2.5 at max(gap, gap_min)
//          (lubrication_coefficients_select, lubrication.h; the coefficients cached at gap_min
//          where the grains overlap), the force on i, n x (tangential forces), the lever arms,
//          the pair's c/m and, at far-pair evaluations, both grains' damping rates (the
//          Gershgorin terms of check_blow_up);
//   pass 3 (in list order): i's sums, -F on j, the torques, the lubrication force, the rates,
//          the overlap flag.
// The per-row kernel (pair_interaction<true> in simulation_forces.cc) does the same in the same
// order; this file is compiled with -ffp-contract=off and fuses with std::fma exactly the
// products GCC fuses there, so forces, histories and trajectories are the same to the bit
// (docs/dem.md, "Lubricated near pairs").

#include "dem/contact/hertz_mindlin.h"
#include "dem/contact/lubrication.h"
#include "dem/vec3.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace viscol::dem
{
struct LubricatedPairInput
{
  const double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz, *rad;
  const double *im, *ii;      // per grain: inverse mass and inertia (the damping rates)
  const double *kn, *eta_n;   // per near slot (cached at rebuild)
  const LubricationPairConstants* lub;  // per near slot
  const std::uint32_t *off;   // rows of near slots
  const std::uint32_t *nb;    // per near slot: the neighbour
  const std::uint8_t* img;    // per near slot: the periodic image
  const Vec3* shift;
  double *hx, *hy, *hz;  // per near slot: the tangential history, updated
  HertzMindlinCoefficients hm;
  double dt;
  double frac;     // max_overlap_fraction: the overlap flag's threshold
  double gap_min;  // m
  double gap_max;  // m
  bool tangential_G_f;
};

/// Where the forces go (one thread's buffers), the grain damping rates (SN, written only when
/// `rates`: far-pair evaluations), the overlap flag (largest overlap / min(R_i, R_j) above
/// `frac`, and its row) and the largest c/m of a pair with its row (lub_rate, lub_i).
struct LubricatedPairOutput
{
  double *Fx, *Fy, *Fz, *Tx, *Ty, *Tz, *Lx, *Ly, *Lz, *SN;
  bool rates;
  double* flag_ratio;
  std::size_t* flag_i;
  double* lub_rate;
  std::size_t* lub_i;
};

template <bool Tangential>
class LubricatedPairBatch
{
public:
  static constexpr std::uint32_t size = 64;
  static constexpr std::uint32_t lanes = 16;  // the simd loop's pairs per iteration (zmm x 2)
  static_assert(size % lanes == 0);

  /// Pass 1 of row i; evaluates the batch first when the row's entries would not fit.
  void add_row(const LubricatedPairInput& in, std::uint32_t i, const LubricatedPairOutput& out)
  {
    const double xi = in.x[i], yi = in.y[i], zi = in.z[i], ri = in.rad[i];
    for (std::uint32_t c0 = in.off[i]; c0 < in.off[i + 1]; c0 += size)
    {
      const std::uint32_t c1 = std::min(in.off[i + 1], c0 + size);
      if (m + (c1 - c0) > size)
        evaluate(in, out);
      for (std::uint32_t k = c0; k < c1; ++k)
      {
        const std::uint32_t j = in.nb[k];
        const Vec3& sh = in.shift[in.img[k]];
        const double dx = xi - in.x[j] + sh.x, dy = yi - in.y[j] + sh.y,
                     dz = zi - in.z[j] + sh.z;
        const double r2 = std::fma(dz, dz, std::fma(dx, dx, dy * dy));
        const double reach = ri + in.rad[j] + in.gap_max;
        const bool inside = r2 < reach * reach;
        bi[m] = static_cast<std::int32_t>(i);
        bj[m] = static_cast<std::int32_t>(j);
        bk[m] = static_cast<std::int32_t>(k);
        bdx[m] = dx;
        bdy[m] = dy;
        bdz[m] = dz;
        br2[m] = r2;
        m += inside ? 1 : 0;
        const double keep = inside ? 1.0 : 0.0;  // no history outlives its pair's reach
        in.hx[k] *= keep;
        in.hy[k] *= keep;
        in.hz[k] *= keep;
      }
    }
  }
  /// After the thread's last row: the batch left and the last row's sums.
  void finish(const LubricatedPairInput& in, const LubricatedPairOutput& out);

private:
  void evaluate(const LubricatedPairInput& in, const LubricatedPairOutput& out);
  template <bool Rates>
  [[gnu::always_inline]] inline void pair(const LubricatedPairInput& in, std::uint32_t q);
  [[gnu::always_inline]] inline void close_row(const LubricatedPairOutput& out);

  static constexpr std::uint32_t no_row = ~std::uint32_t{0};
  std::uint32_t m = 0;  // pairs in the batch
  // Pass 1: the batch (row, neighbour, near slot, x_i - x_j, r^2) in list order. Signed: the
  // gathers then take 32-bit indices. Zero at first: the simd loops run to a multiple of
  // `lanes` past their counts, on slots that hold a valid index (0 or an earlier pair's).
  alignas(64) std::int32_t bi[size] = {}, bj[size] = {}, bk[size] = {};
  alignas(64) double bdx[size] = {}, bdy[size] = {}, bdz[size] = {}, br2[size] = {};
  // Pass 2: contact force on i, lubrication force on i, n x (F_t contact + lubrication), history,
  // lever arms, overlap, min(R_i, R_j), the pair's largest c/m, the two grains' damping rates.
  alignas(64) double ofx[size], ofy[size], ofz[size], olx[size], oly[size], olz[size];
  alignas(64) double onx[size], ony[size], onz[size], oai[size], oaj[size], oov[size], omn[size];
  alignas(64) double ohx[size], ohy[size], ohz[size], orate[size], osi[size], osj[size];
  // Pass 3: the row whose sums are open (written at the first pair of a later row).
  std::uint32_t row = no_row;
  double fxi = 0, fyi = 0, fzi = 0, txi = 0, tyi = 0, tzi = 0, lxi = 0, lyi = 0, lzi = 0,
         sni = 0;
};

extern template class LubricatedPairBatch<true>;
extern template class LubricatedPairBatch<false>;

}  // namespace viscol::dem
