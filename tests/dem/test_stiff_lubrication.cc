// Stiff lubrication: the exactly integrated pair damping (dem/lubrication_integration =
// exact) against the analytic decay, the viscous-approach ODE, energy and momenta; the explicit
// scheme blowing up at the same step; the stable-step estimate of each scheme (tests/dem).

#include "dem/contact/lubrication.h"
#include "helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>

using namespace viscol::dem;
using namespace viscol::dem::test;

namespace
{
constexpr double R = 1.25e-3, d = 2.5e-3;
constexpr double E_soft = 1e6;  // Pa: softened grains, so that lubrication is the stiff part

SimulationSettings stiff_settings(double eta, LubricationIntegration scheme, double dt)
{
  SimulationSettings s = two_sphere_settings(1.0, dt);
  s.contact.youngs_modulus = E_soft;
  s.lubrication.eta_f = eta;
  s.lubrication.gap_min = d / 10;
  s.lubrication.gap_max = d;
  s.lubrication.use_G_f = false;  // constant coefficients below gap_min: a closed-form decay
  s.lubrication.integration = scheme;
  return s;
}

double m_grain() { return rho_grain * 4.0 / 3.0 * pi * R * R * R; }

/// Relaxation time of the normal lubrication at gap_min, m_eff / c_n (G_f = 1).
double t_lub(double eta) { return 0.5 * m_grain() / (6 * pi * eta * 0.25 * R * R / (d / 10)); }

Vec3 angular_momentum(const Simulation& sim)
{
  const auto& p = sim.particles();
  Vec3 L;
  for (std::size_t i = 0; i < p.size(); ++i)
    L += p.mass[i] * cross(p.position(i), p.velocity(i)) +
         (0.4 * p.mass[i] * p.radius[i] * p.radius[i]) * p.omega(i);
  return L;
}
}  // namespace

TEST(StiffLubrication, CachedCoefficientsEqualTheKernel)
{
  for (int variant = 0; variant < 6; ++variant)
  {
    // G_f on/off; the paper's tangential form and the two spheres' (equal and unequal radii),
    // with and without G_f^2 on the tangential term.
    Lubrication l;
    l.eta_f = 0.3;
    l.gap_min = d / 10;
    l.gap_max = d;
    l.use_G_f = variant != 1;
    l.tangential_form = variant >= 2 ? TangentialLubricationForm::sphere_sphere
                                     : TangentialLubricationForm::sphere_wall;
    l.tangential_G_f = variant == 3 || variant == 5;
    const double Ri = 1.2e-3, Rj = variant >= 4 ? 0.8e-3 : 1.2e-3, V = l.volume();
    const auto k = LubricationPairConstants::from(l, V, Ri, Rj);
    for (double gap : {-1e-5, 0.0, 0.1e-3, 0.25e-3, 0.7e-3, 2.4e-3})
    {
      const auto ref = lubrication_coefficients(l, V, Ri, Rj, gap);
      const auto c = lubrication_coefficients_cached(k, l.gap_min, gap, true, l.tangential_G_f);
      EXPECT_NEAR(c.normal, ref.normal, 1e-13 * ref.normal) << gap;
      EXPECT_NEAR(c.tangential, ref.tangential, 1e-13 * ref.tangential) << gap;
      EXPECT_EQ(lubrication_coefficients_cached(k, l.gap_min, gap, false, l.tangential_G_f).tangential, 0.0);
    }
  }
}

TEST(StiffLubrication, PairImpulseDecaysExactly)
{
  const LubricationCoefficients c{3.0, 2.0};
  const Vec3 n{0, 0, 1}, vt{0.3, -0.1, 0};
  const double vn = -0.5, inv_m_n = 10, inv_m_t = 25, dt = 0.07;
  const LubricationImpulse J = exact_lubrication_impulse(c, n, vn, vt, inv_m_n, inv_m_t, dt);
  const double vn_new = vn + inv_m_n * dot(J.normal, n);
  const Vec3 vt_new = vt + inv_m_t * J.tangential;
  EXPECT_NEAR(vn_new, vn * std::exp(-c.normal * dt * inv_m_n), 1e-15);
  EXPECT_NEAR(vt_new.x, vt.x * std::exp(-c.tangential * dt * inv_m_t), 1e-15);
  EXPECT_NEAR(vt_new.y, vt.y * std::exp(-c.tangential * dt * inv_m_t), 1e-15);
  // Small steps: the impulse tends to the explicit one, -dt c v.
  const auto small = exact_lubrication_impulse(c, n, vn, vt, inv_m_n, inv_m_t, 1e-9);
  EXPECT_NEAR(small.normal.z, -1e-9 * c.normal * vn, 1e-9 * 1e-9 * std::abs(c.normal * vn) * 50);
}

// The factors the sweep holds: J_n = A_n v_n + B_n dv_n. Weak pair (x -> 0): A -> -c dt and
// B -> c dt / 2 (the explicit force, half of the kick's); stiff pair (x -> inf): A -> -m (the
// relative velocity is gone), B -> 0; a pushed pair reaches its terminal velocity.
TEST(StiffLubrication, HeldFactorsHaveTheirLimits)
{
  const LubricationCoefficients c{3.0, 2.0};
  const double inv_m_n = 10, inv_m_t = 25;
  const auto weak = exact_lubrication_factors(c, inv_m_n, inv_m_t, 1e-9);
  // x = c dt inv_m = 3e-8 and 5e-8: the next terms are relative O(x).
  EXPECT_NEAR(weak.A_n, -3e-9, 1e-7 * 3e-9);
  EXPECT_NEAR(weak.B_n, 1.5e-9, 1e-7 * 1.5e-9);
  EXPECT_NEAR(weak.A_t, -2e-9, 1e-7 * 2e-9);
  EXPECT_NEAR(weak.B_t, 1e-9, 1e-7 * 1e-9);
  const auto stiff = exact_lubrication_factors(c, inv_m_n, inv_m_t, 100.0);
  EXPECT_NEAR(stiff.A_n, -0.1, 1e-15);
  EXPECT_NEAR(stiff.A_t, -0.04, 1e-15);
  // Terminal velocity: v_new = v + inv_m (A v + B dv) with dv = a dt -> a m / c.
  const double a = 2.0, dt = 100.0, v = 0.3 + a * dt;
  const double v_new = v + inv_m_n * (stiff.A_n * v + stiff.B_n * a * dt);
  EXPECT_NEAR(v_new, a / (c.normal * inv_m_n), 1e-12);
  const auto none = exact_lubrication_factors({0.0, 0.0}, inv_m_n, inv_m_t, 0.1);
  EXPECT_EQ(none.A_n, 0.0);
  EXPECT_EQ(none.B_t, 0.0);
}

TEST(StiffLubrication, StepEstimateFollowsTheScheme)
{
  const double eta = 50;
  Simulation exp_sim(stiff_settings(eta, LubricationIntegration::explicit_forces, 1e-7));
  exp_sim.particles().add({0, 0, 0}, R, rho_grain);
  Simulation ex_sim(stiff_settings(eta, LubricationIntegration::exact, 1e-7));
  ex_sim.particles().add({0, 0, 0}, R, rho_grain);
  const TimeStepEstimate a = exp_sim.time_step_estimate(), b = ex_sim.time_step_estimate();
  EXPECT_EQ(a.limited_by, "lubrication");
  EXPECT_NE(b.limited_by, "lubrication");
  EXPECT_GT(b.stable, 5 * a.stable);  // softened grains: the contact step is much longer
  EXPECT_NEAR(a.lubrication, t_lub(eta), 1e-9 * a.lubrication);
}

TEST(StiffLubrication, ExactDecayAtFiveRelaxationTimesPerStep_ExplicitBlowsUp)
{
  // Two grains inside gap_min (constant c_n, G_f = 1), separating slowly: the exact scheme
  // reproduces u(t) = u0 exp(-t / t_L) at a step of 5 t_L. With a spinning grain (tangential
  // lubrication and torques): energy never increases, momentum and angular momentum are
  // conserved. The explicit scheme at the same step blows up and the run stops.
  const double eta = 200, tl = t_lub(eta), dt = 5 * tl, u0 = 1e-6;
  const double gap0 = 0.5 * d / 10;
  auto make = [&](LubricationIntegration scheme, double spin) {
    SimulationSettings s = stiff_settings(eta, scheme, dt);
    s.allow_unstable_time_step = scheme == LubricationIntegration::explicit_forces;
    auto sim = std::make_unique<Simulation>(s);
    sim->particles().add({-R - gap0 / 2, 0, 0}, R, rho_grain, {-0.5 * u0, 0, 0}, {0, 0, spin});
    sim->particles().add({R + gap0 / 2, 0, 0}, R, rho_grain, {0.5 * u0, 0, 0});
    return sim;
  };
  auto exact = make(LubricationIntegration::exact, 0);
  exact->initialise();
  ASSERT_LE(dt, exact->time_step_estimate().stable);  // the exact scheme accepts this step
  for (int k = 1; k <= 6; ++k)
  {
    exact->step();
    const auto& p = exact->particles();
    EXPECT_NEAR(p.vx[1] - p.vx[0], u0 * std::exp(-k * dt / tl), 1e-12 * u0) << k;
  }

  auto spinning = make(LubricationIntegration::exact, 30);
  spinning->initialise();
  const Vec3 P0 = spinning->particles().momentum(), L0 = angular_momentum(*spinning);
  const double ke0 = spinning->particles().kinetic_energy();
  double ke = ke0;
  for (int k = 1; k <= 20; ++k)
  {
    spinning->step();
    const auto& p = spinning->particles();
    const double ke_new = p.kinetic_energy();
    EXPECT_LE(ke_new, ke * (1 + 1e-14)) << k;
    ke = ke_new;
    EXPECT_NEAR(norm(p.momentum() - P0), 0, 1e-15 * m_grain()) << k;
    EXPECT_NEAR(norm(angular_momentum(*spinning) - L0), 0, 1e-12 * norm(L0)) << k;
  }
  EXPECT_LT(ke, 0.7 * ke0);  // the relative spin is damped (a common rolling motion remains)

  auto explicit_sim = make(LubricationIntegration::explicit_forces, 0);
  EXPECT_THROW(
      {
        try
        {
          explicit_sim->run(5000);
        }
        catch (const std::runtime_error& e)
        {
          EXPECT_NE(std::string(e.what()).find("explicit lubrication is unstable"),
                    std::string::npos)
              << e.what();
          throw;
        }
      },
      std::runtime_error);
}

TEST(StiffLubrication, OverdampedGrainReachesItsTerminalVelocityAtAStiffStep)
{
  // A grain under gravity on a glued grain, inside gap_min (constant c_n): the exact scheme gives
  // the overdamped terminal velocity m g / c_n from the first steps on, at dt = 5 t_L.
  const double eta = 200, g = 9.81;
  const double c_n = 6 * pi * eta * 0.25 * R * R / (d / 10);
  const double dt = 5 * 0.5 * m_grain() / c_n;  // 10 m / c_n: x = c dt / m = 10
  SimulationSettings s = stiff_settings(eta, LubricationIntegration::exact, dt);
  s.gravity = {0, 0, -g};
  Simulation sim(s);
  sim.particles().add({0, 0, 0}, R, rho_grain);
  sim.particles().add({0, 0, 2 * R + 0.5 * d / 10}, R, rho_grain);
  sim.add_rigid_group({0}, RigidGroup{});
  for (int k = 0; k < 4; ++k)
    sim.step();
  const double z0 = sim.particles().z[1];
  sim.step();  // the drift velocity (after the sweep) is the terminal one
  const double terminal = -m_grain() * g / c_n;
  EXPECT_NEAR((sim.particles().z[1] - z0) / dt, terminal, 1e-4 * std::abs(terminal));
  EXPECT_NEAR(sim.rigid_group(0).lubrication_force.z, -m_grain() * g, 1e-3 * m_grain() * g);
}

TEST(StiffLubrication, ExactApproachFollowsTheOde)
{
  // The viscous approach of tests/dem/test_lubrication.cc with the exact scheme, at the usual
  // step: m_eff du/dgap = 6 pi eta R_eff^2 / gap (G_f = 1, gap > gap_min).
  const double eta = 0.05, u0 = 0.2, gap0 = 0.99 * d;
  SimulationSettings s = two_sphere_settings(1.0, 2e-7);
  s.lubrication.eta_f = eta;
  s.lubrication.gap_min = d / 10;
  s.lubrication.gap_max = d;
  s.lubrication.use_G_f = false;
  s.lubrication.integration = LubricationIntegration::exact;
  Simulation sim(s);
  sim.particles().add({-R - gap0 / 2, 0, 0}, R, rho_grain, {0.5 * u0, 0, 0});
  sim.particles().add({R + gap0 / 2, 0, 0}, R, rho_grain, {-0.5 * u0, 0, 0});
  const double A = 6 * pi * eta * 0.25 * R * R / (0.5 * m_grain());
  double ke = 1e300;
  for (const double target : {2e-3, 1e-3, 0.5e-3})
  {
    double gap = gap0;
    while (gap > target)
    {
      sim.step();
      gap = -overlap01(sim);
      const double ke_new = sim.particles().kinetic_energy();
      ASSERT_LE(ke_new, ke);
      ke = ke_new;
    }
    const double u = sim.particles().vx[0] - sim.particles().vx[1];
    EXPECT_NEAR(u, u0 - A * std::log(gap0 / gap), 1e-3 * u0) << target;
  }
}

TEST(StiffLubrication, ExplicitGrainSumCheckStopsWhereEveryPairPasses)
{
  // A grain inside a 3 x 3 x 3 cluster: 26 lubricated neighbours (gap_min to 0.8 d). At a step
  // where every pair has c dt / m_eff = 1 (the pair check passes, < 2), the centre grain's
  // summed damping rate times dt is ~10: the run stops at once, naming the summed rate. At a
  // twentieth of that step it runs.
  const double eta = 1.0, gap = d / 10;
  const double m = m_grain(), I = 0.4 * m * R * R;
  Lubrication l;
  l.eta_f = eta;
  l.gap_min = d / 10;
  l.gap_max = d;
  l.use_G_f = false;
  const LubricationCoefficients c = lubrication_coefficients(l, l.volume(), R, R, gap);
  const double a = R + 0.5 * gap;
  const double pair_rate =
      std::max(c.normal * 2 / m, c.tangential * (2 / m + 2 * a * a / I));  // what the pair check sees
  auto make = [&](double dt) {
    SimulationSettings s = stiff_settings(eta, LubricationIntegration::explicit_forces, dt);
    s.allow_unstable_time_step = true;
    auto sim = std::make_unique<Simulation>(s);
    for (int i = -1; i <= 1; ++i)
      for (int j = -1; j <= 1; ++j)
        for (int k = -1; k <= 1; ++k)
          sim->particles().add((d + gap) * Vec3{double(i), double(j), double(k)}, R, rho_grain);
    return sim;
  };
  auto big = make(1.0 / pair_rate);
  EXPECT_THROW(
      {
        try
        {
          big->run(10);
        }
        catch (const std::runtime_error& e)
        {
          const std::string what = e.what();
          EXPECT_NE(what.find("summed damping rate"), std::string::npos) << what;
          EXPECT_NE(what.find("at step 1,"), std::string::npos) << what;
          EXPECT_NE(what.find("particle 13,"), std::string::npos) << what;  // the centre grain
          throw;
        }
      },
      std::runtime_error);
  auto small = make(0.05 / pair_rate);
  EXPECT_NO_THROW(small->run(200));
}
