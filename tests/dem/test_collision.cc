// Binary collisions against Hertz theory and the Tsuji restitution (tests/dem).

#include "dem/contact/restitution.h"
#include "helpers.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace viscol::dem;
using namespace viscol::dem::test;

namespace
{
constexpr double R = 1.25e-3;  // 2.5 mm spheres

struct CollisionResult
{
  double contact_time, peak_overlap, restitution, energy_ratio;
};

/// Head-on collision at approach (relative) speed u, starting just before contact.
CollisionResult collide(double u, double alpha, bool clip, double steps_per_contact = 4000)
{
  const double m = rho_grain * 4.0 / 3.0 * pi * R * R * R, m_eff = 0.5 * m;
  const double k_n = 4.0 / 3.0 * std::sqrt(0.5 * R) * effective_youngs_modulus(E_grain, nu_grain);
  const double t_c = 3.21806546 * std::pow(m_eff * m_eff / (k_n * k_n * u), 0.2);
  SimulationSettings s = two_sphere_settings(alpha, t_c / steps_per_contact);
  s.contact.clip_attractive = clip;
  s.impact_speed = u;
  Simulation sim(s);
  const double gap = 1e-3 * u * t_c;  // a few steps of flight
  sim.particles().add({-R - gap / 2, 0, 0}, R, rho_grain, {0.5 * u, 0, 0});
  sim.particles().add({R + gap / 2, 0, 0}, R, rho_grain, {-0.5 * u, 0, 0});
  const double e0 = sim.particles().kinetic_energy();
  CollisionResult r{0, 0, 0, 0};
  bool touched = false;
  for (long k = 0; k < 100 * static_cast<long>(steps_per_contact); ++k)
  {
    const double before = overlap01(sim);
    sim.step();
    const double after = overlap01(sim);
    r.peak_overlap = std::max(r.peak_overlap, after);
    // Contact time from the interpolated zero crossings of the overlap.
    if (before <= 0 && after > 0)
    {
      r.contact_time -= sim.time() - s.dt * after / (after - before);
      touched = true;
    }
    if (touched && before > 0 && after <= 0)
    {
      r.contact_time += sim.time() - s.dt * after / (after - before);
      break;
    }
  }
  sim.step();
  const auto& p = sim.particles();
  r.restitution = (p.vx[1] - p.vx[0]) / u;
  r.energy_ratio = p.kinetic_energy() / e0;
  return r;
}
}  // namespace

TEST(Collision, HertzUndampedHeadOn)
{
  // 0.1 m/s is the approach (relative) speed: Hertz's t_c = 17.41 us and d_max = 0.5915 um for
  // two 2.5 mm grains (each at 0.1 m/s would give 15.2 us).
  const CollisionResult r = collide(0.1, 0.0, false);
  EXPECT_NEAR(r.contact_time, 17.41e-6, 0.005 * 17.41e-6);
  EXPECT_NEAR(r.peak_overlap, 0.5915e-6, 0.005 * 0.5915e-6);
  EXPECT_NEAR(r.energy_ratio, 1.0, 1e-6);
  EXPECT_NEAR(r.restitution, 1.0, 1e-6);
}

TEST(Collision, HertzTheoryValues)
{
  // Hertz: t_c = 3.2181 (m_eff^2/(k_n^2 u))^(1/5), d_max = (5 m_eff u^2/(4 k_n))^(2/5).
  const double m = rho_grain * 4.0 / 3.0 * pi * R * R * R, m_eff = 0.5 * m;
  const double k_n = 4.0 / 3.0 * std::sqrt(0.5 * R) * effective_youngs_modulus(E_grain, nu_grain);
  auto t_c = [&](double u) { return 3.21806546 * std::pow(m_eff * m_eff / (k_n * k_n * u), 0.2); };
  auto d_max = [&](double u) { return std::pow(1.25 * m_eff * u * u / k_n, 0.4); };
  EXPECT_NEAR(t_c(0.1), 17.41e-6, 0.001 * 17.41e-6);
  EXPECT_NEAR(d_max(0.1), 0.5915e-6, 0.001 * 0.5915e-6);
  // Reading 0.1 m/s as each sphere's speed (approach 0.2 m/s) does not reproduce them.
  EXPECT_GT(std::abs(t_c(0.2) / 17.41e-6 - 1), 0.1);
  EXPECT_NEAR(hertz_dimensionless_contact_time(), 3.21806546, 1e-6);
}

TEST(Collision, RestitutionMatchesRequest)
{
  for (bool clip : {false, true})
    for (double e : {0.2, 0.5, 0.9})
    {
      const double alpha = alpha_from_restitution(e, clip);
      for (double u : {0.01, 0.1, 1.0})
      {
        const CollisionResult r = collide(u, alpha, clip, 2000);
        EXPECT_NEAR(r.restitution, e, 0.005) << "clip " << clip << " e " << e << " u " << u;
      }
    }
}

TEST(Collision, AlphaRestitutionRelation)
{
  // Unclipped (the default rule): e = 0.2 needs alpha = 1.0195; alpha = 0.9 gives e = 0.2513.
  EXPECT_NEAR(alpha_from_restitution(0.2, false), 1.0195, 5e-4);
  EXPECT_NEAR(restitution_from_alpha(0.9, false), 0.2513, 5e-4);
  // Clipping the attractive tail raises e for the same alpha (0.2 -> 0.33 at alpha 1.02).
  EXPECT_NEAR(restitution_from_alpha(1.0195, true), 0.325, 2e-3);
  const CollisionResult r = collide(0.1, 0.9, false, 2000);
  EXPECT_NEAR(r.restitution, 0.2513, 0.005);
}
