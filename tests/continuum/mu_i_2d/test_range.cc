// The calibrated-range monitor of the 2-D mu(I) collapse: a short coarse collapse with a narrow
// validity box reports flowing material outside it, by bound, with the extremes; the monitor does
// not change the flow; its cost (measured against a run without it) is printed.
#include "continuum/mu_i_2d/collapse.h"

#include <gtest/gtest.h>

#include <cstdio>

using namespace viscol;
using namespace viscol::mu_i_2d;

TEST(MuI2dRange, NarrowRangeReportsTheFlowOutside)
{
  Settings s;
  s.cells_per_height = 8;
  s.adaptive_levels = 1;
  s.end_time = 0.1;
  s.vtu_interval = 0;
  const rheology::RheologyLaw law(rheology::MuLaw::paper_3_1a, rheology::PaperParameters{},
                                  rheology::ValidityRange{0.05, 0.1, 0, 1e20});
  CollapseIO io;
  const CollapseRun r = run_collapse(s, Material{}, ColumnGeometry{}, law, MPI_COMM_WORLD, io);
  const rheology::RangeReport rep = range_report(r, s, rheology::RangeSettings{});
  std::printf("%s\n  %ld samples, flowing %.3e m^2 s, unconfined %.3e, assemble %.2f s of %.2f s\n",
              rep.line().c_str(), r.range.samples, r.range.flowing, r.range.unconfined,
              r.time_assemble, r.wall_seconds);
  ASSERT_GT(r.range.samples, 100);
  EXPECT_GT(rep.fraction_outside(), 0.05);
  EXPECT_LT(rep.fraction_outside(), 1.0);
  EXPECT_GT(rep.fraction(rheology::Ic_below) + rep.fraction(rheology::Ic_above), 0.0);
  EXPECT_EQ(rep.fraction(rheology::Iv_below), 0.0);
  EXPECT_LT(r.range.Ic_min, 0.05);
  EXPECT_GT(r.range.Ic_max, 0.1);
  EXPECT_TRUE(rep.exceeded());
  // The flowing measure is bounded by the granular area times the time (0.04 x 0.04 m: the 40 mm
  // column; a looser bound for the 25 mm default).
  EXPECT_LT(r.range.flowing, 0.04 * 0.04 * s.end_time * 1.01);
  const auto j = rep.to_json();
  EXPECT_GT(j["fraction_outside"].get<double>(), 0.05);

  // Without the monitor: same flow (the tally only reads), cost compared.
  io.monitor_range = false;
  const CollapseRun off = run_collapse(s, Material{}, ColumnGeometry{}, law, MPI_COMM_WORLD, io);
  std::printf("without monitor: assemble %.2f s, wall %.2f s (with: %.2f s, %.2f s)\n",
              off.time_assemble, off.wall_seconds, r.time_assemble, r.wall_seconds);
  EXPECT_EQ(off.steps, r.steps);
  EXPECT_EQ(off.range.samples, 0);
  EXPECT_DOUBLE_EQ(off.history.back().h[off.history.back().h.size() / 2],
                   r.history.back().h[r.history.back().h.size() / 2]);
}
