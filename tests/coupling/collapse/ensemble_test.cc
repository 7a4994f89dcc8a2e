// Ensemble statistics of a collapse measure (coupling/collapse/ensemble.h) against hand values.

#include "coupling/collapse/ensemble.h"

#include <gtest/gtest.h>

#include <cmath>

namespace viscol
{
TEST(CollapseEnsemble, MeanSampleDeviationAndStandardError)
{
  // 2, 4, 4, 4, 5, 5, 7, 9: mean 5, sum of squares 32, sample sd sqrt(32/7), se sd/sqrt(8).
  const EnsembleStatistic s = EnsembleStatistic::of({2, 4, 4, 4, 5, 5, 7, 9});
  EXPECT_DOUBLE_EQ(s.mean, 5);
  EXPECT_NEAR(s.standard_deviation, std::sqrt(32.0 / 7), 1e-14);
  EXPECT_NEAR(s.standard_error, std::sqrt(32.0 / 7) / std::sqrt(8.0), 1e-14);
  EXPECT_EQ(s.values.size(), 8u);
  const auto j = s.to_json();
  EXPECT_DOUBLE_EQ(j["mean"].get<double>(), 5);
  EXPECT_EQ(j["values"].size(), 8u);
}

TEST(CollapseEnsemble, OneValueOrANonFiniteOneHasNoSpread)
{
  const EnsembleStatistic one = EnsembleStatistic::of({21.5});
  EXPECT_DOUBLE_EQ(one.mean, 21.5);
  EXPECT_TRUE(std::isnan(one.standard_deviation));
  EXPECT_TRUE(one.to_json()["standard_error"].is_null());
  const EnsembleStatistic bad = EnsembleStatistic::of({1, NAN});
  EXPECT_TRUE(bad.to_json()["mean"].is_null());
  EXPECT_TRUE(bad.to_json()["values"][1].is_null());
  EXPECT_THROW(EnsembleStatistic::of({}), std::logic_error);
}

}  // namespace viscol
