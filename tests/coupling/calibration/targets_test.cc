// The target rule (coupling/calibration/targets.h, docs/closed_loop.md) on synthetic flow
// histograms: the exact targets, their order, coverage, the dry row, the reach, the budget.
#include "coupling/calibration/targets.h"
#include "coupling/rheology/flow_histogram.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using namespace viscol;
using namespace viscol::calibration;
using rheology::flow_class;
using rheology::FlowHistogram;
using rheology::ValidityRange;

namespace
{
const ValidityRange unbounded{0, 1e30, 0, 1e30};

/// The bin holding (I_c, I_v). Class centres used below: I_c 0.12 -> class 26, centre
/// 10^-0.875 = 0.1334; the next classes 27, 28 have centres 10^-0.625, 10^-0.375; I_v 0.012 ->
/// class 22, centre 0.01334; 0.0012 -> class 18, centre 0.001334.
double& bin(FlowHistogram& h, double Ic, double Iv) { return h.at(flow_class(Ic), flow_class(Iv)); }

void expect_target(const Target& t, double Ic, double Iv, double measure)
{
  EXPECT_DOUBLE_EQ(t.I_c, Ic);
  EXPECT_DOUBLE_EQ(t.I_v, Iv);
  EXPECT_DOUBLE_EQ(t.measure, measure);
}
}  // namespace

TEST(Targets, OneBinGivesOneTargetAtItsCentreRoundedToTwoDigits)
{
  FlowHistogram h;
  bin(h, 0.12, 0.012) = 1.0;
  const TargetChoice c = choose_targets(h, {}, unbounded, 3);
  ASSERT_EQ(c.targets.size(), 1u);  // nothing left to cover: the budget is not spent
  expect_target(c.targets[0], 0.13, 0.013, 1.0);
  EXPECT_DOUBLE_EQ(c.flowing, 1.0);
  EXPECT_DOUBLE_EQ(c.uncovered_before, 1.0);
  EXPECT_DOUBLE_EQ(c.uncovered_after, 0.0);
  EXPECT_DOUBLE_EQ(c.beyond_reach, 0.0);
  EXPECT_DOUBLE_EQ(c.outside_box_before, 0.0);  // an unbounded box: nothing outside
  const auto j = c.to_json();
  EXPECT_NEAR(j["targets"][0]["St"].get<double>(), 0.13 * 0.13 / 0.013, 1e-12);
  EXPECT_DOUBLE_EQ(j["fraction_uncovered_after"].get<double>(), 0.0);
  EXPECT_TRUE(choose_targets(h, {}, unbounded, 0).targets.empty());
}

TEST(Targets, TheTargetIsTheMeasureWeightedCentreAndTiesGoToTheLowerIndex)
{
  // Two neighbours (0.25 decades apart, inside the factor 2 = 0.301 decades): each covers the
  // other, so both have the gain 4; the lower I_c class is taken, the target is weighted.
  FlowHistogram h;
  h.at(26, 22) = 3.0;
  h.at(27, 22) = 1.0;
  TargetChoice c = choose_targets(h, {}, unbounded, 5);
  ASSERT_EQ(c.targets.size(), 1u);
  expect_target(c.targets[0], 0.15, 0.013, 4.0);  // 10^((3 (-0.875) - 0.625) / 4) = 0.154
  h.at(26, 22) = 1.0;
  h.at(27, 22) = 3.0;
  c = choose_targets(h, {}, unbounded, 5);
  ASSERT_EQ(c.targets.size(), 1u);
  expect_target(c.targets[0], 0.21, 0.013, 4.0);  // 10^((-0.875 - 3 (0.625)) / 4) = 0.205

  // Two equal bins far apart: the lower I_c class first.
  FlowHistogram t;
  t.at(18, 22) = 1.0;
  t.at(26, 22) = 1.0;
  c = choose_targets(t, {}, unbounded, 1);
  ASSERT_EQ(c.targets.size(), 1u);
  expect_target(c.targets[0], 0.0013, 0.013, 1.0);
  EXPECT_DOUBLE_EQ(c.uncovered_after, 1.0);
}

TEST(Targets, TheLargestUncoveredNeighbourhoodComesFirst)
{
  // A block of three bins of 2 (6 together, only the middle one covers all three) beats a single
  // bin of 5; with a budget of 1 only the block gets its cell.
  FlowHistogram h;
  h.at(26, 22) = 2.0;
  h.at(27, 22) = 2.0;
  h.at(28, 22) = 2.0;
  bin(h, 0.012, 0.0012) = 5.0;
  TargetChoice c = choose_targets(h, {}, unbounded, 2);
  ASSERT_EQ(c.targets.size(), 2u);
  expect_target(c.targets[0], 0.24, 0.013, 6.0);   // the middle centre 10^-0.625 = 0.237
  expect_target(c.targets[1], 0.013, 0.0013, 5.0);
  EXPECT_DOUBLE_EQ(c.uncovered_after, 0.0);
  c = choose_targets(h, {}, unbounded, 1);
  ASSERT_EQ(c.targets.size(), 1u);
  expect_target(c.targets[0], 0.24, 0.013, 6.0);
  EXPECT_DOUBLE_EQ(c.uncovered_after, 5.0);
}

TEST(Targets, ExistingPointsCoverWithinTheFactorAndOnlyTheirOwnRow)
{
  FlowHistogram h;
  bin(h, 0.12, 0.012) = 1.0;
  // A point within a factor 2 of the bin's centre covers it: nothing to run.
  TargetChoice c = choose_targets(h, {{0.2, 0.008}}, unbounded, 3);
  EXPECT_TRUE(c.targets.empty());
  EXPECT_DOUBLE_EQ(c.uncovered_before, 0.0);
  // A factor 2.5 away, or a dry point at the same I_c, does not.
  c = choose_targets(h, {{0.1334 * 2.5, 0.01334}, {0.13, 0.0}}, unbounded, 3);
  ASSERT_EQ(c.targets.size(), 1u);
  expect_target(c.targets[0], 0.13, 0.013, 1.0);
  // A larger cover factor makes the first point cover.
  TargetRule wide;
  wide.cover_factor = 3;
  EXPECT_TRUE(choose_targets(h, {{0.1334 * 2.5, 0.01334}}, unbounded, 3, wide).targets.empty());
}

TEST(Targets, DryRowGetsDryCellsAndIsCoveredOnlyByDryPoints)
{
  // I_v = 0 (a dry law) and 0 < I_v < 1e-7 are one dry row.
  FlowHistogram h;
  h.at(flow_class(0.012), rheology::flow_class_zero) = 2.0;
  h.at(flow_class(0.012), rheology::flow_class_under) = 1.0;
  TargetChoice c = choose_targets(h, {{0.013, 0.013}}, unbounded, 3);
  ASSERT_EQ(c.targets.size(), 1u);
  expect_target(c.targets[0], 0.013, 0.0, 3.0);
  EXPECT_TRUE(c.to_json()["targets"][0]["St"].is_null());
  EXPECT_TRUE(choose_targets(h, {{0.013, 0.0}}, unbounded, 3).targets.empty());
  EXPECT_TRUE(choose_targets(h, {{0.013, 5e-8}}, unbounded, 3).targets.empty());  // dry too
}

TEST(Targets, BinsBeyondTheReachAreServedFromItsEdge)
{
  // I_c 1e-5 and 1.3e-4 both lie below Ic_min = 1e-3: moved onto it, one cell there serves both.
  FlowHistogram h;
  h.at(10, 22) = 1.0;  // I_c centre 10^-4.875
  h.at(14, 22) = 1.0;  // 10^-3.875
  TargetChoice c = choose_targets(h, {}, unbounded, 3);
  ASSERT_EQ(c.targets.size(), 1u);
  expect_target(c.targets[0], 1e-3, 0.013, 2.0);
  EXPECT_DOUBLE_EQ(c.beyond_reach, 2.0);
  // Overflow in both: the reach's far corner (Ic_max 1, Iv_max 1).
  FlowHistogram o;
  o.at(rheology::flow_class_over, rheology::flow_class_over) = 1.0;
  c = choose_targets(o, {}, unbounded, 3);
  ASSERT_EQ(c.targets.size(), 1u);
  expect_target(c.targets[0], 1.0, 1.0, 1.0);
  // I_c = 0 has no location: counted, never a target.
  FlowHistogram z;
  z.at(rheology::flow_class_zero, 22) = 1.0;
  c = choose_targets(z, {}, unbounded, 3);
  EXPECT_TRUE(c.targets.empty());
  EXPECT_DOUBLE_EQ(c.not_targetable, 1.0);
  EXPECT_DOUBLE_EQ(c.uncovered_after, 1.0);
}

TEST(Targets, SmallGainsAreNotWorthACell)
{
  FlowHistogram h;
  bin(h, 0.12, 0.012) = 1.0;
  bin(h, 0.0012, 0.012) = 5e-4;  // 0.05 % of the flow, below min_fraction 0.1 %
  EXPECT_EQ(choose_targets(h, {}, unbounded, 5).targets.size(), 1u);
  TargetRule all;
  all.min_fraction = 0;
  const TargetChoice c = choose_targets(h, {}, unbounded, 5, all);
  ASSERT_EQ(c.targets.size(), 2u);
  expect_target(c.targets[1], 0.0013, 0.013, 5e-4);
}

TEST(Targets, BoxBeforeAndGrownByTheTargets)
{
  FlowHistogram h;
  bin(h, 0.12, 0.012) = 3.0;   // inside the box, covered by the point
  bin(h, 0.0012, 0.012) = 1.0; // below Ic_min of the box
  const ValidityRange box{0.05, 0.5, 0, 0.1};
  const TargetChoice c = choose_targets(h, {{0.13, 0.013}}, box, 3);
  ASSERT_EQ(c.targets.size(), 1u);
  expect_target(c.targets[0], 0.0013, 0.013, 1.0);
  EXPECT_DOUBLE_EQ(c.outside_box_before, 1.0);
  EXPECT_DOUBLE_EQ(c.outside_box_after, 0.0);  // the box grown to I_c 0.0013 holds the centre
  const auto j = c.to_json();
  EXPECT_DOUBLE_EQ(j["fraction_outside_box_before"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(j["fraction_uncovered_before"].get<double>(), 0.25);
}

TEST(Targets, RunsCombineNormalisedAndTheRuleIsChecked)
{
  FlowHistogram a, b, empty;
  bin(a, 0.12, 0.012) = 10.0;
  bin(b, 0.0012, 0.012) = 0.5;
  const FlowHistogram s = combine_normalised({a, b, empty});
  EXPECT_DOUBLE_EQ(s.at(flow_class(0.12), flow_class(0.012)), 1.0);
  EXPECT_DOUBLE_EQ(s.total(), 2.0);
  // Each run counts equally: both get a cell, the first in bin order on the tie.
  const TargetChoice c = choose_targets(s, {}, unbounded, 2);
  ASSERT_EQ(c.targets.size(), 2u);
  expect_target(c.targets[0], 0.0013, 0.013, 1.0);
  expect_target(c.targets[1], 0.13, 0.013, 1.0);

  TargetRule bad;
  bad.cover_factor = 1;
  EXPECT_THROW(choose_targets(s, {}, unbounded, 1, bad), std::invalid_argument);
  bad = TargetRule{};
  bad.Ic_max = bad.Ic_min;
  EXPECT_THROW(choose_targets(s, {}, unbounded, 1, bad), std::invalid_argument);
}

TEST(Targets, NewCellsAreCorrectedByTheTargetToMeasuredRatioOfTheNearestFinishedCell)
{
  // Flow at I_c 0.0133, I_v 0.00133 (bin centres). A finished cell run at 0.005:0.0002 measured
  // 0.007:0.0004 (a factor 3.3 below the flow in I_v, so it does not cover it, but within the
  // reach 4): the new cell should measure at 0.013:0.0013, so it is run at 0.013 x 5/7 and
  // 0.0013 x 1/2, rounded to two digits.
  FlowHistogram h;
  bin(h, 0.012, 0.0012) = 1.0;
  const ShearPoint finished{0.007, 0.0004, 0.005, 0.0002};
  TargetChoice c = choose_targets(h, {finished}, unbounded, 1);
  ASSERT_EQ(c.targets.size(), 1u);
  const Target& t = c.targets[0];
  EXPECT_TRUE(t.corrected);
  EXPECT_DOUBLE_EQ(t.expected_I_c, 0.013);
  EXPECT_DOUBLE_EQ(t.expected_I_v, 0.0013);
  EXPECT_NEAR(t.ratio_I_c, 5.0 / 7.0, 1e-12);
  EXPECT_NEAR(t.ratio_I_v, 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(t.I_c, 0.0093);   // 0.013 x 5/7 = 0.00929
  EXPECT_NEAR(t.I_v, 0.00065, 1e-15);
  EXPECT_DOUBLE_EQ(c.uncovered_after, 0.0);  // it covers where it should measure
  const auto j = c.to_json()["targets"][0];
  EXPECT_TRUE(j["corrected"].get<bool>());
  EXPECT_DOUBLE_EQ(j["expected_I_c"].get<double>(), 0.013);

  // Beyond the reach (a factor 4), a dry cell, a point without its target, or the correction
  // off: no correction, the cell runs where it should measure.
  for (const ShearPoint& p : {ShearPoint{0.0030, 0.0003, 0.002, 0.0002}, ShearPoint{0.007, 0.0, 0.005, 0.0},
                              ShearPoint{0.007, 0.0003}})
  {
    c = choose_targets(h, {p}, unbounded, 1);
    ASSERT_EQ(c.targets.size(), 1u);
    EXPECT_FALSE(c.targets[0].corrected);
    expect_target(c.targets[0], 0.013, 0.0013, 1.0);
  }
  TargetRule off;
  off.correction_reach = 0;
  c = choose_targets(h, {finished}, unbounded, 1, off);
  EXPECT_FALSE(c.targets[0].corrected);
  expect_target(c.targets[0], 0.013, 0.0013, 1.0);

  // The nearest of two finished cells corrects: a dry target takes only the I_c ratio.
  FlowHistogram dry;
  dry.at(flow_class(0.012), rheology::flow_class_zero) = 1.0;
  c = choose_targets(dry, {ShearPoint{0.005, 0.0, 0.004, 0.0}, ShearPoint{0.006, 0.0, 0.003, 0.0}},
                     unbounded, 1);
  ASSERT_EQ(c.targets.size(), 1u);
  EXPECT_TRUE(c.targets[0].corrected);
  EXPECT_DOUBLE_EQ(c.targets[0].I_c, 0.0065);  // 0.013 x 3/6
  EXPECT_DOUBLE_EQ(c.targets[0].I_v, 0.0);
}
