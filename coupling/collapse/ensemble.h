#pragma once
// Statistics of a collapse measure over an ensemble of runs that differ only in their random
// packing (dem_collapse/seeds): every run's value, the mean, the sample standard deviation
// (N - 1 in the denominator) and the standard error of the mean, sd / sqrt(N).

#include <nlohmann/json.hpp>

#include <vector>

namespace viscol
{
struct EnsembleStatistic
{
  std::vector<double> values;
  double mean = 0;
  double standard_deviation = 0;  // NaN for fewer than two values
  double standard_error = 0;     // standard_deviation / sqrt(N); NaN as it

  /// The statistic of `values` (at least one; a non-finite value makes mean, sd and se NaN).
  static EnsembleStatistic of(const std::vector<double>& values);
  /// {"values", "mean", "standard_deviation", "standard_error"} (NaN written as null).
  nlohmann::ordered_json to_json() const;
};

}  // namespace viscol
