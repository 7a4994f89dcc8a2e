// The step's thread count (dem/thread_governor.h): the partitions, the governor's choice on a
// synthetic clock, and the trajectory's independence from the number of threads that run it.
#include "dem/simulation.h"
#include "dem/thread_governor.h"
#include "helpers.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <random>

using namespace viscol::dem;

TEST(Threads, StaticPartitionIsOpenMPsStaticSplit)
{
  for (const std::size_t n : {0ul, 1ul, 7ul, 1000ul, 1001ul, 6403ul})
    for (const int parts : {1, 2, 3, 8})
    {
      std::size_t next = 0;
      for (int k = 0; k < parts; ++k)
      {
        const auto [b, e] = static_partition(n, parts, k);
        EXPECT_EQ(b, next) << n << " " << parts << " " << k;
        EXPECT_LE(e - b, n / parts + 1);
        EXPECT_GE(e - b, n / parts);
        EXPECT_EQ(e - b, n / parts + (static_cast<std::size_t>(k) < n % parts ? 1 : 0));
        next = e;
      }
      EXPECT_EQ(next, n);
    }
}

namespace
{
// Runs `steps` steps on a synthetic clock: each step takes step_time(threads) seconds.
template <class F>
void drive(ThreadGovernor& g, double& clock, long steps, F step_time)
{
  for (long k = 0; k < steps; ++k)
  {
    clock += step_time(g.threads());
    g.step_done(clock);
  }
}
}  // namespace

TEST(Threads, GovernorKeepsTheTeamOnIdleCoresAndOneThreadOnBusyOnes)
{
  ThreadGovernor g(2, true);
  double clock = 0;
  // Idle: the team takes 0.4 ms per step, one thread 0.75 ms. 10 s of steps.
  const auto idle = [](int t) { return t == 2 ? 0.4e-3 : 0.75e-3; };
  drive(g, clock, 25000, idle);
  EXPECT_EQ(g.switches(), 0);
  // One thread only for the measurement windows: ~1 % of the steps (one window in 100).
  EXPECT_LT(g.steps_on_one_thread(), 0.01 * 25000);
  EXPECT_GT(g.steps_on_one_thread(), 0);
  EXPECT_NEAR(g.one_thread_step_seconds(), 0.75e-3, 1e-12);
  EXPECT_NEAR(g.team_step_seconds(), 0.4e-3, 1e-12);

  // A competing process: the team now takes 4 ms per step (waits at its barriers), one thread
  // 0.8 ms. Within a window or two the governor runs one thread, and trying the team again
  // costs little: the run keeps > 90 % of the one-thread rate.
  const long one0 = g.steps_on_one_thread(), team0 = g.steps_on_team();
  const double t0 = clock;
  const auto busy = [](int t) { return t == 2 ? 4e-3 : 0.8e-3; };
  drive(g, clock, 12500, busy);
  EXPECT_EQ(g.switches(), 1);
  EXPECT_EQ(g.threads(), 1);
  const long team_busy = g.steps_on_team() - team0;
  EXPECT_GT(g.steps_on_one_thread() - one0, 12000);
  EXPECT_GT(team_busy, 0);  // it tried
  EXPECT_GT(12500 * 0.8e-3 / (clock - t0), 0.9);

  // The competitor ends: the team is back within max_probe_windows windows (64 x 20 ms).
  const double t1 = clock;
  while (g.switches() < 2 && clock - t1 < 10)
    drive(g, clock, 1, idle);
  EXPECT_EQ(g.switches(), 2);
  EXPECT_EQ(g.threads(), 2);
  EXPECT_LT(clock - t1, 64 * 0.02 + 0.1);
  drive(g, clock, 5000, idle);
  EXPECT_EQ(g.threads(), 2);
}

TEST(Threads, GovernorOffOrTeamOfOneAlwaysRunsTheTeam)
{
  for (const auto& [team, on] : {std::pair{2, false}, std::pair{1, true}})
  {
    ThreadGovernor g(team, on);
    double clock = 0;
    drive(g, clock, 5000, [](int t) { return t == 1 ? 1e-3 : 5e-3; });
    EXPECT_EQ(g.threads(), team);
    EXPECT_EQ(g.switches(), 0);
    EXPECT_EQ(g.steps_on_one_thread(), 0);
    EXPECT_EQ(g.steps_on_team(), 5000);
  }
}

namespace
{
// 1210 grains (above the one-thread limit of 1000) on a compressed lattice in a periodic box,
// with random sizes and velocities: every grain in contact, the list rebuilt during the run.
Simulation lattice(double eta_f)
{
  SimulationSettings s;
  const double d = 2e-3, a = 0.985 * d;  // 1.5 % overlaps
  const int nx = 11, ny = 11, nz = 10;
  s.domain.lo = {0, 0, 0};
  s.domain.hi = {nx * a, ny * a, nz * a};
  s.domain.periodic = {true, true, true};
  s.contact.youngs_modulus = test::E_grain;
  s.contact.poisson_ratio = test::nu_grain;
  s.contact.mu_p = 0.3;
  s.contact.alpha = 0.5;
  s.dt = 1.5e-7;
  if (eta_f > 0)
  {
    s.lubrication.eta_f = eta_f;
    s.lubrication.gap_min = 0.01 * d;
    s.lubrication.gap_max = 0.2 * d;
    s.lubrication.far_interval = 5;
  }
  Simulation sim(s);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> r(0.47 * d, 0.5 * d), v(-2.5, 2.5);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k)
        sim.particles().add({(i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a}, r(rng), test::rho_grain,
                            {v(rng), v(rng), v(rng)}, {500 * v(rng), 500 * v(rng), 500 * v(rng)});
  return sim;
}
}  // namespace

TEST(Threads, TrajectoryDoesNotDependOnTheThreadsThatRunTheStep)
{
  if (omp_get_max_threads() < 2)
    omp_set_num_threads(2);
  for (const double eta_f : {0.0, 1e-2})
  {
    Simulation fixed = lattice(eta_f), varying = lattice(eta_f);
    fixed.initialise();
    varying.initialise();
    ASSERT_EQ(fixed.thread_partitions(), 2);
    fixed.set_active_threads(2);
    for (int k = 0; k < 250; ++k)
    {
      varying.set_active_threads(k % 3 == 0 ? 1 : 2);  // runs of both counts
      fixed.step();
      varying.step();
    }
    EXPECT_GT(fixed.neighbour_list().n_builds(), 1) << "the run should rebuild its list";
    const auto& a = fixed.particles();
    const auto& b = varying.particles();
    for (std::size_t i = 0; i < a.size(); ++i)
    {
      ASSERT_EQ(a.x[i], b.x[i]) << "eta_f " << eta_f << " grain " << i;
      ASSERT_EQ(a.vz[i], b.vz[i]) << "eta_f " << eta_f << " grain " << i;
      ASSERT_EQ(a.wy[i], b.wy[i]) << "eta_f " << eta_f << " grain " << i;
    }
  }
}
