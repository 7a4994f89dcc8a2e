#pragma once
// CollapseMetrics: the one piece of code that measures every collapse (DEM, depth-averaged,
// 2-D), so their numbers are comparable by construction. Each solver hands over the free-surface
// profile h(x) at each output time; this computes runout, final height, repose angle and front.
//
// Definitions (documented in docs/collapse_metrics.md):
// * front x_f(t): largest x with h(x) >= front_threshold (linear interpolation between samples).
// * runout L_inf = x_f at the last profile; relative runout (L_inf - L0)/L0.
// * final height H_inf = max h of the last profile.
// * repose angle: least-squares line through the last profile's points with
//   window_low * H_inf <= h <= window_high * H_inf on the flank that descends towards the front;
//   angle = atan(-slope) in degrees.
// * volume (per unit width) = integral of h dx (trapezoid); mass error = |V(t) - V(0)| / V(0).

#include "coupling/collapse/column.h"
#include "coupling/common/parameters.h"

#include <array>
#include <nlohmann/json.hpp>

#include <vector>

namespace viscol
{
struct SurfaceProfile
{
  double time = 0;           // s
  std::vector<double> x, h;  // m; x ascending
};

struct MetricsSettings
{
  double front_threshold = 1e-3;  // m
  double window_low = 0.2, window_high = 0.8;  // fractions of H_inf for the repose fit

  static void declare(Parameters& prm, const std::string& section = "metrics");
  /// d_mean converts the threshold given in grain diameters into metres.
  static MetricsSettings parse(const Parameters& prm, double d_mean, const std::string& section = "metrics");
};

struct CollapseMetrics
{
  double runout = 0, relative_runout = 0, final_height = 0;
  double repose_angle_deg = 0, repose_fit_r2 = 0;
  double repose_fit_x_min = 0, repose_fit_x_max = 0;
  int repose_fit_points = 0;
  double max_volume_error = 0;  // relative
  /// Extent of the final deposit where it is at least extent_fractions[k] H0 thick (m): the
  /// body's front, resolved where the runout's film of about a grain is not (a continuum mesh
  /// resolves a film of a few cells at best).
  static constexpr std::array<double, 3> extent_fractions{0.05, 0.1, 0.2};
  std::array<double, 3> extent{};
  std::vector<double> times, front;  // x_f(t)
  std::vector<double> volume;        // m^2, per unit width
  SurfaceProfile final_profile;

  /// summary.json block: names and units as in the README ("Outputs").
  nlohmann::ordered_json to_json() const;
};

/// Front position of one profile (m).
double front_position(const SurfaceProfile& p, double threshold);
/// Integral of h dx (m^2).
double profile_volume(const SurfaceProfile& p);

/// Measures a collapse from its profile history (first entry: the initial column).
CollapseMetrics measure_collapse(const ColumnGeometry& column,
                                 const std::vector<SurfaceProfile>& history,
                                 const MetricsSettings& settings);

}  // namespace viscol
