// The calibrated-range monitor of the depth-averaged collapse: a narrow validity box catches the
// flow outside it, a wide one none; refuse throws with the fraction and the bound; the paper law
// (no box) reports "no calibrated range"; Coulomb friction is not checked; the cost is small.
#include "continuum/depth_averaged/collapse.h"

#include <gtest/gtest.h>

#include <cstdio>

using namespace viscol;
using namespace viscol::depth_averaged;

namespace
{
rheology::RheologyLaw law_with(const rheology::ValidityRange& r)
{
  return rheology::RheologyLaw(rheology::MuLaw::paper_3_1a, rheology::PaperParameters{}, r);
}

CollapseRun run_with(const rheology::RheologyLaw& law, Friction f = Friction::full)
{
  DepthAveragedSettings s;  // the default column on the default 400 cells (well under 1 s)
  s.vtu = false;
  s.friction = f;
  return run_collapse(s, ColumnGeometry{}, Material{}, law, MetricsSettings{}, nullptr);
}
}  // namespace

TEST(RangeMonitor, NarrowRangeReportsTheFlowOutsideWideRangeNone)
{
  rheology::RangeSettings warn;  // defaults: warn above 5 %
  const CollapseRun narrow = run_with(law_with({0.05, 0.1, 0, 1e20}));
  const rheology::RangeReport rn = range_report(narrow, DepthAveragedSettings{}, warn);
  std::printf("narrow: %s\n  monitor %.2e s of %.3f s wall, %ld samples\n", rn.line().c_str(),
              narrow.range_wall_time, narrow.wall_time, narrow.range.samples);
  ASSERT_GT(narrow.range.samples, 1000);
  EXPECT_GT(rn.fraction_outside(), 0.2);
  EXPECT_GT(rn.fraction(rheology::Ic_below), 0.0);
  EXPECT_GT(rn.fraction(rheology::Ic_above), 0.0);
  EXPECT_EQ(rn.fraction(rheology::Iv_below), 0.0);
  EXPECT_EQ(rn.fraction(rheology::Iv_above), 0.0);
  EXPECT_TRUE(rn.exceeded());
  EXPECT_NE(rn.enforce().find("warning:"), std::string::npos);
  // The monitor costs little against the solver (measured ~1 % of the run).
  EXPECT_LT(narrow.range_wall_time, 0.1 * narrow.wall_time);

  const CollapseRun wide = run_with(law_with({0, 1e20, 0, 1e20}));
  const rheology::RangeReport rw = range_report(wide, DepthAveragedSettings{}, warn);
  EXPECT_TRUE(rw.calibrated());
  EXPECT_EQ(rw.fraction_outside(), 0.0);
  EXPECT_EQ(rw.enforce(), "");
  // The monitor does not change the run.
  EXPECT_EQ(wide.metrics.runout, narrow.metrics.runout);
  EXPECT_EQ(wide.n_steps, narrow.n_steps);
  EXPECT_DOUBLE_EQ(wide.range.flowing, narrow.range.flowing);
  // Extremes: the collapse's basal I_c spans decades (thin fronts give large I).
  EXPECT_GT(wide.range.Ic_max, 10 * wide.range.Ic_min);
  EXPECT_GT(wide.range.Iv_max, 0.0);

  rheology::RangeSettings refuse;
  refuse.policy = rheology::RangePolicy::refuse;
  try
  {
    range_report(narrow, DepthAveragedSettings{}, refuse).enforce();
    FAIL() << "refuse did not throw";
  }
  catch (const rheology::OutOfCalibratedRange& e)
  {
    EXPECT_NE(std::string(e.what()).find("left the calibrated range"), std::string::npos);
  }
  EXPECT_NO_THROW(range_report(wide, DepthAveragedSettings{}, refuse).enforce());
}

TEST(RangeMonitor, PaperLawHasNoCalibratedRangeCoulombIsNotChecked)
{
  rheology::RangeSettings refuse;
  refuse.policy = rheology::RangePolicy::refuse;
  refuse.max_fraction = 0;
  const CollapseRun paper = run_with(rheology::RheologyLaw::paper_default());
  const rheology::RangeReport r = range_report(paper, DepthAveragedSettings{}, refuse);
  EXPECT_FALSE(r.calibrated());
  EXPECT_NO_THROW(r.enforce());
  EXPECT_TRUE(r.to_json()["fraction_outside"].is_null());
  EXPECT_GT(paper.range.samples, 0);  // extremes are still reported

  DepthAveragedSettings c;
  c.friction = Friction::coulomb;
  const CollapseRun coulomb = run_with(law_with({0.05, 0.1, 0, 0.01}), Friction::coulomb);
  const rheology::RangeReport rc = range_report(coulomb, c, refuse);
  EXPECT_EQ(coulomb.range.samples, 0);
  EXPECT_FALSE(rc.calibrated());
  EXPECT_NO_THROW(rc.enforce());
  EXPECT_FALSE(rc.to_json()["checked"].get<bool>());
}
