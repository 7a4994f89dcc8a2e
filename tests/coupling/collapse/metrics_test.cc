// CollapseMetrics on constructed profiles with known answers.
#include "coupling/collapse/metrics.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace viscol;

namespace
{
constexpr double pi = 3.141592653589793238462643383279502884;

SurfaceProfile sample(double x_max, int n, double time, double (*f)(double))
{
  SurfaceProfile p;
  p.time = time;
  for (int i = 0; i <= n; ++i)
  {
    const double x = x_max * i / n;
    p.x.push_back(x);
    p.h.push_back(f(x));
  }
  return p;
}

// A triangular deposit: h = H - x tan(30 deg) up to its toe at H / tan(30 deg).
constexpr double H = 0.03;
const double tan30 = std::tan(pi / 6);
double triangle(double x) { return std::max(0.0, H - x * tan30); }
double column_step(double x) { return x <= 0.04 ? 0.04 : 0.0; }
}  // namespace

TEST(Metrics, VolumeOfKnownShapes)
{
  // Rectangle 0.04 x 0.04 sampled so that the step lies on a sample: trapezoid gives the exact area
  // plus half a cell of ramp to the next sample.
  SurfaceProfile rect = sample(0.2, 200, 0, column_step);
  const double dx = 0.2 / 200;
  EXPECT_NEAR(profile_volume(rect), 0.04 * 0.04 + 0.5 * 0.04 * dx, 1e-15);
  // A linear ramp is integrated exactly by the trapezoid rule: triangle area H^2 / (2 tan).
  SurfaceProfile tri = sample(0.1, 1000, 0, triangle);
  const double toe = H / tan30;
  // The toe falls inside a cell; the kink there is the only error, bounded by H'*dx^2/8-ish.
  EXPECT_NEAR(profile_volume(tri), 0.5 * H * toe, 1e-7);
  // Parabola h = 1 - x^2 on [0, 1], 100 cells.
  SurfaceProfile par;
  for (int i = 0; i <= 100; ++i)
  {
    par.x.push_back(i / 100.0);
    par.h.push_back(1 - par.x.back() * par.x.back());
  }
  // Trapezoid rule on f = 1 - x^2: error = (b - a) dx^2 f''/12 = -2 * 1e-4 / 12 (overestimates).
  EXPECT_NEAR(profile_volume(par), 2.0 / 3.0 - 2e-4 / 12, 1e-14);
}

TEST(Metrics, FrontOfStepAndTriangle)
{
  SurfaceProfile step = sample(0.2, 200, 0, column_step);
  // Samples at x = 0.04 (h = 0.04) and 0.041 (h = 0): crossing of threshold 1e-3 interpolated.
  const double thr = 1e-3;
  EXPECT_NEAR(front_position(step, thr), 0.04 + (0.04 - thr) / 0.04 * 0.001, 1e-14);
  // Triangle: the threshold is crossed at (H - thr) / tan, on a linear segment: exact.
  SurfaceProfile tri = sample(0.1, 1000, 0, triangle);
  EXPECT_NEAR(front_position(tri, thr), (H - thr) / tan30, 1e-12);
  // Nothing above threshold: the first sample; everything above: the last.
  SurfaceProfile flat{0, {0, 1, 2}, {0, 0, 0}};
  EXPECT_EQ(front_position(flat, thr), 0.0);
  SurfaceProfile full{0, {0, 1, 2}, {1, 1, 1}};
  EXPECT_EQ(front_position(full, thr), 2.0);
  SurfaceProfile bad{0, {0, 1, 1}, {1, 1, 1}};
  EXPECT_THROW(front_position(bad, thr), std::invalid_argument);
}

TEST(Metrics, TriangleDepositGivesItsAngle)
{
  ColumnGeometry column;
  column.length = 0.04;  // L0
  MetricsSettings settings;
  settings.front_threshold = 1e-4;
  std::vector<SurfaceProfile> history{sample(0.1, 1000, 0, triangle), sample(0.1, 1000, 1.5, triangle)};
  const CollapseMetrics m = measure_collapse(column, history, settings);
  EXPECT_NEAR(m.repose_angle_deg, 30.0, 1e-9);
  EXPECT_NEAR(m.repose_fit_r2, 1.0, 1e-12);
  EXPECT_NEAR(m.final_height, H, 1e-15);
  EXPECT_NEAR(m.runout, (H - 1e-4) / tan30, 1e-12);
  EXPECT_NEAR(m.relative_runout, (m.runout - 0.04) / 0.04, 1e-15);
  // 0.2 H <= h <= 0.8 H spans 60 % of the toe length H / tan30 = 0.052 m at dx = 1e-4 m.
  EXPECT_NEAR(m.repose_fit_points, 0.6 * H / tan30 / 1e-4, 1.5);
  EXPECT_GE(m.repose_fit_x_min, 0.2 * H / tan30 - 1e-12);  // h <= 0.8 H
  EXPECT_LE(m.repose_fit_x_max, 0.8 * H / tan30 + 1e-12);  // h >= 0.2 H
  EXPECT_EQ(m.max_volume_error, 0.0);
  ASSERT_EQ(m.times.size(), 2u);
  EXPECT_EQ(m.times[1], 1.5);
}

TEST(Metrics, PlateauWithFlankAndVolumeError)
{
  // A trapezoidal deposit: flat top at 0.02 up to x = 0.05, then a 20-degree flank.
  const double t20 = std::tan(20 * pi / 180);
  SurfaceProfile p;
  for (int i = 0; i <= 2000; ++i)
  {
    const double x = 0.2 * i / 2000;
    p.x.push_back(x);
    p.h.push_back(std::clamp(0.02 - (x - 0.05) * t20, 0.0, 0.02));
  }
  SurfaceProfile p0 = p;
  for (double& h : p0.h)
    h *= 1.01;  // initial volume 1 % larger: the volume error must read 1/1.01 - 1
  ColumnGeometry column;
  MetricsSettings settings;
  const CollapseMetrics m = measure_collapse(column, {p0, p}, settings);
  EXPECT_NEAR(m.repose_angle_deg, 20.0, 1e-9);
  EXPECT_NEAR(m.final_height, 0.02, 1e-15);
  EXPECT_NEAR(m.max_volume_error, 1 - 1 / 1.01, 1e-12);
  // to_json carries the numbers under documented names.
  const auto j = m.to_json();
  EXPECT_NEAR(j["repose_angle_deg"].get<double>(), 20.0, 1e-9);
  EXPECT_EQ(j["front"]["x_f_m"].size(), 2u);
  EXPECT_EQ(j["final_profile"]["h_m"].size(), p.h.size());
  EXPECT_TRUE(j.contains("runout_m") && j.contains("relative_runout") && j.contains("final_height_m"));
  // Deposit extent at h = f H0 on the linear flank: x = 0.05 + (0.02 - f H0) / tan 20.
  for (std::size_t k = 0; k < m.extent.size(); ++k)
  {
    const double f = CollapseMetrics::extent_fractions[k];
    EXPECT_NEAR(m.extent[k], 0.05 + (0.02 - f * column.height) / t20, 1e-12) << f;
    EXPECT_DOUBLE_EQ(j["deposit_extent"]["x_m"][k].get<double>(), m.extent[k]);
    EXPECT_DOUBLE_EQ(j["deposit_extent"]["h_over_H0"][k].get<double>(), f);
  }
}
