#pragma once
// The dry pair loop (no lubrication, every list entry a row slot), vectorised across rows.
//
// A row of the dry half list has ~4 entries and ~2.6 contacts, too few for SIMD within a row; so
// the contacts of consecutive rows are collected into a batch of up to `size` contacts and the
// contact law is evaluated for the whole batch in one `omp simd` loop:
//   pass 1 (add_row, per row, branch-free): separation and r^2 of every entry; the entries in
//          reach are kept (row, neighbour, entry, x_i - x_j, r^2), the others' history cleared;
//   pass 2 (one simd loop per batch): the inputs gathered by i, j and entry, Hertz-Tsuji normal
//          and Mindlin tangential forces with the branch-free twins of hertz_mindlin.h;
//   pass 3 (in list order): i's sums, -F on j, the torques, the history, the overlap flag.
// The per-row kernel (pair_interaction in simulation_forces.cc) does the same in the same order;
// this file is compiled with -ffp-contract=off and the twins fuse with std::fma exactly the
// products that GCC fuses there, so the forces, histories and trajectories are the same to the
// bit (docs/dem.md, "Dry pair kernel").

#include "dem/contact/hertz_mindlin.h"
#include "dem/vec3.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace viscol::dem
{
struct DryPairInput
{
  const double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz, *rad;
  const double *kn, *eta_n;  // per list entry (cached at rebuild)
  const std::uint32_t *off, *nb;
  const std::uint8_t* img;
  const Vec3* shift;
  double *hx, *hy, *hz;  // per list entry: the tangential history, updated
  HertzMindlinCoefficients hm;
  double dt;
  double frac;  // max_overlap_fraction: the overlap flag's threshold
};

/// Where the forces go (one thread's buffers) and the overlap flag (largest overlap / min(R_i,
/// R_j) above `frac`, and its row).
struct DryPairOutput
{
  double *Fx, *Fy, *Fz, *Tx, *Ty, *Tz;
  double* flag_ratio;
  std::size_t* flag_i;
};

class DryPairBatch
{
public:
  static constexpr std::uint32_t size = 64;
  static constexpr std::uint32_t lanes = 16;  // the simd loop's contacts per iteration (zmm x 2)
  static_assert(size % lanes == 0);

  /// Pass 1 of row i; evaluates the batch first when the row's entries would not fit. (Inline:
  /// it is called for every row. Its one sum of products is an explicit std::fma, so it rounds
  /// alike with or without contraction.)
  void add_row(const DryPairInput& in, std::uint32_t i, const DryPairOutput& out)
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
        const double reach = ri + in.rad[j];
        const bool inside = r2 < reach * reach;
        bi[m] = static_cast<std::int32_t>(i);
        bj[m] = static_cast<std::int32_t>(j);
        be[m] = static_cast<std::int32_t>(k);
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
  void finish(const DryPairInput& in, const DryPairOutput& out);

private:
  void evaluate(const DryPairInput& in, const DryPairOutput& out);
  [[gnu::always_inline]] inline void contact(const DryPairInput& in, std::uint32_t q);
  [[gnu::always_inline]] inline void close_row(const DryPairOutput& out);

  static constexpr std::uint32_t no_row = ~std::uint32_t{0};
  std::uint32_t m = 0;  // contacts in the batch
  // Pass 1: the batch (row, neighbour, entry, x_i - x_j, r^2).
  // (Signed: the gathers then take 32-bit indices.) Zero at first: the simd loop runs to a
  // multiple of `lanes`, past m, on slots that hold a valid index (0 or an earlier contact's).
  alignas(64) std::int32_t bi[size] = {}, bj[size] = {}, be[size] = {};
  alignas(64) double bdx[size] = {}, bdy[size] = {}, bdz[size] = {}, br2[size] = {};
  // Pass 2: contact force on i, n x F_t, history, lever arms, overlap, min(R_i, R_j).
  alignas(64) double ofx[size], ofy[size], ofz[size], onx[size], ony[size], onz[size];
  alignas(64) double ohx[size], ohy[size], ohz[size], oai[size], oaj[size], oov[size], omn[size];
  // Pass 3: the row whose sums are open (written at the first contact of a later row).
  std::uint32_t row = no_row;
  double fxi = 0, fyi = 0, fzi = 0, txi = 0, tyi = 0, tzi = 0;
};

}  // namespace viscol::dem
