// Surface extraction, repose-angle fit and deposit solid fraction on constructed grain sets
// with known answers.

#include "coupling/collapse/metrics.h"
#include "dem/measure/surface_profile.h"

#include <gtest/gtest.h>

#include <cmath>

namespace viscol::dem
{
namespace
{
constexpr double pi = 3.14159265358979323846;
constexpr double d = 1e-3;  // m, grain diameter of the constructed sets
constexpr double rho = 2650;

/// A pile on a simple cubic lattice of spacing d: the grains with centre z below
/// H - tan(theta) (x - x0) for x > x0 (a plateau of height H before x0), y in [0, ny d).
ParticleSet lattice_pile(double H, double x0, double theta_deg, int nx, int ny)
{
  ParticleSet p;
  const double t = std::tan(theta_deg * pi / 180);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0;; ++k)
      {
        const double x = (i + 0.5) * d, z = (k + 0.5) * d;
        const double surface = x < x0 ? H : H - t * (x - x0);
        if (z + 0.5 * d > surface + 1e-9 * d)  // round-off: a grain touching the line fits
          break;
        p.add({x, (j + 0.5) * d, z}, 0.5 * d, rho);
      }
  return p;
}

SurfaceBinning binning(double x_max)
{
  SurfaceBinning b;
  b.x_min = 0;
  b.x_max = x_max;
  b.bin_width = d;
  b.connect_gap = 0.5 * d;
  return b;
}
}  // namespace

TEST(SurfaceProfile, FlatLayerHasItsThickness)
{
  const ParticleSet p = lattice_pile(10 * d, 1.0, 0, 20, 3);  // x0 beyond the set: all plateau
  const SurfaceProfile s = surface_profile(p, binning(20 * d), 0.5);
  ASSERT_EQ(s.x.size(), 20u);
  EXPECT_DOUBLE_EQ(s.time, 0.5);
  for (std::size_t k = 0; k < s.x.size(); ++k)
  {
    EXPECT_NEAR(s.x[k], (k + 0.5) * d, 1e-12);
    EXPECT_NEAR(s.h[k], 10 * d, 1e-12);
  }
}

TEST(SurfaceProfile, IgnoresGluedAndDetachedGrains)
{
  ParticleSet p = lattice_pile(5 * d, 1.0, 0, 10, 2);
  // A grain flying 3 d above the pile over bin 4, and a glued grain far above bin 6.
  p.add({4.5 * d, 0.5 * d, 8.5 * d}, 0.5 * d, rho);
  const std::size_t g = p.add({6.5 * d, 0.5 * d, 20 * d}, 0.5 * d, rho);
  p.group[g] = 0;
  const SurfaceProfile s = surface_profile(p, binning(10 * d), 0);
  for (double h : s.h)
    EXPECT_NEAR(h, 5 * d, 1e-12);
  // A grain resting on the pile (touching it) is part of the surface, but a single-grain spike
  // is removed by the median filter; without the filter it is seen.
  p.add({2.5 * d, 0.5 * d, 5.5 * d}, 0.5 * d, rho);
  SurfaceBinning raw = binning(10 * d);
  raw.median_filter = false;
  EXPECT_NEAR(surface_profile(p, raw, 0).h[2], 6 * d, 1e-12);
  EXPECT_NEAR(surface_profile(p, binning(10 * d), 0).h[2], 5 * d, 1e-12);
}

TEST(SurfaceProfile, EmptyBinsAndBaseDatum)
{
  ParticleSet p = lattice_pile(4 * d, 1.0, 0, 5, 2);  // grains in x < 5 d only
  for (std::size_t i = 0; i < p.size(); ++i)
    p.z[i] += 2 * d;  // lift onto a datum at 2 d
  SurfaceBinning b = binning(10 * d);
  b.base_level = 2 * d;
  const SurfaceProfile s = surface_profile(p, b, 0);
  for (std::size_t k = 0; k < 10; ++k)
    EXPECT_NEAR(s.h[k], k < 5 ? 4 * d : 0.0, 1e-12) << k;
  // Linear interpolation of h = d between the last full bin (4 d) and the empty one.
  EXPECT_NEAR(front_position(s, d), 5.25 * d, 1e-12);
}

TEST(SurfaceProfile, ReposeAngleOfAConstructedPile)
{
  // Plateau of 30 d up to x0 = 20 d, then a 24 degree flank: the fit recovers the angle to
  // within the lattice staircase error (< 1 degree).
  ColumnGeometry column;
  column.length = 20 * d;
  column.height = 30 * d;
  column.channel_length = 120 * d;
  for (const double theta : {20.0, 24.0, 30.0})
  {
    const ParticleSet p = lattice_pile(30 * d, 20 * d, theta, 120, 2);
    const SurfaceProfile s = surface_profile(p, binning(120 * d), 1.0);
    MetricsSettings m;
    m.front_threshold = d;
    const CollapseMetrics c = measure_collapse(column, {s}, m);
    EXPECT_NEAR(c.repose_angle_deg, theta, 1.0) << theta;
    EXPECT_NEAR(c.final_height, 30 * d, 1e-12);
    const double x_end = 20 * d + (30 * d - d) / std::tan(theta * pi / 180);  // h = d there
    EXPECT_NEAR(c.runout, x_end, 2 * d) << theta;
    EXPECT_GT(c.repose_fit_r2, 0.99);
  }
}

TEST(SurfaceProfile, RunningMedian)
{
  const std::vector<double> v{1, 5, 1, 1, 0, 1, 1};
  const std::vector<double> m = running_median3(v);
  const std::vector<double> expected{1, 1, 1, 1, 1, 1, 1};
  EXPECT_EQ(m, expected);
}

TEST(DepositSolidFraction, SimpleCubicLattice)
{
  // Simple cubic packing of touching spheres: phi = pi/6 in the bulk.
  const ParticleSet p = lattice_pile(20 * d, 1.0, 0, 30, 4);
  const SurfaceBinning b = binning(30 * d);
  const SurfaceProfile s = surface_profile(p, b, 0);
  const DepositSolidFraction f = deposit_solid_fraction(p, s, b, 4 * d, d);
  EXPECT_NEAR(f.bulk, pi / 6, 0.03);
  EXPECT_NEAR(f.envelope, pi / 6, 1e-9);
  EXPECT_GT(f.interior_volume, 0);
}

}  // namespace viscol::dem
