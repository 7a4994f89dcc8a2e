// The verdict of the DEM collapse: after the end of the flow (rest test at rest_speed) the run
// goes on to the strict rest test (strict_rest_speed), and reports both. One tiny dry column
// (5 x 5 mm, ~240 grains) is packed once and released three times with one thread (the same
// trajectory each time): the strict test at the end-of-flow speed stops at the end of the flow;
// a strict test cut by max_time reports the end of flow and the last state, not at rest; a
// reachable strict test stops later, at rest, with the end-of-flow values of the first run.

#include "tiny_column.h"

#include <gtest/gtest.h>

#include <cmath>
#include <omp.h>

namespace viscol::dem
{
using namespace test::tiny;

TEST(CollapseStrictRest, RunGoesOnPastTheEndOfFlowToTheStrictRest)
{
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const ColumnGeometry column = test::tiny::column();
  ColumnCollapseSpec spec;
  spec.output_interval = 0.005;
  spec.rest_window = 0.03;
  spec.min_time = 1;
  spec.max_time = 1.0;
  MetricsSettings metrics;
  metrics.front_threshold = 1e-3;
  const CollapseScene scene = prepare_column(column, spec, dry_model(), d_min, d_max, rho, metrics);
  const double v_unit = std::sqrt(9.81 * scene.d_mean);

  // Strict speed = rest speed: the end of the flow is the verdict (the behaviour without it).
  ColumnCollapseSpec same = spec;
  same.strict_rest_speed = same.rest_speed;
  const CollapseResult a = run_collapse(scene, column, same, dry_model(), metrics);
  ASSERT_TRUE(a.at_rest);
  ASSERT_TRUE(a.end_of_flow);
  EXPECT_DOUBLE_EQ(a.end_of_flow_time, a.collapse_time);
  EXPECT_EQ(a.end_of_flow_metrics.runout, a.metrics.runout);
  EXPECT_EQ(a.end_of_flow_metrics.repose_angle_deg, a.metrics.repose_angle_deg);
  EXPECT_NEAR(a.strict_rest_speed, spec.rest_speed * v_unit, 1e-15);

  // A strict test that max_time cuts short: the end of flow as in the first run, then the last
  // state, not at rest.
  ColumnCollapseSpec cut = spec;
  cut.strict_rest_speed = 1e-6;
  cut.max_time = a.collapse_time + 0.02;
  const CollapseResult b = run_collapse(scene, column, cut, dry_model(), metrics);
  EXPECT_FALSE(b.at_rest);
  ASSERT_TRUE(b.end_of_flow);
  EXPECT_DOUBLE_EQ(b.end_of_flow_time, a.collapse_time);
  EXPECT_EQ(b.end_of_flow_metrics.runout, a.metrics.runout);
  EXPECT_EQ(b.end_of_flow_metrics.final_height, a.metrics.final_height);
  EXPECT_EQ(b.end_of_flow_metrics.repose_angle_deg, a.metrics.repose_angle_deg);
  EXPECT_GE(b.collapse_time, cut.max_time);
  EXPECT_EQ(b.metrics.front.size(), b.profiles.size());  // the headline: measured to the end

  // A reachable strict test: later than the end of flow, every network grain slower than the
  // strict speed over the window, at rest.
  ColumnCollapseSpec strict = spec;
  strict.strict_rest_speed = 0.02;
  const CollapseResult c = run_collapse(scene, column, strict, dry_model(), metrics);
  omp_set_num_threads(threads);
  ASSERT_TRUE(c.at_rest) << "not at the strict rest by " << c.collapse_time << " s";
  ASSERT_TRUE(c.end_of_flow);
  EXPECT_DOUBLE_EQ(c.end_of_flow_time, a.collapse_time);
  EXPECT_EQ(c.end_of_flow_metrics.repose_angle_deg, a.metrics.repose_angle_deg);
  EXPECT_GT(c.collapse_time, c.end_of_flow_time);
  for (std::size_t i = c.motion.size();
       i-- > 0 && c.motion[i].time >= c.collapse_time - spec.rest_window + 1e-9;)
    EXPECT_LT(c.motion[i].max_speed_network, c.strict_rest_speed) << c.motion[i].time;
  EXPECT_TRUE(std::isfinite(c.metrics.repose_angle_deg));
  std::printf("end of flow %.3f s: angle %.2f deg, runout %.4f m; strict rest %.3f s: angle %.2f "
              "deg, runout %.4f m\n",
              c.end_of_flow_time, c.end_of_flow_metrics.repose_angle_deg,
              c.end_of_flow_metrics.runout, c.collapse_time, c.metrics.repose_angle_deg,
              c.metrics.runout);
}

}  // namespace viscol::dem
