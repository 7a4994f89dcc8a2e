#pragma once
// The joint histogram of a continuum collapse's flowing measure over (I_c, I_v): where the flow
// went, so that `viscol calibrate` can put shear cells there (docs/closed_loop.md).
//
// Each axis has n_flow_classes classes: class 0 is I = 0 (or NaN: no logarithm; a dry law's
// I_v = 0 lands here), class 1 is 0 < I < 10^flow_log10_min, classes 2 .. n_flow_log_bins + 1
// are the log bins [10^(flow_log10_min + k / flow_bins_per_decade), next edge), and the last
// class is I >= 10^flow_log10_max. The measure of I_c class i and I_v class j is
// measure[i * n_flow_classes + j].

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <string>

namespace viscol::rheology
{
constexpr int flow_bins_per_decade = 4;
constexpr int flow_log10_min = -7, flow_log10_max = 2;
constexpr int n_flow_log_bins = (flow_log10_max - flow_log10_min) * flow_bins_per_decade;  // 36
constexpr int flow_class_zero = 0;                        // I = 0 (or NaN)
constexpr int flow_class_under = 1;                       // 0 < I < 10^flow_log10_min
constexpr int flow_class_first_log = 2;                   // the first log bin
constexpr int flow_class_over = n_flow_log_bins + 2;      // I >= 10^flow_log10_max
constexpr int n_flow_classes = n_flow_log_bins + 3;       // 39

/// The class of I given l = log10(I) (only read when I > 0). Exact powers of ten fall on their
/// bin's lower edge (log10 is exact there).
inline int flow_class(double I, double l)
{
  if (!(I > 0))
    return flow_class_zero;
  const double b = (l - flow_log10_min) * flow_bins_per_decade;
  return b < 0 ? flow_class_under
               : b >= n_flow_log_bins ? flow_class_over : flow_class_first_log + static_cast<int>(b);
}
inline int flow_class(double I) { return flow_class(I, I > 0 ? std::log10(I) : 0.0); }

/// Lower edge of log bin k (k = 0 .. n_flow_log_bins; k = n_flow_log_bins is the upper edge).
inline double flow_edge(int k)
{
  return std::pow(10.0, flow_log10_min + static_cast<double>(k) / flow_bins_per_decade);
}

struct FlowHistogram
{
  std::array<double, n_flow_classes * n_flow_classes> measure{};

  double& at(int ic, int iv) { return measure[ic * n_flow_classes + iv]; }
  double at(int ic, int iv) const { return measure[ic * n_flow_classes + iv]; }
  double total() const;
  void add(const FlowHistogram& o);
  /// Adds o scaled by `factor` (e.g. 1 / o.total(): every run counts equally).
  void add_scaled(const FlowHistogram& o, double factor);

  /// The block results/rheology_range/joint_histogram of summary.json.
  nlohmann::ordered_json to_json(const std::string& measure_unit) const;
  /// Reads that block back; throws InputError("<origin>: joint_histogram: why") for another
  /// layout (bins per decade, span, shape) or a negative or non-finite measure.
  static FlowHistogram from_json(const nlohmann::json& j, const std::string& origin);
};

}  // namespace viscol::rheology
