// Measurement kernels of the shear cell on constructed inputs with hand-computed answers.

#include "dem/contact/lubrication.h"
#include "dem/measure/fabric.h"
#include "dem/measure/profiles.h"
#include "dem/measure/steady_state.h"
#include "dem/measure/wall_stress.h"
#include "dem/scenes/shear_cell.h"
#include "dem/simulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace viscol::dem;

TEST(SphereSlab, WholeHalfAndCap)
{
  const double r = 1.5;
  const double V = 4.0 / 3.0 * pi * r * r * r;
  EXPECT_NEAR(measure::sphere_slab_volume(0, r, -2, 2), V, 1e-12);
  EXPECT_NEAR(measure::sphere_slab_volume(0, r, 0, 5), 0.5 * V, 1e-12);
  // Cap of height 0.5: pi h^2 (3r - h)/3.
  EXPECT_NEAR(measure::sphere_slab_volume(0, r, 1.0, 9), pi * 0.25 * (4.5 - 0.5) / 3, 1e-12);
  EXPECT_EQ(measure::sphere_slab_volume(0, r, 3, 4), 0.0);
}

TEST(Profiles, SolidFractionVelocityTemperature)
{
  // Two grains in slab [0,1), two in [1,2), unit cross-section area; radius 0.1 fully inside.
  ParticleSet p;
  const double r = 0.1, rho = 2;
  p.add({0.5, 0, 0}, r, rho, {1, 0, 0});
  p.add({0.5, 0.5, 0}, r, rho, {-1, 0, 2});
  p.add({1.5, 0, 0}, r, rho, {0, 3, 0});
  p.add({1.5, 0.5, 0}, r, rho, {0, 1, 0});
  const measure::Profile pr = measure::slab_profile(p, 0, 2, 2, 1.0);
  const double v = 4.0 / 3.0 * pi * r * r * r;
  EXPECT_NEAR(pr.phi[0], 2 * v, 1e-14);
  EXPECT_NEAR(pr.uz[0], 1.0, 1e-14);
  EXPECT_NEAR(pr.uy[1], 2.0, 1e-14);
  // Fluctuations: bin 0: (1,0,-1), (-1,0,1) -> |.|^2 = 2 each; bin 1: (0,1,0), (0,-1,0) -> 1 each.
  // T_g = rho * (2 + 2 + 1 + 1) / 4 = 2 * 1.5 = 3.
  EXPECT_NEAR(measure::granular_temperature(p, pr, 0, 2, rho), 3.0, 1e-13);
  // Only the first slab: rho * 2.
  EXPECT_NEAR(measure::granular_temperature(p, pr, 0, 1, rho), 4.0, 1e-13);
  EXPECT_NEAR(measure::slab_solid_fraction(p, 0, 2, 1.0), 4 * v / 2, 1e-14);
}

TEST(Profiles, LineFit)
{
  ParticleSet p;
  for (int k = 0; k < 10; ++k)
    p.add({0.1 * k, 0, 0}, 0.01, 1, {0, 0, 3.0 - 2.0 * 0.1 * k});
  const auto f = measure::velocity_gradient(p, 0, 1, 2);
  EXPECT_NEAR(f.slope, -2.0, 1e-12);
  EXPECT_NEAR(f.intercept, 3.0, 1e-12);
}

namespace
{
/// A box for a row of 1 mm grains along x, soft Hertz contacts (E 1e8 Pa), at rest.
SimulationSettings row_settings()
{
  SimulationSettings s;
  s.domain.lo = {-0.01, -0.01, -0.01};
  s.domain.hi = {0.03, 0.01, 0.01};
  s.contact.youngs_modulus = 1e8;
  s.contact.alpha = 0.5;
  s.dt = 1e-7;
  return s;
}
}  // namespace

TEST(Fabric, ChainOfFourContacts)
{
  // Four grains in a row along x, each overlapping its neighbours: contacts 1, 2, 2, 1 ->
  // Z_c = 1.5, phi_NR = 0.5; plus one isolated grain (0 contacts): Z_c = 1.2, phi_NR = 0.4.
  Simulation sim(row_settings());
  const double r = 1e-3;
  // Overlaps 10, 10 and 40 micrometres: Hertz forces in the ratio 1 : 1 : 8.
  const double xs[4] = {0, 1.99e-3, 3.98e-3, 5.94e-3};
  for (double x : xs)
    sim.particles().add({x, 0, 0}, r, 2650);
  sim.particles().add({0.02, 0.005, 0}, r, 2650);
  sim.initialise();
  // phi_NR: the two middle grains' volume over the slab's, (hi - lo) x area.
  const double area = 1e-4, v_grain = 4.0 / 3.0 * 3.14159265358979323846 * r * r * r;
  const auto c = measure::coordination(sim.particles(), sim.contact_counts(), -1, 1, area);
  EXPECT_EQ(c.n, 5u);
  EXPECT_NEAR(c.Z_c, 6.0 / 5.0, 1e-14);
  EXPECT_NEAR(c.x_NR, 2.0 / 5.0, 1e-14);
  EXPECT_NEAR(c.phi_NR, 2 * v_grain / (2 * area), 1e-14 * c.phi_NR);
  const auto c4 = measure::coordination(sim.particles(), sim.contact_counts(), -1, 0.01, area);
  EXPECT_NEAR(c4.Z_c, 1.5, 1e-14);
  EXPECT_NEAR(c4.x_NR, 0.5, 1e-14);
  EXPECT_NEAR(c4.phi_NR, 2 * v_grain / (1.01 * area), 1e-14 * c4.phi_NR);
  // Strong network: mean force (1 + 1 + 8)/3 f_1: only the third contact is strong.
  double f_mean = 0;
  const auto chains = measure::strong_network(sim.particles(), sim.pairs(), f_mean);
  ASSERT_EQ(chains.size(), 1u);
  EXPECT_NEAR(chains[0].force / f_mean, 3 * 8.0 / 10.0, 1e-3);  // elastic only: at rest
  EXPECT_NEAR(std::abs(chains[0].a.x - chains[0].b.x), 1.96e-3, 1e-12);
  const std::string vtp = measure::force_network_vtp(chains);
  EXPECT_NE(vtp.find("NumberOfLines=\"1\""), std::string::npos);
  // As numbers (paper Fig. 10): 1 of 3 contacts strong, carrying 8 of 10; its two grains form
  // one cluster, one strong contact each.
  const auto sn = measure::strong_network_measures(sim.particles(), sim.pairs(), -1, 1);
  EXPECT_EQ(sn.contacts, 3u);
  EXPECT_EQ(sn.strong, 1u);
  EXPECT_NEAR(sn.contact_share, 1.0 / 3.0, 1e-14);
  EXPECT_NEAR(sn.force_share, 0.8, 1e-3);
  EXPECT_EQ(sn.largest_cluster, 1.0);
  EXPECT_EQ(sn.strong_degree, 1.0);
  // A slab holding the first two grains: the contacts that touch them, (0,1) and (1,2), equal
  // forces, both at the mean: all strong, one cluster of three grains.
  const auto left = measure::strong_network_measures(sim.particles(), sim.pairs(), -1, 3e-3);
  EXPECT_EQ(left.contacts, 2u);
  EXPECT_EQ(left.strong, 2u);
  EXPECT_NEAR(left.force_share, 1.0, 1e-12);
  EXPECT_EQ(left.largest_cluster, 1.0);
  EXPECT_NEAR(left.strong_degree, 4.0 / 3.0, 1e-14);
}

TEST(Fabric, StrongNetworkOfTwoSeparateChains)
{
  // Overlaps 40, 10, 40 micrometres: forces 8 : 1 : 8, mean 17/3; the outer two contacts are
  // strong and share no grain: two clusters of two grains (largest 2 of 4).
  Simulation sim(row_settings());
  const double r = 1e-3;
  for (double x : {0.0, 1.96e-3, 3.95e-3, 5.91e-3})
    sim.particles().add({x, 0, 0}, r, 2650);
  sim.initialise();
  const auto sn = measure::strong_network_measures(sim.particles(), sim.pairs(), -1, 1);
  EXPECT_EQ(sn.contacts, 3u);
  EXPECT_EQ(sn.strong, 2u);
  EXPECT_NEAR(sn.contact_share, 2.0 / 3.0, 1e-14);
  EXPECT_NEAR(sn.force_share, 16.0 / 17.0, 1e-3);
  EXPECT_EQ(sn.largest_cluster, 0.5);
  EXPECT_EQ(sn.strong_degree, 1.0);
}

TEST(WallStress, SplitSumsToTotal)
{
  RigidGroup b, t;
  b.contact_force = {-90, 0, -30};
  b.lubrication_force = {-10, 0, -6};
  t.contact_force = {95, 0, 28};
  t.lubrication_force = {5, 0, 8};
  const auto w = measure::wall_stress(b, t, 2.0);
  EXPECT_NEAR(w.sigma, 50, 1e-12);       // (100 + 100) / 4
  EXPECT_NEAR(w.tau_c, 14.5, 1e-12);     // (28 + 30) / 4
  EXPECT_NEAR(w.tau_v, 3.5, 1e-12);      // (8 + 6) / 4
  EXPECT_NEAR(w.tau, w.tau_c + w.tau_v, 1e-12);
  EXPECT_NEAR(w.tau_top, 18, 1e-12);
  EXPECT_NEAR(w.tau_bottom, 18, 1e-12);
}

TEST(SteadyState, BlockAverageOfCorrelatedNoise)
{
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0, 1);
  const std::size_t n = 1 << 14;
  std::vector<double> white(n), ar(n);
  double a = 0;
  const double rho = 0.9;  // AR(1): SE inflates by sqrt((1+rho)/(1-rho)) = sqrt(19)
  for (std::size_t k = 0; k < n; ++k)
  {
    white[k] = g(rng);
    a = rho * a + std::sqrt(1 - rho * rho) * g(rng);
    ar[k] = a;
  }
  const auto w = measure::block_average(white, 0, n);
  EXPECT_NEAR(w.error, 1 / std::sqrt(double(n)), 0.25 / std::sqrt(double(n)));
  const auto c = measure::block_average(ar, 0, n);
  const double expected = std::sqrt(19.0 / n);
  EXPECT_GT(c.error, 0.7 * expected);
  EXPECT_LT(c.error, 1.4 * expected);
}

TEST(SteadyState, DetectsTheEndOfATransient)
{
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0, 0.01);
  std::vector<double> x;
  for (int k = 0; k < 400; ++k)
    x.push_back((k < 100 ? 0.5 * std::exp(-k / 20.0) : 0.0) + 0.3 + g(rng));
  const auto w = measure::detect_steady({&x}, 100);
  EXPECT_TRUE(w.steady);
  EXPECT_GE(w.start, 40u);
  EXPECT_LE(w.start, 150u);
  // A drifting series is not steady.
  std::vector<double> drift;
  for (int k = 0; k < 400; ++k)
    drift.push_back(0.3 + 0.0005 * k + g(rng));
  EXPECT_FALSE(measure::detect_steady({&drift}, 100).steady);
}

// A window inside one slow swing of the bed (the 6400-grain I_c 0.5 cell's trap, strain 2.7-5:
// phi 0.49 against 0.555 later): a hump over the window whose halves agree is not steady, while
// noise alone (white, or correlated over ~10 samples) passes.
TEST(SteadyState, AHumpWhoseHalvesAgreeIsNotSteady)
{
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0, 0.01);
  const double pi = 3.14159265358979;
  std::vector<double> hump, white;
  for (int k = 0; k < 400; ++k)
  {
    hump.push_back(0.5 + 0.02 * std::sin(pi * k / 400.0) + g(rng));
    white.push_back(0.5 + g(rng));
  }
  const auto h = measure::detect_steady({&hump}, 100);
  EXPECT_LE(h.start, 100u);
  EXPECT_FALSE(h.steady) << h.max_z;
  EXPECT_GT(h.max_z, 3.0);
  // The halves alone agree: the hump is symmetric about the middle.
  const auto first = measure::block_average(hump, 0, 200, 4), second = measure::block_average(hump, 200, 400, 4);
  EXPECT_LT(std::abs(first.mean - second.mean), 2 * std::hypot(first.error, second.error));
  int passed = 0;
  for (int seed = 0; seed < 20; ++seed)
  {
    std::mt19937_64 r(100 + seed);
    std::vector<double> w, c;
    double b = 0;
    for (int k = 0; k < 400; ++k)
    {
      w.push_back(0.5 + g(r));
      b = 0.9 * b + std::sqrt(1 - 0.81) * g(r);
      c.push_back(0.5 + b);
    }
    passed += measure::detect_steady({&w}, 100).steady;
    passed += measure::detect_steady({&c}, 100).steady;
  }
  EXPECT_GE(passed, 36);  // of 40: two tests at z 3 reject stationary noise rarely
  EXPECT_TRUE(measure::detect_steady({&white}, 100).steady);
}

TEST(GeNumbers, DryLimitAndContinuity)
{
  EXPECT_NEAR(ge_lambda(1e15), 1.0 / 9.0, 1e-15);
  EXPECT_NEAR(ge_lambda(1e6), 1.0 / 9.0, 1e-6);
  // Series and direct forms meet smoothly near St = 18e3.
  EXPECT_NEAR(ge_lambda(17999), ge_lambda(18001), 1e-8);
  EXPECT_NEAR(ge_G(0.3, 0), 12 * 0.09 / 9, 1e-15);
  EXPECT_NEAR(ge_A(0.1, 0), 1.0, 1e-15);
  EXPECT_NEAR(ge_A(0.1, 0.1), 4 - 3.0 / 42, 1e-14);
  // Viscous limit St -> 0: lambda -> 1/18, G -> 12 I_v.
  EXPECT_NEAR(ge_lambda(1e-3), 1.0 / 18.0, 1e-5);
}
