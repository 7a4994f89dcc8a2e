#include "coupling/common/step_search.h"

#include "coupling/common/parameters.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace viscol
{
namespace
{
std::string short_number(double v)
{
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}
}  // namespace

std::string step_criterion(const StepProbe& probe, const std::vector<double>& reference,
                           const std::vector<StepTolerance>& tolerances)
{
  if (!probe.finished)
    return "blow-up: " + probe.failure;
  if (probe.values.size() != tolerances.size() || reference.size() != tolerances.size())
    throw std::logic_error("step search: a probe returned the wrong number of values");
  for (std::size_t k = 0; k < tolerances.size(); ++k)
  {
    const double v = probe.values[k], r = reference[k];
    const StepTolerance& t = tolerances[k];
    if (!std::isfinite(v))
      return "blow-up: " + t.name + " not finite";
    if (!(std::abs(v - r) <= std::max(t.relative * std::abs(r), t.absolute)))
      return "accuracy: " + t.name + " " + short_number(v) + " vs " + short_number(r);
  }
  return "";
}

StepSearchResult find_largest_stable_ratio(const std::function<StepProbe(double)>& probe,
                                           const std::vector<StepTolerance>& tolerances,
                                           const StepSearchSettings& s)
{
  if (!(s.reference_ratio > 0 && s.start_ratio > s.reference_ratio && s.growth > 1 &&
        s.resolution > 0 && s.max_ratio >= s.start_ratio))
    throw std::logic_error("step search: need 0 < reference < start <= max, growth > 1");
  StepSearchResult r;
  for (const auto& t : tolerances)
    r.names.push_back(t.name);
  const StepProbe ref = probe(s.reference_ratio);
  if (!ref.finished)
    throw std::runtime_error("step search: the reference run (ratio " +
                             short_number(s.reference_ratio) + ") did not finish: " + ref.failure);
  r.reference = ref.values;
  r.reference_seconds = ref.seconds;
  auto trial = [&](double ratio) {
    const StepProbe p = probe(ratio);
    StepTrial t;
    t.ratio = ratio;
    t.criterion = step_criterion(p, r.reference, tolerances);
    t.stable = t.criterion.empty();
    t.values = p.values;
    t.seconds = p.seconds;
    r.trials.push_back(t);
    return t;
  };
  // Bracketing upwards from the start ratio (downwards when the start already fails).
  double lo = 0, hi = std::numeric_limits<double>::infinity();
  std::string hi_criterion;
  StepTrial first = trial(s.start_ratio);
  if (first.stable)
  {
    lo = s.start_ratio;
    // Multiply by `growth` up to max_ratio, which is probed itself (a bounded parameter).
    for (double x = s.start_ratio; x < s.max_ratio;)
    {
      x = std::min(x * s.growth, s.max_ratio);
      const StepTrial t = trial(x);
      if (!t.stable)
      {
        hi = x;
        hi_criterion = t.criterion;
        break;
      }
      lo = x;
    }
  }
  else
  {
    hi = s.start_ratio;
    hi_criterion = first.criterion;
    for (double x = s.start_ratio / s.growth; x > s.reference_ratio * (1 + 1e-12); x /= s.growth)
    {
      const StepTrial t = trial(x);
      if (t.stable)
      {
        lo = x;
        break;
      }
      hi = x;
      hi_criterion = t.criterion;
    }
  }
  // Geometric bisection of [lo, hi].
  while (lo > 0 && std::isfinite(hi) && hi / lo > 1 + s.resolution)
  {
    const double mid = std::sqrt(lo * hi);
    const StepTrial t = trial(mid);
    if (t.stable)
      lo = mid;
    else
    {
      hi = mid;
      hi_criterion = t.criterion;
    }
  }
  r.largest_stable = lo;
  r.smallest_unstable = hi;
  r.limited_by = std::isfinite(hi) ? hi_criterion : "none up to the largest ratio probed";
  return r;
}

nlohmann::ordered_json StepSearchResult::to_json() const
{
  nlohmann::ordered_json j;
  j["largest_stable_ratio"] = largest_stable;
  j["smallest_unstable_ratio"] =
      std::isfinite(smallest_unstable) ? nlohmann::ordered_json(smallest_unstable) : nullptr;
  j["limited_by"] = limited_by;
  nlohmann::ordered_json ref = nlohmann::ordered_json::object();
  for (std::size_t k = 0; k < names.size() && k < reference.size(); ++k)
    ref[names[k]] = reference[k];
  j["reference"] = ref;
  j["reference_seconds"] = reference_seconds;
  nlohmann::ordered_json ts = nlohmann::ordered_json::array();
  for (const StepTrial& t : trials)
  {
    nlohmann::ordered_json v = nlohmann::ordered_json::object();
    for (std::size_t k = 0; k < names.size() && k < t.values.size(); ++k)
      v[names[k]] = std::isfinite(t.values[k]) ? nlohmann::ordered_json(t.values[k]) : nullptr;
    ts.push_back({{"ratio", t.ratio},
                  {"stable", t.stable},
                  {"criterion", t.criterion},
                  {"values", v},
                  {"seconds", t.seconds}});
  }
  j["trials"] = ts;
  return j;
}

std::vector<std::string> parse_word_list(const std::string& text)
{
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ','))
  {
    const auto a = item.find_first_not_of(" \t"), b = item.find_last_not_of(" \t");
    if (a != std::string::npos)
      out.push_back(item.substr(a, b - a + 1));
  }
  return out;
}

std::vector<double> parse_number_list(const std::string& text, const std::string& path)
{
  std::vector<double> out;
  for (const std::string& w : parse_word_list(text))
  {
    std::size_t used = 0;
    double v = 0;
    try
    {
      v = std::stod(w, &used);
    }
    catch (const std::exception&)
    {
      used = 0;
    }
    if (used != w.size() || !std::isfinite(v))
      throw InputError(path + ": '" + text + "' is not a comma-separated list of numbers");
    out.push_back(v);
  }
  if (out.empty())
    throw InputError(path + ": empty list");
  return out;
}

}  // namespace viscol
