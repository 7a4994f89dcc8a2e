// The rest test of the DEM collapse (dem/measure/rest.h) on constructed grain sets and histories.

#include "dem/measure/rest.h"

#include <gtest/gtest.h>

namespace viscol::dem
{
TEST(CollapseRest, NetworkSpeedLeavesRattlersAndSpinOut)
{
  ParticleSet p;
  for (int i = 0; i < 4; ++i)
    p.add({1e-3 * i, 0, 0}, 0.5e-3, 2650);
  p.vx[0] = 2e-3;   // network grain, translating
  p.wy[1] = 10;     // network grain, spinning: surface speed 10 * 0.5e-3 = 5e-3
  p.vz[2] = 0.3;    // rattler (one contact), fast
  p.group[3] = 0;   // glued grain: never counts
  p.vx[3] = 1;
  const std::vector<int> contacts = {3, 2, 1, 5};
  const MotionSample m = measure_motion(p, contacts, 0.5, 4e-3);
  EXPECT_DOUBLE_EQ(m.time, 0.5);
  EXPECT_NEAR(m.max_speed_network, 2e-3, 1e-15);
  EXPECT_NEAR(m.max_spin_network, 5e-3, 1e-15);
  EXPECT_DOUBLE_EQ(m.x_fastest, 0);
  EXPECT_NEAR(m.max_speed_all, 0.3, 1e-15);
  EXPECT_EQ(m.n_network, 2u);
  EXPECT_EQ(m.n_moving, 0u);
  EXPECT_GT(m.kinetic_energy, 0.5 * p.mass[2] * 0.09);
}

TEST(CollapseRest, DetectorNeedsAQuietWindowAfterMinTime)
{
  RestDetector d(1e-3, 0.05, 0.1);
  auto sample = [](double t, double v) {
    MotionSample s;
    s.time = t;
    s.max_speed_network = v;
    return s;
  };
  EXPECT_FALSE(d.add(sample(0.00, 5e-4)));  // quiet, but before t_min
  EXPECT_FALSE(d.add(sample(0.05, 5e-4)));
  EXPECT_FALSE(d.add(sample(0.10, 2e-3)));  // moving again: the window restarts
  EXPECT_LT(d.quiet_since(), 0);
  EXPECT_FALSE(d.add(sample(0.11, 5e-4)));
  EXPECT_DOUBLE_EQ(d.quiet_since(), 0.11);
  EXPECT_FALSE(d.add(sample(0.15, 5e-4)));
  EXPECT_TRUE(d.add(sample(0.16, 5e-4)));   // quiet over [0.11, 0.16]
}

}  // namespace viscol::dem
