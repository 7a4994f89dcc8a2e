// Stable time step, blow-up detection, drag in the step loop, parameters (tests/dem).

#include "coupling/common/material.h"
#include "dem/contact/restitution.h"
#include "dem/dem_parameters.h"
#include "helpers.h"

#include <gtest/gtest.h>

using namespace viscol;
using namespace viscol::dem;
using namespace viscol::dem::test;

TEST(TimeStep, EstimateAndRefusal)
{
  ContactModel c{29e9, 0.2, 0.1, 1.0, false};
  Lubrication dry;
  const TimeStepEstimate t = estimate_time_step(c, dry, 1e-3, 2650, 0.5, 0.2);
  // Rayleigh time of a 2 mm grain: pi R sqrt(rho/G) / (0.1631 nu + 0.8766), G = E/(2(1+nu)).
  EXPECT_NEAR(t.rayleigh, pi * 1e-3 * std::sqrt(2650 / (29e9 / 2.4)) / (0.1631 * 0.2 + 0.8766),
              1e-15);
  EXPECT_GE(t.stable, 2e-7);  // the benchmark's step is accepted
  Lubrication wet;
  wet.eta_f = 1000;
  wet.gap_min = 2.5e-4;
  wet.gap_max = 2.5e-3;
  const TimeStepEstimate tw = estimate_time_step(c, wet, 1e-3, 2650, 0.5, 0.2);
  EXPECT_EQ(tw.limited_by, "lubrication");
  const double m_eff = 0.5 * 2650 * 4.0 / 3.0 * pi * 1e-9;
  EXPECT_NEAR(tw.lubrication, m_eff / (6 * pi * 1000 * 0.25e-6 / 2.5e-4), 1e-18);

  SimulationSettings s = two_sphere_settings(1.0, 1e-6);
  Simulation sim(s);
  sim.particles().add({0, 0, 0}, 1e-3, rho_grain);
  EXPECT_THROW(sim.initialise(), InputError);
}

TEST(TimeStep, AutomaticLubricationIsExactWhereExplicitForcesWouldBeStiff)
{
  // dem/lubrication_integration = auto: exact when t_L < 30 contact-limited steps, else
  // explicit; either way t_L does not limit the step.
  ContactModel c{29e9, 0.2, 0.1, 1.0, false};
  Lubrication wet;
  wet.gap_min = 2.5e-4;
  wet.gap_max = 2.5e-3;
  wet.integration = LubricationIntegration::automatic;
  Lubrication dry = wet;  // eta_f = 0
  const TimeStepEstimate td = estimate_time_step(c, dry, 1e-3, 2650, 0.5, 0.2);
  EXPECT_EQ(td.integration, LubricationIntegration::explicit_forces);  // dry: nothing to choose
  // The viscosity at which t_L is 30 contact steps: t_L = m_eff gap_min / (6 pi eta R_eff^2).
  const double m_eff = 0.5 * 2650 * 4.0 / 3.0 * pi * 1e-9, R_eff = 0.5e-3;
  const double eta_switch = m_eff * wet.gap_min / (6 * pi * R_eff * R_eff * auto_exact_steps * td.stable);
  for (const double f : {0.5, 0.99, 1.01, 100.0, 1e4})
  {
    wet.eta_f = f * eta_switch;
    const TimeStepEstimate t = estimate_time_step(c, wet, 1e-3, 2650, 0.5, 0.2);
    EXPECT_EQ(t.integration, f > 1 ? LubricationIntegration::exact
                                   : LubricationIntegration::explicit_forces) << f;
    EXPECT_NE(t.limited_by, "lubrication") << f;
    EXPECT_DOUBLE_EQ(t.stable, td.stable) << f;
    // Given explicitly, the same viscosities limit the step where t_L is below the contact's
    // (unit-safety) limit, 6 x eta_switch at safety 0.2.
    Lubrication expl = wet;
    expl.integration = LubricationIntegration::explicit_forces;
    const TimeStepEstimate te = estimate_time_step(c, expl, 1e-3, 2650, 0.5, 0.2);
    EXPECT_EQ(te.limited_by == "lubrication", f > 6) << f;
  }
  // The Simulation fixes the scheme at initialise() from the same estimate.
  for (const double f : {0.5, 2.0})
  {
    SimulationSettings s = two_sphere_settings(1.0, 1e-8);
    s.lubrication = wet;
    s.lubrication.eta_f = f * eta_switch;
    Simulation sim(s);
    sim.particles().add({0, 0, 0}, 1e-3, 2650);
    sim.particles().add({2.1e-3, 0, 0}, 1e-3, 2650);
    sim.initialise();
    EXPECT_EQ(sim.settings().lubrication.integration,
              f > 1 ? LubricationIntegration::exact : LubricationIntegration::explicit_forces);
    sim.run(10);
  }
  // At a tiny safety factor auto still never lets t_L limit the step: exact wherever t_L is
  // below the unit-safety contact limit.
  wet.eta_f = 3 * eta_switch * auto_exact_steps * 0.2;  // t_L = contact limit / 3
  const TimeStepEstimate tiny = estimate_time_step(c, wet, 1e-3, 2650, 0.5, 1e-3);
  EXPECT_EQ(tiny.integration, LubricationIntegration::exact);
  EXPECT_NE(tiny.limited_by, "lubrication");
}

TEST(BlowUp, OverlapStopsWithAMessage)
{
  SimulationSettings s = two_sphere_settings(1.0, 1e-8);
  s.max_overlap_fraction = 0.01;
  Simulation sim(s);
  sim.particles().add({0, 0, 0}, 1e-3, rho_grain, {5, 0, 0});
  sim.particles().add({2.001e-3, 0, 0}, 1e-3, rho_grain, {-5, 0, 0});
  try
  {
    sim.run(100000);
    FAIL() << "no blow-up detected";
  }
  catch (const std::runtime_error& e)
  {
    const std::string m = e.what();
    EXPECT_NE(m.find("blow-up at step"), std::string::npos) << m;
    EXPECT_NE(m.find("particle 0"), std::string::npos) << m;
  }
}

TEST(Drag, TerminalVelocityInTheStepLoop)
{
  // m dv/dt = m g - 3 pi d eta v: terminal speed m g / (3 pi d eta), reached after a few
  // m / (3 pi d eta).
  SimulationSettings s = two_sphere_settings(1.0, 4e-7);
  s.impact_speed = 0.01;
  s.gravity = {0, 0, -9.81};
  s.drag.enabled = true;
  s.drag.eta_f = 1.0;
  s.drag.u0 = {0.01, 0, 0};  // a uniform fluid stream along x
  Simulation sim(s);
  const double r = 1.25e-3, m = rho_grain * 4.0 / 3.0 * pi * r * r * r;
  sim.particles().add({0, 0, 0}, r, rho_grain);
  const double tau = m / (6 * pi * r * 1.0);
  sim.run(static_cast<long>(12 * tau / s.dt));
  EXPECT_NEAR(sim.particles().vz[0], -m * 9.81 / (6 * pi * r * 1.0), 1e-4 * m * 9.81 / (6 * pi * r));
  EXPECT_NEAR(sim.particles().vx[0], 0.01, 1e-6);
}

TEST(Parameters, DeclareParseAndSettings)
{
  Parameters prm;
  Material::declare(prm);
  DemParameters::declare(prm);
  prm.set("material/restitution", "0.2");
  prm.set("material/eta_f", "0.001");
  prm.check();
  const SimulationSettings s = make_settings(Material::parse(prm), DemParameters::parse(prm));
  EXPECT_NEAR(s.contact.alpha, alpha_from_restitution(0.2, false), 1e-12);
  EXPECT_NEAR(s.lubrication.gap_max, 1e-3, 1e-15);  // one mean diameter of the FAM default
  EXPECT_TRUE(s.lubrication.active());
  prm.set("dem/damping_from", "alpha");
  prm.set("dem/alpha", "0.9");
  EXPECT_EQ(make_settings(Material::parse(prm), DemParameters::parse(prm)).contact.alpha, 0.9);
  prm.set("dem/gap_max", "0.05");
  EXPECT_THROW(prm.check(), InputError);
}
