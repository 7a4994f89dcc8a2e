#include "coupling/rheology/range_monitor.h"

#include "coupling/common/parameters.h"

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <vector>

namespace viscol::rheology
{
namespace
{
std::string percent(double f)
{
  char b[32];
  std::snprintf(b, sizeof b, "%.3g %%", 100 * f);
  return b;
}

nlohmann::ordered_json bound_value(double v)
{
  return v >= unbounded_limit ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(v);
}

constexpr const char* bound_keys[n_range_bounds] = {"Ic_below_min", "Ic_above_max", "Iv_below_min",
                                                     "Iv_above_max"};
}  // namespace

const char* bound_name(RangeBound b)
{
  switch (b)
  {
    case Ic_below:
      return "I_c < Ic_min";
    case Ic_above:
      return "I_c > Ic_max";
    case Iv_below:
      return "I_v < Iv_min";
    case Iv_above:
      return "I_v > Iv_max";
    default:
      return "?";
  }
}

bool is_calibrated(const ValidityRange& r)
{
  return r.Ic_min > 0 || r.Iv_min > 0 || r.Ic_max < unbounded_limit || r.Iv_max < unbounded_limit;
}

std::string policy_name(RangePolicy p)
{
  switch (p)
  {
    case RangePolicy::warn:
      return "warn";
    case RangePolicy::refuse:
      return "refuse";
    case RangePolicy::ignore:
      return "ignore";
  }
  return "?";
}

void RangeSettings::declare(Parameters& prm, const std::string& s)
{
  prm.declare(s + "/out_of_range", "warn", Pattern::choice({"warn", "refuse", "ignore"}), "",
              "When more than out_of_range_fraction of the flowing material leaves the calibrated "
              "(I_c, I_v) range of the rheology: warn, refuse (the run fails), ignore");
  prm.declare(s + "/out_of_range_fraction", "0.05", Pattern::real(0, 1), "-",
              "Largest tolerated fraction of the flowing measure (volume x time) outside the "
              "calibrated range");
}

RangeSettings RangeSettings::parse(const Parameters& prm, const std::string& s)
{
  RangeSettings r;
  const std::string p = prm.get(s + "/out_of_range");
  r.policy = p == "refuse" ? RangePolicy::refuse : p == "ignore" ? RangePolicy::ignore : RangePolicy::warn;
  r.max_fraction = prm.get_double(s + "/out_of_range_fraction");
  return r;
}

namespace
{
/// JSON has no infinity: an empty range (no samples) keeps its +-inf as null.
nlohmann::json finite_or_null(double v)
{
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}
double from_finite_or_null(const nlohmann::json& j, double fallback)
{
  return j.is_null() ? fallback : j.get<double>();
}
}  // namespace

nlohmann::json tally_state(const RangeTally& r)
{
  nlohmann::json j;
  j["flowing"] = r.flowing;
  j["outside"] = r.outside;
  j["by_bound"] = std::vector<double>(r.by_bound, r.by_bound + n_range_bounds);
  j["unconfined"] = r.unconfined;
  j["Ic_min"] = finite_or_null(r.Ic_min);
  j["Ic_max"] = finite_or_null(r.Ic_max);
  j["Iv_min"] = finite_or_null(r.Iv_min);
  j["Iv_max"] = finite_or_null(r.Iv_max);
  j["samples"] = r.samples;
  j["Ic_hist"] = std::vector<double>(r.Ic_hist, r.Ic_hist + n_hist_bins);
  j["Iv_hist"] = std::vector<double>(r.Iv_hist, r.Iv_hist + n_hist_bins);
  j["joint"] = std::vector<double>(r.joint.measure.begin(), r.joint.measure.end());
  return j;
}

void restore_tally_state(const nlohmann::json& j, RangeTally& r)
{
  constexpr double infinity = std::numeric_limits<double>::infinity();
  r.flowing = j.at("flowing").get<double>();
  r.outside = j.at("outside").get<double>();
  const auto b = j.at("by_bound").get<std::vector<double>>();
  const auto hc = j.at("Ic_hist").get<std::vector<double>>();
  const auto hv = j.at("Iv_hist").get<std::vector<double>>();
  const auto hj = j.at("joint").get<std::vector<double>>();
  if (b.size() != n_range_bounds || hc.size() != std::size_t(n_hist_bins) ||
      hv.size() != std::size_t(n_hist_bins) || hj.size() != r.joint.measure.size())
    throw std::runtime_error("range tally of another size");
  std::copy(hj.begin(), hj.end(), r.joint.measure.begin());
  std::copy(b.begin(), b.end(), r.by_bound);
  std::copy(hc.begin(), hc.end(), r.Ic_hist);
  std::copy(hv.begin(), hv.end(), r.Iv_hist);
  r.unconfined = j.at("unconfined").get<double>();
  r.Ic_min = from_finite_or_null(j.at("Ic_min"), infinity);
  r.Ic_max = from_finite_or_null(j.at("Ic_max"), -infinity);
  r.Iv_min = from_finite_or_null(j.at("Iv_min"), infinity);
  r.Iv_max = from_finite_or_null(j.at("Iv_max"), -infinity);
  r.samples = j.at("samples").get<long>();
}

void RangeTally::merge(const RangeTally& o)
{
  flowing += o.flowing;
  outside += o.outside;
  for (int b = 0; b < n_range_bounds; ++b)
    by_bound[b] += o.by_bound[b];
  unconfined += o.unconfined;
  samples += o.samples;
  for (int k = 0; k < n_hist_bins; ++k)
  {
    Ic_hist[k] += o.Ic_hist[k];
    Iv_hist[k] += o.Iv_hist[k];
  }
  joint.add(o.joint);
  Ic_min = std::min(Ic_min, o.Ic_min);
  Ic_max = std::max(Ic_max, o.Ic_max);
  Iv_min = std::min(Iv_min, o.Iv_min);
  Iv_max = std::max(Iv_max, o.Iv_max);
}

double RangeReport::fraction_outside() const
{
  return tally.flowing > 0 ? tally.outside / tally.flowing : 0.0;
}

double RangeReport::fraction(RangeBound b) const
{
  return tally.flowing > 0 ? tally.by_bound[b] / tally.flowing : 0.0;
}

double RangeReport::percentile(int which, double q) const
{
  if (tally.samples == 0 || !(tally.flowing > 0))
    return 0;
  const double* h = which == 0 ? tally.Ic_hist : tally.Iv_hist;
  const double lo = which == 0 ? tally.Ic_min : tally.Iv_min, hi = which == 0 ? tally.Ic_max : tally.Iv_max;
  double total = 0;
  for (int k = 0; k < n_hist_bins; ++k)
    total += h[k];
  double sum = 0;
  int k = 0;
  for (; k < n_hist_bins - 1; ++k)
  {
    sum += h[k];
    if (sum >= q * total)
      break;
  }
  const double edge =
      std::pow(10.0, hist_log10_min + static_cast<double>(k + 1) / hist_bins_per_decade);
  return std::clamp(edge, lo, hi);
}

RangeBound RangeReport::worst_bound() const
{
  int worst = 0;
  for (int b = 1; b < n_range_bounds; ++b)
    if (tally.by_bound[b] > tally.by_bound[worst])
      worst = b;
  return static_cast<RangeBound>(worst);
}

nlohmann::ordered_json RangeReport::to_json() const
{
  using J = nlohmann::ordered_json;
  J j;
  const ValidityRange& v = tally.range;
  j["checked"] = not_checked.empty();
  j["calibrated"] = calibrated();
  if (!not_checked.empty())
    j["note"] = not_checked;
  else if (!calibrated())
    j["note"] = "no calibrated range (the rheology carries no validity box): nothing to compare";
  j["policy"] = policy_name(settings.policy);
  j["max_fraction"] = settings.max_fraction;
  j["validity"] = {{"Ic_min", v.Ic_min}, {"Ic_max", bound_value(v.Ic_max)},
                   {"Iv_min", v.Iv_min}, {"Iv_max", bound_value(v.Iv_max)}};
  j["weighting"] = weighting;
  j["flowing_measure"] = tally.flowing;
  j["measure_unit"] = measure_unit;
  j["samples"] = tally.samples;
  if (calibrated())
  {
    j["fraction_outside"] = fraction_outside();
    J by = J::object();
    for (int b = 0; b < n_range_bounds; ++b)
      by[bound_keys[b]] = fraction(static_cast<RangeBound>(b));
    j["fraction_by_bound"] = by;
    j["exceeded"] = exceeded();
  }
  else
  {
    j["fraction_outside"] = nullptr;
    j["fraction_by_bound"] = nullptr;
    j["exceeded"] = false;
  }
  if (tally.samples > 0)
    j["extremes"] = {{"Ic_min", tally.Ic_min}, {"Ic_max", tally.Ic_max},
                     {"Iv_min", tally.Iv_min}, {"Iv_max", tally.Iv_max}};
  else
    j["extremes"] = nullptr;
  // Measure-weighted percentiles: the extremes are often thin fast films of negligible measure.
  if (tally.samples > 0)
    j["percentiles"] = {{"Ic_p01", percentile(0, 0.01)}, {"Ic_p50", percentile(0, 0.5)},
                        {"Ic_p99", percentile(0, 0.99)}, {"Iv_p01", percentile(1, 0.01)},
                        {"Iv_p50", percentile(1, 0.5)}, {"Iv_p99", percentile(1, 0.99)}};
  else
    j["percentiles"] = nullptr;
  const double all = tally.flowing + tally.unconfined;
  j["unconfined_fraction"] = all > 0 ? tally.unconfined / all : 0.0;
  // Where the flow went (docs/closed_loop.md): the input of calibrate's target rule.
  j["joint_histogram"] = tally.joint.to_json(measure_unit);
  return j;
}

std::string RangeReport::line() const
{
  std::ostringstream s;
  s << "rheology range: ";
  if (!not_checked.empty())
    return s.str() + "not checked (" + not_checked + ")";
  if (tally.samples == 0)
    s << "no flowing material was measured";
  else
    s << "I_c in [" << tally.Ic_min << ", " << tally.Ic_max << "], I_v in [" << tally.Iv_min << ", "
      << tally.Iv_max << "] met (98 % of the flow: I_c in [" << percentile(0, 0.01) << ", "
      << percentile(0, 0.99) << "], I_v in [" << percentile(1, 0.01) << ", " << percentile(1, 0.99)
      << "])";
  if (!calibrated())
    return s.str() + "; no calibrated range";
  s << "; " << percent(fraction_outside()) << " of the flowing measure outside the calibrated "
    << "range I_c in [" << tally.range.Ic_min << ", " << tally.range.Ic_max << "], I_v in ["
    << tally.range.Iv_min << ", " << tally.range.Iv_max << "]";
  if (tally.outside > 0)
  {
    const RangeBound w = worst_bound();
    s << " (worst bound " << bound_name(w) << ": " << percent(fraction(w)) << ")";
  }
  return s.str();
}

std::string RangeReport::enforce() const
{
  if (!exceeded() || settings.policy == RangePolicy::ignore)
    return "";
  const RangeBound w = worst_bound();
  std::ostringstream s;
  s << percent(fraction_outside()) << " of the flowing material (" << weighting
    << ") left the calibrated range (limit collapse/out_of_range_fraction = "
    << percent(settings.max_fraction) << "), mostly " << bound_name(w) << " ("
    << percent(fraction(w)) << "; 98 % of the flow had I_c in [" << percentile(0, 0.01) << ", "
    << percentile(0, 0.99) << "], I_v in [" << percentile(1, 0.01) << ", " << percentile(1, 0.99)
    << "], calibrated I_c in ["
    << tally.range.Ic_min << ", " << tally.range.Ic_max << "], I_v in [" << tally.range.Iv_min
    << ", " << tally.range.Iv_max << "])";
  if (settings.policy == RangePolicy::refuse)
    throw OutOfCalibratedRange("refused (collapse/out_of_range = refuse): " + s.str() +
                               "; widen the calibration or set collapse/out_of_range = warn");
  return "warning: " + s.str();
}

}  // namespace viscol::rheology
