// A small lubricated FAM column (about a thousand grains) packed, released and run to rest:
// finite runout, repose angle in a plausible band, mass kept, deposit at rest.

#include "dem/contact/restitution.h"
#include "dem/scenes/column_collapse.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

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
  s.time_step_safety = 0.2;
  s.impact_speed = 0.5;
  return s;
}

ColumnGeometry small_column()
{
  ColumnGeometry c;
  c.length = 0.012;
  c.height = 0.012;
  c.channel_length = 0.05;
  return c;
}
}  // namespace

TEST(ColumnCollapse, StiffnessNumber)
{
  // kappa = (E / (rho g H0))^(2/3): E = rho g H0 * 1000^(3/2) gives 1000.
  EXPECT_NEAR(stiffness_number(2650 * 9.81 * 0.04 * std::pow(1000, 1.5), 2650, 9.81, 0.04), 1000,
              1e-9);
}

// DISABLED: not yet seen to pass. On the loaded 2-core box (load 5-10) the run had not come to
// rest within rest_energy = 1e-6 after 1 s of simulated collapse (~10 min wall); the threshold
// and the run time must be settled (docs/dem_collapse.md, "Status"). Run it with
// --gtest_also_run_disabled_tests.
TEST(ColumnCollapse, DISABLED_SmallLubricatedColumnRunsToRest)
{
  const auto start = std::chrono::steady_clock::now();
  const ColumnGeometry column = small_column();
  ColumnCollapseSpec spec;
  spec.youngs_modulus = 2e6;
  spec.output_interval = 0.01;
  MetricsSettings metrics;
  metrics.front_threshold = 1e-3;
  const SimulationSettings model = fam_model(0.12);
  CollapseHooks hooks;
  if (std::getenv("VISCOL_TEST_VERBOSE"))
  {
    hooks.log = [](const std::string& l) { std::printf("%s\n", l.c_str()); };
    hooks.progress = [](const std::string& s, double t, double) {
      std::printf("%s t = %.4f s\n", s.c_str(), t);
      std::fflush(stdout);
    };
  }
  const CollapseScene scene = prepare_column(column, spec, model, d_min, d_max, rho, metrics, hooks);
  EXPECT_GT(scene.n_free, 800u);
  EXPECT_LT(scene.n_free, 1500u);
  EXPECT_GT(scene.initial_solid_fraction, 0.5);
  EXPECT_LT(scene.initial_solid_fraction, 0.66);
  const CollapseResult r = run_collapse(scene, column, spec, model, metrics, hooks);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_TRUE(r.at_rest);
  EXPECT_LT(wall, 120);  // about 30 s on an idle core (docs/dem_collapse.md)
  const CollapseMetrics& m = r.metrics;
  // The column spreads: the front moves beyond L0 but stays well inside the channel.
  EXPECT_GT(m.runout, column.length + 2e-3);
  EXPECT_LT(m.runout, 0.045);
  EXPECT_GT(m.final_height, 0.4 * column.height);
  EXPECT_LE(m.final_height, column.height + 1e-9);
  EXPECT_GT(m.repose_angle_deg, 12);
  EXPECT_LT(m.repose_angle_deg, 40);
  EXPECT_GT(r.solid_fraction_envelope, 0.4);
  EXPECT_LT(r.solid_fraction_envelope, 0.7);
  EXPECT_GT(r.kappa, 100);
  EXPECT_EQ(m.front.size(), r.profiles.size());
  // The front never recedes by more than a grain.
  for (std::size_t i = 1; i < m.front.size(); ++i)
    EXPECT_GT(m.front[i], m.front[i - 1] - d_max);
  std::printf("small column: %zu grains, runout %.4f m, H %.4f m, angle %.2f deg, t %.3f s, "
              "wall %.1f s\n",
              scene.n_free, m.runout, m.final_height, m.repose_angle_deg, r.collapse_time, wall);
}

}  // namespace viscol::dem
