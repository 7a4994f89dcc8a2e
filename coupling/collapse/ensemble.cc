#include "coupling/collapse/ensemble.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace viscol
{
EnsembleStatistic EnsembleStatistic::of(const std::vector<double>& v)
{
  if (v.empty())
    throw std::logic_error("EnsembleStatistic::of: no values");
  EnsembleStatistic s;
  s.values = v;
  const double n = static_cast<double>(v.size());
  double sum = 0;
  for (const double x : v)
    sum += x;
  s.mean = sum / n;
  if (v.size() < 2)
  {
    s.standard_deviation = s.standard_error = std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  double ss = 0;
  for (const double x : v)
    ss += (x - s.mean) * (x - s.mean);
  s.standard_deviation = std::sqrt(ss / (n - 1));
  s.standard_error = s.standard_deviation / std::sqrt(n);
  return s;
}

nlohmann::ordered_json EnsembleStatistic::to_json() const
{
  const auto number = [](double x) {
    return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
  };
  nlohmann::ordered_json j;
  j["values"] = nlohmann::ordered_json::array();
  for (const double x : values)
    j["values"].push_back(number(x));
  j["mean"] = number(mean);
  j["standard_deviation"] = number(standard_deviation);
  j["standard_error"] = number(standard_error);
  return j;
}

}  // namespace viscol
