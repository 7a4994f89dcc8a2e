// Checkpoint/restart bit for bit, held far-pair lubrication (multiple time stepping), rigid servo
// group, VTK output (tests/dem).

#include "dem/io/hdf5.h"
#include "dem/io/vtk.h"
#include "helpers.h"
#include "../test_helpers.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

using namespace viscol::dem;
using namespace viscol::dem::test;
using viscol::testing::slurp;

namespace
{
/// A small shear-cell-like scene: periodic in y and z, a rough wall of glued grains at each x
/// end (one moving in z, one servo in x under a normal force), lubricated, under gravity.
Simulation scene(int far_interval = 1, double eta_f = 0.05, double far_geometry_accuracy = 0)
{
  SimulationSettings s = two_sphere_settings(0.9, 1e-7);
  s.lubrication.far_geometry_accuracy = far_geometry_accuracy;
  s.domain.lo = {0, 0, 0};
  s.domain.hi = {0.02, 0.014, 0.014};
  s.domain.periodic = {false, true, true};
  s.lubrication.eta_f = eta_f;
  s.lubrication.far_interval = far_interval;
  s.lubrication.gap_min = 2e-4;
  s.lubrication.gap_max = 2e-3;
  s.gravity = {0, 0, -9.81};
  Simulation sim(s);
  auto& p = sim.particles();
  std::vector<std::size_t> left, right;
  for (int j = 0; j < 7; ++j)
    for (int k = 0; k < 7; ++k)
    {
      left.push_back(p.add({0.001, 0.001 + 0.002 * j, 0.001 + 0.002 * k}, 1e-3, rho_grain));
      right.push_back(p.add({0.019, 0.001 + 0.002 * j, 0.001 + 0.002 * k}, 1e-3, rho_grain));
    }
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> U(-0.3, 0.3);
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 5; ++k)
        p.add({0.0035 + 0.0022 * i, 0.0014 + 0.0028 * j, 0.0014 + 0.0028 * k},
              0.8e-3 + 0.2e-3 * (U(gen) + 0.3), rho_grain, 3.0 * Vec3{U(gen), U(gen), U(gen)});
  RigidGroup moving;
  moving.velocity = {0, 0, 1.0};
  sim.add_rigid_group(left, moving);
  RigidGroup servo;
  servo.force_controlled = {true, false, false};
  servo.external_force = {-0.05, 0, 0};
  servo.damping = 1e-3;
  sim.add_rigid_group(right, servo);
  FlatWall floor;  // a flat wall too (normal along y, crossing nothing: behind the grains)
  floor.point = {0, -0.5, 0};
  floor.normal = {0, 1, 0};
  sim.add_flat_wall(floor);
  return sim;
}
}  // namespace

static double kinetic_energy(const Simulation& sim)
{
  const auto& p = sim.particles();
  double e = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    e += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
  return e;
}

/// Bit-for-bit equality of two runs of scene(): grains, the servo group, time.
static void expect_same_state(const Simulation& a, const Simulation& b)
{
  const auto& pa = a.particles();
  const auto& pb = b.particles();
  for (std::size_t i = 0; i < pa.size(); ++i)
  {
    ASSERT_EQ(pa.x[i], pb.x[i]) << i;
    ASSERT_EQ(pa.vz[i], pb.vz[i]) << i;
    ASSERT_EQ(pa.wx[i], pb.wx[i]) << i;
    ASSERT_EQ(pa.fy[i], pb.fy[i]) << i;
  }
  EXPECT_EQ(a.rigid_group(1).velocity.x, b.rigid_group(1).velocity.x);
  EXPECT_EQ(a.rigid_group(1).lubrication_force.x, b.rigid_group(1).lubrication_force.x);
  EXPECT_EQ(a.time(), b.time());
}

/// Runs make() 1503 steps, marks a restart point (as Checkpointer::poll does), writes a
/// checkpoint to `file`, runs 1500 more; a second make() reads the checkpoint and runs 1500.
template <class Make>
static std::pair<Simulation, Simulation> stop_and_restart(const std::string& file, Make make)
{
  Simulation a = make();
  a.run(1503);
  a.restart_point();
  write_checkpoint(a, file);
  a.run(1500);
  Simulation b = make();
  read_checkpoint(b, file);
  b.run(1500);
  std::filesystem::remove(file);
  return {std::move(a), std::move(b)};
}

TEST(Checkpoint, RestartIsBitForBit)
{
  const std::string file = (std::filesystem::temp_directory_path() / "viscol_dem_ckpt.h5").string();
  Simulation a = scene();
  a.run(1500);
  write_checkpoint(a, file);
  a.run(1500);
  Simulation b = scene();
  read_checkpoint(b, file);
  EXPECT_EQ(b.step_count(), 1500);
  b.run(1500);
  ASSERT_GT(a.neighbour_list().n_builds(), 2u);
  expect_same_state(a, b);
  std::filesystem::remove(file);
}

TEST(RigidGroup, ImposedVelocityAndServoForceBalance)
{
  Simulation sim = scene();
  sim.run(3000);
  const RigidGroup& moving = sim.rigid_group(0);
  EXPECT_NEAR(moving.displacement.z, 1.0 * sim.time(), 1e-12);
  EXPECT_EQ(moving.displacement.x, 0);
  // Glued grains move with their group.
  const std::size_t first = moving.members.front();
  EXPECT_EQ(sim.particles().vz[first], 1.0);
  // The servo wall responds to the force of the grains plus its load: M dV = (F + F_ext - cV) dt.
  const RigidGroup& servo = sim.rigid_group(1);
  EXPECT_NE(servo.velocity.x, 0);
  EXPECT_EQ(servo.velocity.y, 0);
  double m = 0;
  for (std::size_t i : servo.members)
    m += sim.particles().mass[i];
  const double v0 = servo.velocity.x;
  const Vec3 F = servo.total_force() + servo.external_force;
  sim.step();
  const double v_expected =
      v0 + 0.5 * sim.settings().dt * (F.x - servo.damping * v0) / m;  // first half kick
  EXPECT_NEAR(servo.velocity.x, v_expected, std::abs(sim.settings().dt * 1e3 * F.x / m) + 1e-12);
}

TEST(Vtk, WritesParticlesContactsAndSeries)
{
  const auto dir = std::filesystem::temp_directory_path() / "viscol_dem_vtk";
  std::filesystem::create_directories(dir);
  Simulation sim = scene();
  VtkSeries series(dir.string(), "grains", true);
  series.write(sim.initialised() ? sim : (sim.initialise(), sim));
  sim.run(100);
  series.write(sim);
  EXPECT_EQ(series.n_frames(), 2u);
  const std::string text = slurp(dir / "grains.pvd");
  EXPECT_NE(text.find("grains_00001.vtp"), std::string::npos);
  EXPECT_GT(std::filesystem::file_size(dir / "grains_00001.vtp"), 1000u);
  EXPECT_TRUE(std::filesystem::exists(dir / "grains_contacts_00001.vtp"));
  std::filesystem::remove_all(dir);
}

TEST(Checkpoint, RestartWithHeldFarLubricationIsBitForBit)
{
  // Far pairs evaluated every 7 steps, checkpoint at a step that is not a multiple of 7: the held
  // forces and the countdown are part of the checkpoint.
  const std::string file =
      (std::filesystem::temp_directory_path() / "viscol_dem_ckpt_far.h5").string();
  const auto [a, b] = stop_and_restart(file, [] { return scene(7); });
  EXPECT_EQ(a.far_interval_in_use(), 7);
  expect_same_state(a, b);
}

TEST(Lubrication, HeldFarPairsFollowTheEveryStepRun)
{
  // The same agitated wet scene with the far pairs every step and every 10 steps: after 3000
  // steps (several collisions per grain) the states agree to a small fraction of a grain.
  Simulation a = scene(1), b = scene(10);
  a.run(3000);
  b.run(3000);
  EXPECT_EQ(a.far_interval_in_use(), 1);
  EXPECT_EQ(b.far_interval_in_use(), 10);
  const auto& pa = a.particles();
  const auto& pb = b.particles();
  double dx = 0;
  for (std::size_t i = 0; i < pa.size(); ++i)
    dx = std::max(dx, std::abs(pa.x[i] - pb.x[i]) + std::abs(pa.y[i] - pb.y[i]) +
                          std::abs(pa.z[i] - pb.z[i]));
  std::printf("held far pairs: largest position difference %.3e m, kinetic energy %.6e vs %.6e J, "
              "servo lubrication force %.4e vs %.4e N\n",
              dx, kinetic_energy(a), kinetic_energy(b), a.rigid_group(1).lubrication_force.x,
              b.rigid_group(1).lubrication_force.x);
  EXPECT_LT(dx, 2e-7);  // 2e-4 of a grain radius
  EXPECT_NEAR(kinetic_energy(b) / kinetic_energy(a), 1.0, 1e-4);
}

TEST(Checkpoint, RestartWithHeldFarGeometryIsBitForBit)
{
  // The held far geometry is not in the checkpoint: a restart point (every Checkpointer::poll)
  // refreshes it at the next force evaluation in the running simulation, as in the resumed one.
  const std::string file =
      (std::filesystem::temp_directory_path() / "viscol_dem_ckpt_geo.h5").string();
  const auto [a, b] = stop_and_restart(file, [] { return scene(1, 0.05, 0.01); });
  EXPECT_GT(a.far_geometry_interval_in_use(), 1);
  expect_same_state(a, b);
}

TEST(Lubrication, HeldFarGeometryFollowsTheEveryStepRun)
{
  // The agitated wet scene with the far pairs' geometry recomputed at every step and held at
  // 1 % accuracy: the forces use every step's velocities, only the gaps, normals and
  // coefficients lag; after 3000 steps the states agree as closely as with held far forces.
  Simulation a = scene(1), b = scene(1, 0.05, 0.01);
  a.run(3000);
  b.run(3000);
  EXPECT_EQ(a.far_geometry_interval_in_use(), 1);
  const long k = b.far_geometry_interval_in_use();
  const auto& pa = a.particles();
  const auto& pb = b.particles();
  double dx = 0, dv = 0, v = 0;
  for (std::size_t i = 0; i < pa.size(); ++i)
  {
    dx = std::max(dx, std::abs(pa.x[i] - pb.x[i]) + std::abs(pa.y[i] - pb.y[i]) +
                          std::abs(pa.z[i] - pb.z[i]));
    dv = std::max(dv, std::abs(pa.vx[i] - pb.vx[i]) + std::abs(pa.vy[i] - pb.vy[i]) +
                          std::abs(pa.vz[i] - pb.vz[i]));
    v = std::max(v, std::abs(pa.vx[i]) + std::abs(pa.vy[i]) + std::abs(pa.vz[i]));
  }
  std::printf("held far geometry (interval %ld): largest position difference %.3e m, velocity "
              "%.3e of %.3e m/s, kinetic energy %.6e vs %.6e J, servo lubrication force %.4e vs "
              "%.4e N\n",
              k, dx, dv, v, kinetic_energy(a), kinetic_energy(b),
              a.rigid_group(1).lubrication_force.x, b.rigid_group(1).lubrication_force.x);
  EXPECT_GT(k, 1);
  EXPECT_LT(dx, 2e-7);  // 2e-4 of a grain radius
  EXPECT_NEAR(kinetic_energy(b) / kinetic_energy(a), 1.0, 1e-4);
  // The wall's lubrication force at one instant: each held coefficient lags by at most the
  // accuracy (1 %) of the relative gap change; measured 0.25 % (set after that first run).
  EXPECT_NEAR(b.rigid_group(1).lubrication_force.x, a.rigid_group(1).lubrication_force.x,
              0.01 * std::abs(a.rigid_group(1).lubrication_force.x));
}

TEST(Lubrication, FarIntervalShrinksWhenTheFarDampingIsStiff)
{
  // eta_f 5 Pa s: a grain's far pairs damp it at ~1e5 /s; 0.1 / (dt x that) is a few steps.
  Simulation sim = scene(50, 5.0);
  sim.run(20);
  std::printf("far interval in use at eta_f 5 Pa s: %ld\n", sim.far_interval_in_use());
  EXPECT_GE(sim.far_interval_in_use(), 1);
  EXPECT_LT(sim.far_interval_in_use(), 50);
}
