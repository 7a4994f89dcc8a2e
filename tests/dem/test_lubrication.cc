// Lubrication kernels against paper Eq. 2.2, 2.3, 2.5, and a viscous approach (tests/dem).

#include "dem/contact/drag.h"
#include "dem/contact/lubrication.h"
#include "helpers.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace viscol::dem;
using namespace viscol::dem::test;

namespace
{
constexpr double R = 1.25e-3, d = 2.5e-3;

/// Eqs. 2.2a,b as printed (tangential_G_f = false: the tests below check the printed formulas and
/// switch the reading on where they test it).
Lubrication paper_lubrication(double eta, bool G_f)
{
  Lubrication l;
  l.eta_f = eta;
  l.gap_min = d / 10;
  l.gap_max = d;
  l.use_G_f = G_f;
  l.tangential_G_f = false;
  return l;
}
}  // namespace

TEST(Lubrication, EquationsAtSeveralGaps)
{
  const Lubrication l = paper_lubrication(1e-3, true);
  const double R_eff = 0.5 * R, V = std::pow(d / 1.25, 3);
  EXPECT_NEAR(l.volume(), V, 1e-15 * V);
  for (double gap : {0.3e-3, 0.5e-3, 1e-3, 2e-3})
  {
    const double G = 1 - 1 / std::sqrt(1 + V / (pi * R_eff * gap * gap));
    const double cn = 6 * pi * 1e-3 * R_eff * R_eff * G * G / gap;
    const double ct = 6 * pi * 1e-3 * R_eff * (8.0 / 15.0 * std::log(R_eff / gap) + 0.9588);
    const auto c = lubrication_coefficients(l, l.volume(), 2 * R_eff, 2 * R_eff, gap);
    EXPECT_NEAR(c.normal, cn, 1e-13 * cn) << gap;
    EXPECT_NEAR(c.tangential, ct, 1e-13 * std::abs(ct)) << gap;
  }
  // G_f runs from about 0.9 at gap_min to about 0.2 at gap_max (paper section 4.1).
  EXPECT_NEAR(lubrication_G_f(R_eff, l.gap_min, V), 0.877, 2e-3);
  EXPECT_NEAR(lubrication_G_f(R_eff, l.gap_max, V), 0.222, 2e-3);
}

TEST(Lubrication, ClampAndCutOff)
{
  const Lubrication l = paper_lubrication(1e-2, true);
  const double R_eff = 0.5 * R;
  const auto at_min = lubrication_coefficients(l, l.volume(), 2 * R_eff, 2 * R_eff, l.gap_min);
  for (double gap : {0.5 * l.gap_min, 0.0, -1e-6})  // below gap_min and overlapping
  {
    const auto c = lubrication_coefficients(l, l.volume(), 2 * R_eff, 2 * R_eff, gap);
    EXPECT_EQ(c.normal, at_min.normal);
    EXPECT_EQ(c.tangential, at_min.tangential);
  }
  EXPECT_GT(lubrication_coefficients(l, l.volume(), 2 * R_eff, 2 * R_eff, 0.999 * l.gap_max).normal, 0);
  EXPECT_EQ(lubrication_coefficients(l, l.volume(), 2 * R_eff, 2 * R_eff, l.gap_max).normal, 0);
  EXPECT_EQ(lubrication_coefficients(l, l.volume(), 2 * R_eff, 2 * R_eff, 2 * l.gap_max).tangential, 0);
  // G_f switched off: G_f = 1.
  const Lubrication one = paper_lubrication(1e-2, false);
  const double gap = 1e-3;
  EXPECT_NEAR(lubrication_coefficients(one, one.volume(), 2 * R_eff, 2 * R_eff, gap).normal,
              6 * pi * 1e-2 * R_eff * R_eff / gap, 1e-15);
}

namespace
{
/// Approach speed of two spheres (R each) along their line of centres, integrated by the DEM,
/// sampled when the gap passes `targets`.
std::vector<double> viscous_approach(double eta, bool G_f, double u0, double gap0,
                                     const std::vector<double>& targets)
{
  SimulationSettings s = two_sphere_settings(1.0, 2e-7);
  s.lubrication = paper_lubrication(eta, G_f);
  Simulation sim(s);
  sim.particles().add({-R - gap0 / 2, 0, 0}, R, rho_grain, {0.5 * u0, 0, 0});
  sim.particles().add({R + gap0 / 2, 0, 0}, R, rho_grain, {-0.5 * u0, 0, 0});
  std::vector<double> u;
  std::size_t next = 0;
  double gap_prev = gap0, u_prev = u0;
  while (next < targets.size() && sim.step_count() < 2000000)
  {
    sim.step();
    const double gap = -overlap01(sim);
    const double uu = sim.particles().vx[0] - sim.particles().vx[1];
    if (gap <= targets[next])
    {
      const double th = (gap_prev - targets[next]) / (gap_prev - gap);
      u.push_back(u_prev + th * (uu - u_prev));
      ++next;
    }
    gap_prev = gap;
    u_prev = uu;
  }
  return u;
}
}  // namespace

TEST(Lubrication, ViscousApproachFollowsTheOde)
{
  // m_eff du/dgap = 6 pi eta R_eff^2 G_f^2 / max(gap, gap_min): with G_f = 1 and gap > gap_min
  // u(gap) = u0 - (6 pi eta R_eff^2 / m_eff) ln(gap0 / gap); below gap_min the rate is constant.
  const double eta = 0.05, u0 = 0.2, gap0 = 0.99 * d;
  const double m_eff = 0.5 * rho_grain * 4.0 / 3.0 * pi * R * R * R, R_eff = 0.5 * R;
  const double A = 6 * pi * eta * R_eff * R_eff / m_eff;
  const double gmin = d / 10;
  const std::vector<double> targets = {2e-3, 1e-3, 0.5e-3, gmin, 0.5 * gmin};
  const auto u = viscous_approach(eta, false, u0, gap0, targets);
  ASSERT_EQ(u.size(), targets.size());
  for (std::size_t k = 0; k + 1 < targets.size(); ++k)
  {
    const double exact = u0 - A * std::log(gap0 / targets[k]);
    EXPECT_NEAR(u[k], exact, 1e-3 * u0) << targets[k];
  }
  const double at_min = u0 - A * std::log(gap0 / gmin);
  EXPECT_NEAR(u.back(), at_min - A * (gmin - 0.5 * gmin) / gmin, 1e-3 * u0);

  // With G_f: the same ODE by quadrature (Simpson on ln(gap)).
  const auto ug = viscous_approach(eta, true, u0, gap0, {0.5e-3});
  ASSERT_EQ(ug.size(), 1u);
  const double V = std::pow(d / 1.25, 3);
  const int n = 2000;
  const double a = std::log(0.5e-3), b = std::log(gap0), h = (b - a) / n;
  double integral = 0;
  for (int k = 0; k <= n; ++k)
  {
    const double g = std::exp(a + k * h);
    const double G = lubrication_G_f(R_eff, g, V);
    integral += (k == 0 || k == n ? 1 : (k % 2 ? 4 : 2)) * G * G;  // integrand G^2/g dg = G^2 dln g
  }
  integral *= h / 3;
  EXPECT_NEAR(ug[0], u0 - A * integral, 1e-3 * u0);
}

TEST(Drag, StokesDragInALinearProfile)
{
  StokesDrag s;
  s.enabled = true;
  s.eta_f = 1e-3;
  s.grad_row[2] = {100, 0, 0};  // u_z = 100 x
  const Vec3 f = stokes_drag(s, R, {0.01, 0, 0}, {0, 0, 0.5});
  EXPECT_NEAR(f.z, 3 * pi * 2 * R * 1e-3 * (1.0 - 0.5), 1e-15);
  EXPECT_EQ(f.x, 0);
}

TEST(Lubrication, SphereSphereTangentialForm)
{
  // Jeffrey & Onishi's leading term: 6 pi eta 4ab(2a^2+ab+2b^2)/(15(a+b)^3) ln((a+b)/(2 gap)),
  // a/6 ln(a/gap) for equal spheres; symmetric in a, b; the normal force is Eq. 2.2a's.
  Lubrication l = paper_lubrication(1e-3, true);
  l.tangential_form = TangentialLubricationForm::sphere_sphere;
  const Lubrication paper = paper_lubrication(1e-3, true);
  for (double gap : {0.3e-3, 0.5e-3, 1e-3})
  {
    const auto c = lubrication_coefficients(l, l.volume(), R, R, gap);
    EXPECT_NEAR(c.tangential, 6 * pi * 1e-3 * R / 6 * std::log(R / gap), 1e-13 * c.tangential);
    EXPECT_EQ(c.normal, lubrication_coefficients(paper, paper.volume(), R, R, gap).normal);
    const double a = 1e-3, b = 1.5e-3;
    const auto ab = lubrication_coefficients(l, l.volume(), a, b, gap);
    const auto ba = lubrication_coefficients(l, l.volume(), b, a, gap);
    EXPECT_DOUBLE_EQ(ab.tangential, ba.tangential);
    EXPECT_NEAR(ab.tangential,
                6 * pi * 1e-3 * 4 * a * b * (2 * a * a + a * b + 2 * b * b) /
                    (15 * std::pow(a + b, 3)) * std::log((a + b) / (2 * gap)),
                1e-13 * ab.tangential);
  }
  // At the clamped gap <d>/10 the paper's (sphere-wall) bracket is 2.70x the two spheres'.
  const double ratio = lubrication_coefficients(paper, paper.volume(), R, R, l.gap_min).tangential /
                       lubrication_coefficients(l, l.volume(), R, R, l.gap_min).tangential;
  EXPECT_NEAR(ratio, 2.698, 1e-3);
}

TEST(Lubrication, TangentialGfAndNoneInContact)
{
  Lubrication l = paper_lubrication(1e-2, true);
  const double R_eff = 0.5 * R;
  Lubrication with_G = l;
  with_G.tangential_G_f = true;
  for (double gap : {0.5 * l.gap_min, 0.5e-3, 1e-3, 2e-3})
  {
    const auto c = lubrication_coefficients(l, l.volume(), R, R, gap);
    const auto cg = lubrication_coefficients(with_G, l.volume(), R, R, gap);
    const double G = lubrication_G_f(R_eff, std::max(gap, l.gap_min), l.volume());
    EXPECT_NEAR(cg.tangential, c.tangential * G * G, 1e-14 * c.tangential);
    EXPECT_EQ(cg.normal, c.normal);
  }
  // in_contact false: overlapping pairs have none; pairs apart below gap_min keep the clamp.
  Lubrication apart = l;
  apart.in_contact = false;
  const auto overlap = lubrication_coefficients(apart, l.volume(), R, R, -1e-6);
  EXPECT_EQ(overlap.normal, 0);
  EXPECT_EQ(overlap.tangential, 0);
  const auto near = lubrication_coefficients(apart, l.volume(), R, R, 0.0);
  EXPECT_EQ(near.normal, lubrication_coefficients(l, l.volume(), R, R, l.gap_min).normal);
  const auto k = LubricationPairConstants::from(apart, apart.volume(), R, R);
  EXPECT_EQ(k.normal_at_min, 0);
  EXPECT_EQ(k.tangential_at_min, 0);
}

namespace
{
/// Two overlapping grains sliding past each other for `steps` steps: the relative tangential
/// speed at the end.
double sliding_speed(double eta, bool in_contact, LubricationIntegration scheme, int steps)
{
  SimulationSettings s = two_sphere_settings(1.0, 2e-7);
  if (eta > 0)
  {
    s.lubrication = paper_lubrication(eta, true);
    s.lubrication.in_contact = in_contact;
    s.lubrication.integration = scheme;
  }
  Simulation sim(s);
  const double overlap = 1e-6;  // pressed together: still in contact after `steps`
  sim.particles().add({-R + overlap / 2, 0, 0}, R, rho_grain, {0.01, 0, 0.05});
  sim.particles().add({R - overlap / 2, 0, 0}, R, rho_grain, {-0.01, 0, -0.05});
  for (int k = 0; k < steps; ++k)
    sim.step();
  EXPECT_GT(overlap01(sim), 0);
  return sim.particles().vz[0] - sim.particles().vz[1];
}
}  // namespace

TEST(Lubrication, NoneInContactLeavesTheDryContact)
{
  // With dem/lubrication_in_contact = false an overlapping pair moves as the dry one does, by
  // either scheme; with it (the default) lubrication slows the sliding further.
  const int steps = 40;
  const double dry = sliding_speed(0, true, LubricationIntegration::explicit_forces, steps);
  for (auto scheme : {LubricationIntegration::explicit_forces, LubricationIntegration::exact})
  {
    EXPECT_NEAR(sliding_speed(10, false, scheme, steps), dry, 1e-12 * std::abs(dry));
    EXPECT_LT(sliding_speed(10, true, scheme, steps), dry - 1e-3 * std::abs(dry));
  }
}
