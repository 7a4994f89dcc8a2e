// A small lubricated FAM column (10 x 10 mm: ~750 grains and ~300 base grains) packed, released
// and run to rest:
// finite runout, repose angle in a plausible band, mass kept, deposit at rest.

#include "dem/contact/restitution.h"
#include "dem/scenes/column_collapse.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <omp.h>

namespace viscol::dem
{
namespace
{
constexpr double d_min = 0.5e-3, d_max = 1.5e-3, rho = 2650;

SimulationSettings fam_model(double eta_f)
{
  SimulationSettings s;
  s.contact.youngs_modulus = 29e9;  // replaced by the spec's softened modulus
  s.contact.poisson_ratio = 0.2;
  s.contact.mu_p = 0.3;
  s.contact.alpha = alpha_from_restitution(0.2, false);
  s.lubrication.eta_f = eta_f;
  s.lubrication.gap_min = 0.1e-3;
  s.lubrication.gap_max = 1e-3;
  s.impact_speed = 0.5;
  return s;
}

ColumnGeometry small_column()
{
  ColumnGeometry c;
  c.length = 0.010;
  c.height = 0.010;
  c.channel_length = 0.03;  // runout ~1.8 L0: the end wall stays 10 d ahead of the front
  return c;
}
}  // namespace

TEST(ColumnCollapse, StiffnessNumber)
{
  // kappa = (E / (rho g H0))^(2/3): E = rho g H0 * 1000^(3/2) gives 1000.
  EXPECT_NEAR(stiffness_number(2650 * 9.81 * 0.04 * std::pow(1000, 1.5), 2650, 9.81, 0.04), 1000,
              1e-9);
}

// The scene's defaults (rest test, step safety 0.5) with E = 2 MPa (kappa 345):
// docs/dem_collapse.md, "Accuracy and cost" gives the measured numbers.
TEST(ColumnCollapse, SmallLubricatedColumnRunsToRest)
{
  // One thread: the trajectory does not depend on the machine (the force summation order changes
  // with the thread count, and the collapse is chaotic), and the CPU time has no spin-waiting.
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  const ColumnGeometry column = small_column();
  ColumnCollapseSpec spec;
  spec.youngs_modulus = 2e6;
  spec.output_interval = 0.01;
  spec.max_time = 1.0;  // bounds the run if the rest test fails
  spec.strict_rest_speed = spec.rest_speed;  // the end of the flow is the verdict here
  MetricsSettings metrics;
  metrics.front_threshold = 1e-3;
  const SimulationSettings model = fam_model(0.12);
  CollapseHooks hooks;
  if (std::getenv("VISCOL_TEST_VERBOSE"))
  {
    hooks.log = [](const std::string& l) { std::printf("%s\n", l.c_str()); };
    hooks.progress = [](const std::string& s, double t, double, const std::string& detail) {
      std::printf("%s t = %.4f s %s\n", s.c_str(), t, detail.c_str());
      std::fflush(stdout);
    };
  }
  const CollapseScene scene = prepare_column(column, spec, model, d_min, d_max, rho, metrics, hooks);
  EXPECT_GT(scene.n_free, 600u);
  EXPECT_LT(scene.n_free, 1000u);
  EXPECT_GT(scene.initial_solid_fraction, 0.5);
  EXPECT_LT(scene.initial_solid_fraction, 0.66);
  const CollapseResult r = run_collapse(scene, column, spec, model, metrics, hooks);
  omp_set_num_threads(threads);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double cpu = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  EXPECT_TRUE(r.at_rest);  // stopped by the rest test, not by max_time
  EXPECT_LT(r.collapse_time, 0.9 * spec.max_time);
  // CPU time (all threads), not wall time: the shared box's load must not fail the test.
  // Measured ~30 s (docs/dem_collapse.md).
  EXPECT_LT(cpu, 90);
  const CollapseMetrics& m = r.metrics;
  // The column spreads: the front moves beyond L0 but stays well inside the channel.
  EXPECT_GT(m.runout, column.length + 2e-3);
  EXPECT_LT(m.runout, column.channel_length - 3e-3);
  EXPECT_GT(m.final_height, 0.4 * column.height);
  EXPECT_LE(m.final_height, column.height + 1e-9);
  EXPECT_TRUE(std::isfinite(m.runout));
  EXPECT_TRUE(std::isfinite(m.repose_angle_deg));
  EXPECT_GT(m.repose_angle_deg, 15);
  EXPECT_LT(m.repose_angle_deg, 35);
  EXPECT_GT(r.solid_fraction_envelope, 0.4);
  EXPECT_LT(r.solid_fraction_envelope, 0.7);
  EXPECT_GT(r.kappa, 100);
  EXPECT_EQ(m.front.size(), r.profiles.size());
  // The front never recedes by more than a grain.
  for (std::size_t i = 1; i < m.front.size(); ++i)
    EXPECT_GT(m.front[i], m.front[i - 1] - d_max);
  std::printf("small column: %zu grains, runout %.4f m, H %.4f m, angle %.2f deg, t %.3f s, "
              "wall %.1f s, cpu %.1f s\n",
              scene.n_free, m.runout, m.final_height, m.repose_angle_deg, r.collapse_time, wall, cpu);
}

}  // namespace viscol::dem
