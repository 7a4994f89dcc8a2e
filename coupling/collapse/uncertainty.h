#pragma once
// The calibration uncertainty of a continuum collapse: the same collapse run with every law of
// an ensemble drawn from the fitted parameters' covariance (rheology/law_sampler.h), its runout,
// H_inf and repose angle reported as the nominal value (the fitted law's run), the members' mean
// and their 68 % band (16th to 84th percentile). The solver is a callback: coupling never sees
// one. docs/closed_loop.md, "Calibration uncertainty".

#include "coupling/collapse/metrics.h"
#include "coupling/common/parameters.h"
#include "coupling/rheology/rheology_json.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace viscol
{
/// The band's quantiles: the central 68 % of the members (one standard deviation of a normal).
inline constexpr double band_low_quantile = 0.16, band_high_quantile = 0.84;

/// Section collapse: ensemble_size (0: off), ensemble_seed.
struct EnsembleSettings
{
  int size = 32;
  std::uint64_t seed = 1;
  static void declare(Parameters& prm, const std::string& section = "collapse");
  static EnsembleSettings parse(const Parameters& prm, const std::string& section = "collapse");
};

/// The q-quantile (q in [0, 1]) of `values`: linear interpolation between the order statistics
/// at position q (n - 1) (numpy's default, Hyndman-Fan type 7). NaN for no values.
double quantile(std::vector<double> values, double q);

struct Band
{
  double value = 0;  // the nominal run's
  double mean = 0, low = 0, high = 0, min = 0, max = 0;
  std::size_t n = 0;
  nlohmann::ordered_json to_json() const;
};
/// Mean, 16th and 84th percentiles, extremes of the members' values; `nominal` as the value.
Band band_68(const std::vector<double>& values, double nominal);

/// What one member's collapse gives back.
struct MemberResult
{
  CollapseMetrics metrics;
  bool at_rest = true;  // false: stopped by the time cap
};
using MemberRun = std::function<MemberResult(const rheology::RheologyLaw&)>;

/// results/uncertainty of a run: {"method": "calibration ensemble", ...} with the three bands
/// (runout_m, final_height_m, repose_angle_deg), the draw and its rejections, the members; or
/// {"method": "not estimated", "reason"} when the size is 0, the record has no parameter errors,
/// or fewer than two members ran. A member whose run throws (other than Interrupted, which goes
/// on up) is counted as failed with its message. `line` (if given) receives a one-line summary.
nlohmann::ordered_json calibration_ensemble(const rheology::RheologyRecord& record,
                                            const CollapseMetrics& nominal, const EnsembleSettings& settings,
                                            const MemberRun& run, std::string* line = nullptr);

nlohmann::ordered_json not_estimated(const std::string& reason);

}  // namespace viscol
