#pragma once
// Comparison of collapse runs (DEM, depth-averaged, 2-D) from their summary.json files: the
// same metrics side by side, and differences against a reference run.
//
// Profile difference: both final profiles h(x) are sampled on a common grid over [0, X], X the
// larger runout plus 10 %; L1 = (1/X) int |h - h_ref| dx / H0 and max = max |h - h_ref| / H0.
// Front difference: x_f(t) of the run interpolated at the reference's times (within both runs'
// time spans); RMS and max of the difference, divided by L0.

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>
#include <vector>

namespace viscol
{
struct CollapseRun
{
  std::string label;        // folder name or user label
  std::string model;        // collapse/model of the run
  nlohmann::ordered_json summary;
};

/// Reads DIR/summary.json; throws InputError when missing or not a collapse summary.
CollapseRun read_collapse_run(const std::string& directory);

struct ComparisonSettings
{
  std::string reference = "dem";  // a label, or a model name (first run of that model)
  double experiment_repose_angle_deg = 24.1;  // the paper's FAM experiment (section 4.3)
  bool compare_with_experiment = true;
  /// The 2-D model's calibration band: linearised from a depth-averaged ensemble on the same law
  /// in the comparison (see run_uncertainty), or not estimated.
  bool linearised_2d_uncertainty = true;
};

/// compare.json's `uncertainty` of `run`: its own calibration ensemble (results/uncertainty of a
/// depth-averaged run: runout_m, repose_angle_deg, final_height_m as {value, mean, low, high},
/// method, n); for a 2-D run (with `linearised`) the depth-averaged ensemble of the same law
/// (collapse/rheology and collapse/rheology_law) and column among `runs` carried over linearly:
/// runout_m and final_height_m by its relative offsets low/value, high/value (the 2-D model's
/// sensitivity to the law's parameters taken as the depth-averaged model's; no 2-D member is
/// run), the angle not estimated (`not_estimated`: {"repose_angle_deg": why}); otherwise
/// {"method": "not estimated", "reason"}. A metric without a band is absent.
nlohmann::ordered_json run_uncertainty(const CollapseRun& run, const std::vector<CollapseRun>& runs,
                                       bool linearised);

/// A target |d| <= limit judged with the 68 % band [low, high] of d: met when the whole band
/// meets it, missed when none of it does, not resolved when the band reaches across a limit (a
/// band wider than the target, 2 limit, always does). Without a band (low, high NaN): met or
/// missed on the value d. A NaN value is missed.
enum class Verdict
{
  met,
  missed,
  not_resolved
};
Verdict judge_target(double value, double limit, double low = std::nan(""), double high = std::nan(""));
const char* verdict_name(Verdict v);

/// compare.json content: per run the metrics, relative differences to the reference, profile
/// and front differences; `reference` names the run used.
nlohmann::ordered_json compare_runs(const std::vector<CollapseRun>& runs,
                                    const ComparisonSettings& settings);

/// The comparison as a Markdown table (what `viscol compare` prints and report.md embeds).
std::string comparison_markdown(const nlohmann::ordered_json& comparison);

/// Linear interpolation of (x, y) at xi; outside the range: y at the nearest end, or `outside`
/// when given.
double interpolate(const std::vector<double>& x, const std::vector<double>& y, double xi);

}  // namespace viscol
