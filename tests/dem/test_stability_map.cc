// The stability map's DEM probes (dem/scenes/stability.h, docs/stability.md): the step
// search finds a sane largest stable ratio for a head-on collision, and at the contact-limited
// step with eta_f = 10 Pa s the explicit lubrication is flagged unstable while the exact
// integration is stable and accurate; plus the step search itself on a synthetic probe and a
// smoke run of `viscol bench --target stability` (tests/dem).

#include "coupling/common/step_search.h"
#include "dem/contact/restitution.h"
#include "dem/scenes/stability.h"
#include "../test_helpers.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

using viscol::testing::slurp;
using namespace viscol;
using namespace viscol::dem;

namespace
{
constexpr double d = 1e-3, rho = 2650;

/// 1 mm grains, E = 2 MPa, e = 0.2, impact 0.5 m/s; eta_f > 0: gap_min = 0.01 d, gap_max = d.
SimulationSettings settings(double eta, LubricationIntegration scheme)
{
  SimulationSettings s;
  s.contact.youngs_modulus = 2e6;
  s.contact.poisson_ratio = 0.2;
  s.contact.mu_p = 0.3;
  s.contact.alpha = alpha_from_restitution(0.2, false);
  s.lubrication.eta_f = eta;
  s.lubrication.gap_min = 0.01 * d;
  s.lubrication.gap_max = d;
  s.lubrication.integration = scheme;
  s.impact_speed = 0.5;
  return s;
}
}  // namespace

TEST(StabilityMap, StepSearchFindsTheTransition)
{
  // Stable below 3.7; above 1.5 the "answer" drifts by 10 % per unit of ratio (tolerance 5 %).
  int calls = 0;
  auto probe = [&](double r) {
    ++calls;
    StepProbe p;
    p.finished = r < 3.7;
    p.failure = "synthetic";
    p.values = {1.0 + (r > 1.5 ? 0.1 * (r - 1.5) : 0.0)};
    return p;
  };
  StepSearchSettings s;
  s.reference_ratio = 0.05;
  s.start_ratio = 0.2;
  s.max_ratio = 100;
  s.resolution = 0.02;
  const StepSearchResult r = find_largest_stable_ratio(probe, {{"q", 0.05, 0}}, s);
  EXPECT_NEAR(r.largest_stable, 2.0, 2.0 * 0.021);
  EXPECT_LE(r.largest_stable, 2.0 + 1e-12);
  EXPECT_GT(r.smallest_unstable, 2.0);
  EXPECT_NE(r.limited_by.find("accuracy: q"), std::string::npos);
  EXPECT_EQ(static_cast<int>(r.trials.size()) + 1, calls);
  // Blow-up beyond 3.7 only: no quantity drifts.
  auto blow = [](double r) {
    StepProbe p;
    p.finished = r < 3.7;
    p.failure = "synthetic";
    p.values = {1.0};
    return p;
  };
  const StepSearchResult b = find_largest_stable_ratio(blow, {{"q", 0.05, 0}}, s);
  EXPECT_NEAR(b.largest_stable, 3.7, 3.7 * 0.021);
  EXPECT_EQ(b.limited_by, "blow-up: synthetic");
  // The largest ratio is probed itself and reported as no limit.
  s.max_ratio = 3;
  const StepSearchResult c = find_largest_stable_ratio(blow, {{"q", 0.05, 0}}, s);
  EXPECT_DOUBLE_EQ(c.largest_stable, 3.0);
  EXPECT_FALSE(std::isfinite(c.smallest_unstable));
}

TEST(StabilityMap, DryCollisionRatioIsSane)
{
  const CollisionProbe probe(settings(0, LubricationIntegration::explicit_forces), d, rho);
  EXPECT_EQ(probe.estimate().limited_by, "hertz");  // t_H/10 = 23 us < t_R = 98 us
  StepSearchSettings s = probe.search_settings();
  s.resolution = 0.1;
  const StepSearchResult r = find_largest_stable_ratio(
      [&](double x) { return probe(x); }, probe.tolerances(), s);
  EXPECT_NEAR(r.reference[0], 0.2, 0.01);  // the requested restitution at a small step
  EXPECT_GT(r.largest_stable, 0.3);
  EXPECT_LT(r.largest_stable, 5.0);
  EXPECT_FALSE(r.limited_by.empty());
}

TEST(StabilityMap, ExplicitLubricationFailsAtTheContactStepExactDoesNot)
{
  // eta_f = 10 Pa s, gap_min = 0.01 d: t_L is several times below the contact-limited step.
  const CollisionProbe exact(settings(10, LubricationIntegration::exact), d, rho);
  const CollisionProbe expl(settings(10, LubricationIntegration::explicit_forces), d, rho);
  const double contact_step = exact.estimate().stable;
  EXPECT_NE(exact.estimate().limited_by, "lubrication");
  EXPECT_EQ(expl.estimate().limited_by, "lubrication");
  EXPECT_GT(contact_step / expl.estimate().stable, 3.0);
  EXPECT_DOUBLE_EQ(exact.duration(), expl.duration());

  // Explicit at the contact step: the core's detection fires.
  const StepProbe e = expl(contact_step / expl.estimate().stable);
  EXPECT_FALSE(e.finished);
  EXPECT_NE(e.failure.find("explicit lubrication"), std::string::npos) << e.failure;
  // Exact at the same step: finishes, within the tolerances of its small-step answer and of the
  // explicit scheme's small-step answer (same physics).
  const StepProbe x = exact(1.0);
  ASSERT_TRUE(x.finished) << x.failure;
  const StepProbe ref_exact = exact(exact.search_settings().reference_ratio);
  const StepProbe ref_expl = expl(expl.search_settings().reference_ratio);
  ASSERT_TRUE(ref_exact.finished && ref_expl.finished);
  EXPECT_EQ(step_criterion(x, ref_exact.values, exact.tolerances()), "");
  EXPECT_EQ(step_criterion(x, ref_expl.values, exact.tolerances()), "");
}

TEST(StabilityMap, DensePackingExplicitFailsAtTheContactStepExactDoesNot)
{
  // A compacted, agitated bed of 300 grains (d in [0.9, 1.1] mm, E = 2 MPa), eta_f = 10 Pa s at
  // the paper's gap_min = 0.1 d: the explicit scheme fails at the contact-limited step (the
  // step of the exact scheme); the exact one runs there and keeps the small-step answer.
  SimulationSettings s = settings(10, LubricationIntegration::exact);
  s.lubrication.gap_min = 0.1 * d;
  BedSpec spec;
  const Bed bed = stability_bed(s, 300, d, rho, spec);
  const PackingProbe exact(s, bed, spec);
  s.lubrication.integration = LubricationIntegration::explicit_forces;
  const PackingProbe expl(s, bed, spec);
  const double contact_step = exact.estimate().stable;
  const StepProbe e = expl(contact_step / expl.estimate().stable);
  EXPECT_FALSE(e.finished);
  const StepProbe x = exact(1.0);
  ASSERT_TRUE(x.finished) << x.failure;
  const StepProbe ref = exact(exact.search_settings().reference_ratio);
  ASSERT_TRUE(ref.finished) << ref.failure;
  EXPECT_EQ(step_criterion(x, ref.values, exact.tolerances()), "");
}

TEST(StabilityMap, BenchTargetWritesTheMap)
{
  const auto dir = std::filesystem::temp_directory_path() / "viscol_stability_map";
  std::filesystem::remove_all(dir);
  const std::string cmd =
      std::string(VISCOL_BINARY) +
      " bench --target stability --threads 1 --set stability/scenes=collision"
      " --set stability/diameters=1e-3 --set stability/youngs_moduli=2e6"
      " --set stability/restitutions=0.2 --set stability/viscosities=10"
      " --set stability/gap_min=0.01 --set stability/resolution=0.1 --output " +
      dir.string() + " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string json = slurp(dir / "stability_map.json");
  const std::string md = slurp(dir / "stability_map.md");
  EXPECT_NE(json.find("\"largest_stable_ratio\""), std::string::npos);
  EXPECT_NE(json.find("\"revision\""), std::string::npos);
  EXPECT_NE(md.find("explicit lubrication c dt/m_eff > 2"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "summary.json"));
  std::filesystem::remove_all(dir);
}
