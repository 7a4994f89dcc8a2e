#pragma once
// Statistics of time series from a sheared cell: block-averaged standard errors of correlated
// samples and the detection of the statistically steady window.
//
// * Block averaging (Flyvbjerg & Petersen, J. Chem. Phys. 91, 461 (1989)): the series is halved
//   repeatedly by averaging neighbouring pairs; the naive standard error of the block means grows
//   with the block size until blocks are longer than the correlation time. We take the largest
//   estimate over the levels that still have at least `min_blocks` blocks (conservative).
// * Truncation of the start-up transient by the marginal standard error rule MSER-5
//   (White, Simulation 69 (1997)): on batch means of 5 samples, the truncation point d minimises
//   sum_{k>=d} (y_k - ybar_d)^2 / (n - d)^2, restricted to the first half of the series.
// * Stationarity check: the retained window is steady when, for every monitored series, the
//   means of its two halves agree within `z_max` combined standard errors (no drift) and so do
//   the mean of its middle third and that of the outer two thirds joined (no hump or trough:
//   a slow swing of the bed that the halves, each holding half of it, do not see).

#include <cstddef>
#include <vector>

namespace viscol::dem::measure
{
struct MeanError
{
  double mean = 0;
  double error = 0;  // standard error of the mean (block averaged)
  std::size_t n = 0;
};

/// Mean of x[begin, end) with its block-averaged standard error.
MeanError block_average(const std::vector<double>& x, std::size_t begin, std::size_t end,
                        std::size_t min_blocks = 8);

/// MSER-5 truncation index into x (a multiple of 5; at most half of x).
std::size_t mser_truncation(const std::vector<double>& x, std::size_t batch = 5);

struct SteadyWindow
{
  bool steady = false;
  std::size_t start = 0;     // first sample of the steady window
  double max_z = 0;          // largest z of the two tests (halves; middle third vs outer thirds)
};

/// The steady window common to all `series` (same length): starts at the latest MSER truncation,
/// spans at least `min_samples`, and passes the two-halves check for each series.
SteadyWindow detect_steady(const std::vector<const std::vector<double>*>& series,
                           std::size_t min_samples, double z_max = 3.0);

}  // namespace viscol::dem::measure
