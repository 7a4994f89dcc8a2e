// Rough side walls of the DEM collapse (dem_collapse/sides = rough_walls): a tiny dry column
// (5 x 5 mm, d in [0.6, 1.2] mm, ~240 grains) between two layers of glued grains, packed and
// released for a short time. The layers are built, stay where they were glued, and hold every
// free grain in the channel.

#include "tiny_column.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <omp.h>

namespace viscol::dem
{
using namespace test::tiny;

TEST(CollapseSideWalls, RoughWallsAreGluedAndHoldTheGrains)
{
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const ColumnGeometry column = test::tiny::column();
  ColumnCollapseSpec spec;
  spec.sides = ColumnCollapseSpec::Sides::rough_walls;
  spec.max_time = 0.08;  // released, spreading: the run is stopped by max_time on purpose
  spec.output_interval = 0.01;
  MetricsSettings metrics;
  metrics.front_threshold = 1e-3;
  const CollapseScene scene = prepare_column(column, spec, dry_model(), d_min, d_max, rho, metrics);
  ASSERT_GT(scene.n_side, 100u);
  ASSERT_GT(scene.n_free, 150u);
  const double W = scene.width;
  // Each layer touches its flat plane d_max outside [0, W]: inner faces within d_max - d_min
  // outside the width, centres a radius from the plane, and the layers reach above H0.
  double top = 0;
  std::size_t n_left = 0;
  for (std::size_t i = scene.n_free + scene.n_base; i < scene.n_free + scene.n_base + scene.n_side;
       ++i)
  {
    const double y = scene.particles.y[i], r = scene.particles.radius[i];
    const bool left = y < 0.5 * W;
    n_left += left ? 1 : 0;
    EXPECT_NEAR(left ? y - r : y + r, left ? -d_max : W + d_max, 1e-12);
    top = std::max(top, scene.particles.z[i] + r);
  }
  EXPECT_GT(n_left, scene.n_side / 3);
  EXPECT_LT(n_left, 2 * scene.n_side / 3);
  EXPECT_GT(top, scene.base_level + column.height + d_max);
  EXPECT_GT(clear_width(scene), W);
  EXPECT_LT(clear_width(scene), W + 2 * (d_max - d_min));

  // During the collapse: glued grains where they were (their stable id is their index in the
  // scene); free grains inside the flat planes behind the layers (within a Hertz overlap), and
  // few of them deep in a layer (a saturated random layer keeps a few holes a small grain can
  // enter; the plane behind holds it).
  CollapseHooks hooks;
  int checked = 0;
  double outermost = 0;  // m, furthest any free grain's surface came outside [0, W]
  std::size_t n_deep = 0, n_free_seen = 0;  // at the last output: centres > d_max / 2 outside
  hooks.output = [&](const Simulation& sim, const SurfaceProfile&, int) {
    const ParticleSet& p = sim.particles();
    n_deep = n_free_seen = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
    {
      const auto id = static_cast<std::size_t>(p.id[i]);
      if (id < scene.n_free)
      {
        outermost = std::max({outermost, p.radius[i] - p.y[i], p.y[i] + p.radius[i] - W});
        n_deep += (p.y[i] < -0.5 * d_max || p.y[i] > W + 0.5 * d_max) ? 1 : 0;
        ++n_free_seen;
        continue;
      }
      if (id >= scene.n_free + scene.n_base + scene.n_side)
        continue;
      EXPECT_EQ(p.x[i], scene.particles.x[id]);
      EXPECT_EQ(p.y[i], scene.particles.y[id]);
      EXPECT_EQ(p.z[i], scene.particles.z[id]);
    }
    ++checked;
  };
  const CollapseResult r = run_collapse(scene, column, spec, dry_model(), metrics, hooks);
  omp_set_num_threads(threads);
  EXPECT_GE(checked, 8);
  EXPECT_EQ(r.n_side, scene.n_side);
  EXPECT_EQ(n_free_seen, scene.n_free);
  EXPECT_LT(outermost, d_max + 0.05 * d_min);
  EXPECT_LE(n_deep, scene.n_free / 20);
  EXPECT_GT(r.metrics.runout, column.length + d_max);  // it flowed
  std::printf("rough walls: %zu free grains, %zu side-wall grains, clear width %.3f mm of %.3f; "
              "surface at most %.3f mm outside the width, %zu centres deeper than d_max/2\n",
              scene.n_free, scene.n_side, 1e3 * clear_width(scene), 1e3 * W, 1e3 * outermost,
              n_deep);
}

}  // namespace viscol::dem
