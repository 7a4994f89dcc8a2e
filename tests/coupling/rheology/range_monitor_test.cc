// RangeTally / RangeReport: sums by bound, extremes, fractions, the policy decision and the
// summary.json block; the shared collapse/out_of_range parameters.
#include "coupling/common/parameters.h"
#include "coupling/rheology/range_monitor.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace viscol;
using namespace viscol::rheology;

namespace
{
ValidityRange box() { return {0.01, 0.5, 1e-4, 0.1}; }

RangeReport report_of(const RangeTally& t, RangePolicy p = RangePolicy::warn, double f = 0.05)
{
  RangeReport r;
  r.tally = t;
  r.settings.policy = p;
  r.settings.max_fraction = f;
  r.weighting = "test measure";
  return r;
}
}  // namespace

TEST(RangeTally, SumsInsideAndOutsideByBound)
{
  RangeTally t(box());
  t.add(0.1, 0.01, 2.0);     // inside
  t.add(0.001, 0.01, 1.0);   // I_c below
  t.add(0.9, 1e-5, 0.5);     // I_c above and I_v below: counted once in outside
  t.add(0.2, 0.3, 0.25);     // I_v above
  t.add_unconfined(0.75);
  EXPECT_DOUBLE_EQ(t.flowing, 3.75);
  EXPECT_DOUBLE_EQ(t.outside, 1.75);
  EXPECT_DOUBLE_EQ(t.by_bound[Ic_below], 1.0);
  EXPECT_DOUBLE_EQ(t.by_bound[Ic_above], 0.5);
  EXPECT_DOUBLE_EQ(t.by_bound[Iv_below], 0.5);
  EXPECT_DOUBLE_EQ(t.by_bound[Iv_above], 0.25);
  EXPECT_EQ(t.samples, 4);
  EXPECT_DOUBLE_EQ(t.Ic_min, 0.001);
  EXPECT_DOUBLE_EQ(t.Ic_max, 0.9);
  EXPECT_DOUBLE_EQ(t.Iv_min, 1e-5);
  EXPECT_DOUBLE_EQ(t.Iv_max, 0.3);
  // The bounds are inclusive.
  RangeTally e(box());
  e.add(0.01, 0.1, 1.0);
  e.add(0.5, 1e-4, 1.0);
  EXPECT_DOUBLE_EQ(e.outside, 0.0);

  const RangeReport r = report_of(t);
  EXPECT_TRUE(r.calibrated());
  EXPECT_NEAR(r.fraction_outside(), 1.75 / 3.75, 1e-15);
  EXPECT_NEAR(r.fraction(Ic_below), 1.0 / 3.75, 1e-15);
  EXPECT_EQ(r.worst_bound(), Ic_below);
  EXPECT_TRUE(r.exceeded());
  const auto j = r.to_json();
  EXPECT_NEAR(j["fraction_outside"].get<double>(), 1.75 / 3.75, 1e-15);
  EXPECT_NEAR(j["fraction_by_bound"]["Iv_above_max"].get<double>(), 0.25 / 3.75, 1e-15);
  EXPECT_NEAR(j["extremes"]["Ic_max"].get<double>(), 0.9, 1e-15);
  EXPECT_NEAR(j["unconfined_fraction"].get<double>(), 0.75 / 4.5, 1e-15);
  EXPECT_NEAR(j["validity"]["Iv_max"].get<double>(), 0.1, 1e-15);
  EXPECT_EQ(j["policy"], "warn");
  EXPECT_TRUE(j["exceeded"].get<bool>());
}

TEST(RangeTally, MergeOfPartsEqualsTheWhole)
{
  RangeTally a(box()), b(box()), whole(box());
  const double states[][3] = {{0.1, 0.01, 1}, {0.6, 0.01, 2}, {0.05, 0.2, 3}, {0.003, 1e-6, 4}};
  for (int i = 0; i < 4; ++i)
  {
    (i % 2 ? a : b).add(states[i][0], states[i][1], states[i][2]);
    whole.add(states[i][0], states[i][1], states[i][2]);
  }
  a.merge(b);
  EXPECT_DOUBLE_EQ(a.flowing, whole.flowing);
  EXPECT_DOUBLE_EQ(a.outside, whole.outside);
  for (int k = 0; k < n_range_bounds; ++k)
    EXPECT_DOUBLE_EQ(a.by_bound[k], whole.by_bound[k]);
  EXPECT_DOUBLE_EQ(a.Ic_min, whole.Ic_min);
  EXPECT_DOUBLE_EQ(a.Iv_max, whole.Iv_max);
  EXPECT_EQ(a.samples, whole.samples);
  // Merging an empty tally (a rank with no flowing material) changes nothing.
  RangeTally empty(box());
  a.merge(empty);
  EXPECT_DOUBLE_EQ(a.Ic_min, whole.Ic_min);
  EXPECT_DOUBLE_EQ(a.Ic_max, whole.Ic_max);
}

TEST(RangeReport, PolicyWarnRefuseIgnore)
{
  RangeTally t(box());
  t.add(0.1, 0.01, 9.0);
  t.add(0.8, 0.01, 1.0);  // 10 % above Ic_max
  EXPECT_EQ(report_of(t, RangePolicy::warn, 0.2).enforce(), "");  // under the limit
  const std::string w = report_of(t, RangePolicy::warn, 0.05).enforce();
  EXPECT_NE(w.find("warning: 10 %"), std::string::npos) << w;
  EXPECT_NE(w.find("I_c > Ic_max"), std::string::npos) << w;
  EXPECT_EQ(report_of(t, RangePolicy::ignore, 0.05).enforce(), "");
  try
  {
    report_of(t, RangePolicy::refuse, 0.05).enforce();
    FAIL() << "refuse did not throw";
  }
  catch (const OutOfCalibratedRange& e)
  {
    const std::string m = e.what();
    EXPECT_NE(m.find("10 %"), std::string::npos) << m;
    EXPECT_NE(m.find("I_c > Ic_max"), std::string::npos) << m;
    EXPECT_NE(m.find("collapse/out_of_range"), std::string::npos) << m;
  }
  EXPECT_NO_THROW(report_of(t, RangePolicy::refuse, 0.2).enforce());
  // A fraction exactly at the limit is tolerated.
  EXPECT_NO_THROW(report_of(t, RangePolicy::refuse, 0.1).enforce());
}

TEST(RangeReport, UnboundedValidityReportsNoCalibratedRange)
{
  const ValidityRange unbounded = RheologyLaw::paper_default().validity();
  EXPECT_FALSE(is_calibrated(unbounded));
  EXPECT_TRUE(is_calibrated({0, 0.5, 0, 1e30}));
  EXPECT_TRUE(is_calibrated({1e-3, 1e30, 0, 1e30}));
  RangeTally t(unbounded);
  t.add(5.0, 3.0, 1.0);
  const RangeReport r = report_of(t, RangePolicy::refuse, 0.0);
  EXPECT_FALSE(r.calibrated());
  EXPECT_FALSE(r.exceeded());
  EXPECT_NO_THROW(r.enforce());
  const auto j = r.to_json();
  EXPECT_FALSE(j["calibrated"].get<bool>());
  EXPECT_TRUE(j["fraction_outside"].is_null());
  EXPECT_TRUE(j["validity"]["Ic_max"].is_null());
  EXPECT_NE(j["note"].get<std::string>().find("no calibrated range"), std::string::npos);
  EXPECT_NEAR(j["extremes"]["Ic_max"].get<double>(), 5.0, 1e-15);
  EXPECT_NE(r.line().find("no calibrated range"), std::string::npos);
  // Nothing flowed: no extremes, fraction 0, not exceeded even with a zero limit.
  const RangeReport none = report_of(RangeTally(box()), RangePolicy::refuse, 0.0);
  EXPECT_TRUE(none.to_json()["extremes"].is_null());
  EXPECT_EQ(none.fraction_outside(), 0.0);
  EXPECT_NO_THROW(none.enforce());
  // Not checked (e.g. Coulomb friction uses no I_c, I_v).
  RangeReport nc = report_of(t, RangePolicy::refuse, 0.0);
  nc.tally.range = box();
  nc.not_checked = "friction coulomb";
  EXPECT_FALSE(nc.calibrated());
  EXPECT_NO_THROW(nc.enforce());
  EXPECT_FALSE(nc.to_json()["checked"].get<bool>());
}

TEST(RangeSettings, DeclaredOnceAndParsed)
{
  Parameters prm;
  RangeSettings::declare(prm);
  RangeSettings s = RangeSettings::parse(prm);
  EXPECT_EQ(s.policy, RangePolicy::warn);
  EXPECT_DOUBLE_EQ(s.max_fraction, 0.05);
  prm.set("collapse/out_of_range", "refuse");
  prm.set("collapse/out_of_range_fraction", "0.2");
  s = RangeSettings::parse(prm);
  EXPECT_EQ(s.policy, RangePolicy::refuse);
  EXPECT_DOUBLE_EQ(s.max_fraction, 0.2);
  EXPECT_THROW(prm.set("collapse/out_of_range", "maybe"), InputError);
  EXPECT_THROW(prm.set("collapse/out_of_range_fraction", "1.5"), InputError);
}

TEST(RangeReport, WeightedPercentilesIgnoreThinExtremes)
{
  RangeTally t(box());
  for (int i = 0; i < 98; ++i)
    t.add(0.2, 0.01, 1.0);  // the bulk
  t.add(1e9, 1e8, 1e-6);    // a thin fast film: extreme but negligible measure
  t.add(1e-7, 1e-9, 1e-6);
  const RangeReport r = report_of(t);
  EXPECT_DOUBLE_EQ(t.Ic_max, 1e9);
  // The bulk's bin [10^-0.7, 10^-0.6) holds every percentile from 1 % to 99 %.
  EXPECT_NEAR(r.percentile(0, 0.01), std::pow(10.0, -0.6), 1e-12);
  EXPECT_NEAR(r.percentile(0, 0.99), std::pow(10.0, -0.6), 1e-12);
  EXPECT_NEAR(r.percentile(1, 0.5), std::pow(10.0, -1.9), 1e-12);
  // Clipped to the extremes met; out-of-span values land in the end bins.
  EXPECT_DOUBLE_EQ(r.percentile(0, 1.0), 1e9);
  EXPECT_EQ(hist_bin(0.0), 0);
  EXPECT_EQ(hist_bin(1e-30), 0);
  EXPECT_EQ(hist_bin(1e30), n_hist_bins - 1);
  EXPECT_EQ(hist_bin(1.0), -hist_log10_min * hist_bins_per_decade);
  const auto j = r.to_json();
  EXPECT_NEAR(j["percentiles"]["Ic_p99"].get<double>(), std::pow(10.0, -0.6), 1e-12);
}
