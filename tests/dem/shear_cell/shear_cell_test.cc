// A tiny shear cell (a couple of hundred grains) run end to end: finite steady mu_eff in a
// plausible band, the servo holds sigma, tau = tau_c + tau_v, lubrication adds a viscous part;
// the start-up ramp of the wall (WallRamp, shear_cell/ramp_strain).

#include "dem/contact/drag.h"
#include "dem/scenes/shear_cell.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace viscol;
using namespace viscol::dem;

namespace
{
Material paper_material()
{
  Material m;
  m.d_min = 2e-3;
  m.d_max = 3e-3;
  m.mu_p = 0.1;
  m.restitution = 0.2;
  m.eta_f = 0;
  return m;
}

ShearCellSettings tiny(double I_c, double I_v)
{
  ShearCellSettings s;
  s.n_particles = 250;
  s.lateral_size = 6;
  s.inertial_number = I_c;
  s.viscous_number = I_v;
  s.strain_budget = 3;
  s.min_steady_strain = 1;
  s.tolerance_mu = 0.02;
  s.tolerance_phi = 0.005;
  s.check_strain = 0.5;
  s.bulk_exclusion = 1.5;  // a gap of about 6 diameters: keep a bulk slab of 3
  return s;
}
}  // namespace

TEST(ShearCell, TinyDryCellIsSteadyAndServoHolds)
{
  const ShearCellResult r = run_shear_cell(tiny(0.1, 0), paper_material());
  EXPECT_TRUE(std::isfinite(r.mu_eff.value));
  EXPECT_GT(r.mu_eff.value, 0.2);
  EXPECT_LT(r.mu_eff.value, 0.55);
  EXPECT_GT(r.phi_s.value, 0.5);
  EXPECT_LT(r.phi_s.value, 0.66);
  EXPECT_NEAR(r.sigma_servo.value, 100, 2.0);  // servo wall: within 2 %
  EXPECT_NEAR(r.sigma_wall.value, 100, 5.0);   // mean of both walls
  EXPECT_NEAR(r.tau.value, r.tau_c.value + r.tau_v.value, 1e-9 * std::abs(r.tau.value));
  EXPECT_EQ(r.tau_v.value, 0.0);
  EXPECT_GT(r.Z_c.value, 1.0);
  EXPECT_GT(r.phi_NR.value, 0.3);
  EXPECT_GT(r.T_g.value, 0.0);
  EXPECT_GT(r.I_c.value, 0.03);
  EXPECT_LT(r.I_c.value, 0.3);
  EXPECT_GT(r.n_steady_samples, 20u);
  EXPECT_LT(r.initial_max_overlap, 0.0);  // the generated packing has no overlap at all
  // The dry pre-compaction presses the built packing (0.35) close to random close packing
  // before the shear starts.
  EXPECT_GT(r.initial_solid_fraction, 0.5);  // gap-wide, wall layers included: below the bulk
  EXPECT_LT(r.initial_solid_fraction, 0.66);
  EXPECT_GT(r.precompaction_steps, 0);
  const auto j = r.to_json();
  EXPECT_TRUE(j["measured"]["St"]["value"].is_null());  // dry: St infinite
}

TEST(ShearCell, WithoutPrecompactionTheCellStartsFromTheGeneratedPacking)
{
  // The packing generator's own target (0.35 by default) is what the cell starts from when the
  // pre-compaction is off; no overlap. A short run: only the start is checked.
  ShearCellSettings s = tiny(0.1, 0);
  s.precompact = false;
  s.strain_budget = 0.06;
  s.min_steady_strain = 0.05;
  s.sample_strain = 0.0025;
  s.check_strain = 0.05;
  const ShearCellResult r = run_shear_cell(s, paper_material());
  EXPECT_EQ(r.precompaction_steps, 0);
  EXPECT_LT(r.initial_max_overlap, 0.0);
  EXPECT_NEAR(r.initial_solid_fraction, 0.35, 0.02);
}

TEST(ShearCell, LubricatedCellSplitsTheWallStress)
{
  // Not run to steady state (strain 1): the split and the controls are what is checked.
  ShearCellSettings s = tiny(0.2, 0.05);
  s.lateral_size = 8;  // the periodic box must hold 3 lubrication cut-offs (d_max + gap_max)
  s.n_particles = 500;
  s.strain_budget = 1;
  s.min_steady_strain = 0.5;
  s.lubrication_scheme.far_geometry_accuracy = 0.01;  // the dem/ parameter's default (struct: 0)
  const ShearCellResult r = run_shear_cell(s, paper_material());
  EXPECT_GT(r.eta_f, 0);
  EXPECT_GT(r.tau_v.value, 0);
  EXPECT_NEAR(r.tau.value, r.tau_c.value + r.tau_v.value, 1e-9 * std::abs(r.tau.value));
  EXPECT_NEAR(r.eta_f, 0.05 * 100 / (0.2 / (2.5e-3 / std::sqrt(100 / 2650.0))), 1e-9);
  EXPECT_GT(r.I_v.value, 0.01);
  EXPECT_LT(r.I_v.value, 0.2);
  EXPECT_TRUE(std::isfinite(r.St.value));
  EXPECT_NEAR(r.St.value, r.I_c.value * r.I_c.value / r.I_v.value, 1e-9 * r.St.value);
  // The far pairs' geometry is held (docs/dem.md; 25 steps here at the end), at most its cap 50.
  EXPECT_GT(r.far_geometry_interval, 1);
  EXPECT_LE(r.far_geometry_interval, 50);
  EXPECT_EQ(r.to_json()["model"]["far_geometry_interval"], r.far_geometry_interval);
}

TEST(ShearCell, RejectsTooSoftGrains)
{
  ShearCellSettings s = tiny(0.1, 0);
  s.stiffness_number = 1e3;
  EXPECT_THROW(run_shear_cell(s, paper_material()), InputError);
}

TEST(WallRamp, RisesSmoothlyFromRestAndTravelsRampStrainTimesTheGap)
{
  const double U_w = 3, h0 = 0.04, ramp_strain = 4;
  const WallRamp ramp(U_w, ramp_strain, h0);
  EXPECT_DOUBLE_EQ(ramp.duration, 2 * ramp_strain * h0 / U_w);
  EXPECT_EQ(ramp.speed(0), 0.0);
  EXPECT_NEAR(ramp.speed(0.5 * ramp.duration), 0.5 * U_w, 1e-12);
  EXPECT_EQ(ramp.speed(ramp.duration), U_w);
  EXPECT_EQ(ramp.speed(2 * ramp.duration), U_w);
  EXPECT_TRUE(ramp.active(0.99 * ramp.duration));
  EXPECT_FALSE(ramp.active(ramp.duration));
  // The wall's travel over the ramp (midpoint rule) is ramp_strain h0; the speed never falls.
  const int n = 100000;
  const double dt = ramp.duration / n;
  double travel = 0, previous = 0;
  for (int k = 0; k < n; ++k)
  {
    const double u = ramp.speed((k + 0.5) * dt);
    EXPECT_GE(u, previous);
    previous = u;
    travel += u * dt;
  }
  EXPECT_NEAR(travel, ramp_strain * h0, 1e-9 * ramp_strain * h0);
  // No ramp: full speed from the start.
  const WallRamp none(U_w, 0, h0);
  EXPECT_EQ(none.duration, 0.0);
  EXPECT_FALSE(none.active(0));
  EXPECT_EQ(none.speed(0), U_w);
}

TEST(WallRamp, SettingsRefuseARampWithoutRoomForTheSteadyWindowOrWithADryPreShear)
{
  ShearCellSettings s = tiny(0.1, 0);  // strain budget 3, min_steady_strain 1
  s.ramp_strain = 1.5;
  EXPECT_NO_THROW(s.validate());
  s.ramp_strain = 2.5;
  EXPECT_THROW(s.validate(), InputError);
  s.ramp_strain = 1;
  s.precompact_shear_strain = 0.5;
  EXPECT_THROW(s.validate(), InputError);
}

// The drag's fluid profile (paper section 4.2): U at the moving wall's plane, 0 at the servo
// wall's, linear between; the cell resets it to the current gap and wall speed every step.
TEST(StokesDrag, ShearProfileSpansTheGap)
{
  StokesDrag d;
  d.eta_f = 1;
  d.enabled = true;
  set_shear_profile(d, 0.3, 0.02);
  EXPECT_NEAR(d.fluid_velocity({0, 0.1, 0.2}).z, 0.3, 1e-15);
  EXPECT_NEAR(d.fluid_velocity({0.01, 0, 0}).z, 0.15, 1e-15);
  EXPECT_NEAR(d.fluid_velocity({0.02, 0, 0}).z, 0.0, 1e-15);
  EXPECT_EQ(d.fluid_velocity({0.01, 0, 0}).x, 0.0);
  // A grain moving with the fluid feels no drag; one at rest at the moving wall is dragged along.
  EXPECT_NEAR(norm(stokes_drag(d, 1e-3, {0.01, 0, 0}, {0, 0, 0.15})), 0.0, 1e-18);
  EXPECT_NEAR(stokes_drag(d, 1e-3, {0, 0, 0}, {0, 0, 0}).z, 6 * M_PI * 1e-3 * 0.3, 1e-15);
}

// Drag on (paper Fig. 13c): a lubricated cell (not run to steady state) runs with it, and the
// drag changes what it measures.
TEST(ShearCell, DragFollowsTheGapAndChangesTheLubricatedCell)
{
  ShearCellSettings s = tiny(0.2, 0.05);
  s.lateral_size = 8;  // the periodic box must hold 3 lubrication cut-offs (d_max + gap_max)
  s.n_particles = 500;
  s.strain_budget = 1;
  s.min_steady_strain = 0.5;
  const ShearCellResult off = run_shear_cell(s, paper_material());
  s.drag = true;
  const ShearCellResult on = run_shear_cell(s, paper_material());
  EXPECT_TRUE(std::isfinite(on.mu_eff.value));
  EXPECT_GT(on.mu_eff.value, 0.2);
  EXPECT_NE(on.mu_eff.value, off.mu_eff.value);
}

// shear_cell/ramp_coefficient: the ramp by rule, max(ramp_strain, c I_c^1.5 h/d), with h the
// expected gap N <V>/(0.6 L^2) + d (one setting for a sweep over I_c); refused with no room left
// for the steady window.
TEST(WallRamp, RampCoefficientSetsTheRampByTheRule)
{
  const Material m = paper_material();
  ShearCellSettings s;
  s.n_particles = 2500;
  s.lateral_size = 12;
  s.inertial_number = 1;
  s.strain_budget = 30;
  s.min_steady_strain = 2;
  EXPECT_EQ(s.ramp_strain_for(m), 0.0);
  s.ramp_coefficient = 0.6;
  // <d^3> = (3^4 - 2^4)/4 mm^3 = 16.25 mm^3; h/d = 2500 pi/6 16.25 / (0.6 144 2.5^3) + 1.
  const double h_over_d = 2500 * M_PI / 6 * 16.25 / (0.6 * 144 * 15.625) + 1;
  EXPECT_NEAR(s.ramp_strain_for(m), 0.6 * h_over_d, 1e-12);
  s.inertial_number = 0.25;
  EXPECT_NEAR(s.ramp_strain_for(m), 0.6 * 0.125 * h_over_d, 1e-12);
  s.ramp_strain = 5;  // the larger of the two runs
  EXPECT_EQ(s.ramp_strain_for(m), 5.0);
  // Dimensional control: I_c from U_w over the expected gap.
  s.ramp_strain = 0;
  s.control = ShearCellSettings::Control::dimensional;
  const double v = std::sqrt(s.sigma / m.rho_p);
  s.wall_velocity = 0.25 * h_over_d * v;  // I_c 0.25
  EXPECT_NEAR(s.ramp_strain_for(m), 0.6 * 0.125 * h_over_d, 1e-12);
  EXPECT_NO_THROW(s.validate_box(m, false));
  s.strain_budget = 2.5;  // ramp 1.3 + 2 > 2.5
  EXPECT_THROW(s.validate_box(m, false), InputError);
  s.strain_budget = 30;
  s.precompact_shear_strain = 0.5;
  EXPECT_THROW(s.validate(), InputError);
}

// At I_c 1 a dense start at full speed dilates so fast that the bed's centre of mass is thrown
// off the moving wall (docs/shear_cell.md "Start-up ramp"): a 400-grain cell 16 d tall lifts off
// it (its normal stress ~0) and stays a loose gas for the whole run. Ramped over 4 strains, the
// bed dilates with the rising shear rate, keeps both walls loaded and stays dense; the steady
// window starts after the ramp.
TEST(ShearCell, RampedStartKeepsAnIc1BedDenseAndOnTheMovingWall)
{
  ShearCellSettings s;
  s.n_particles = 400;
  s.lateral_size = 5;
  s.stiffness_number = s.min_stiffness_number = 1e3;
  s.inertial_number = 1;
  s.bulk_exclusion = 2;
  s.strain_budget = 7;
  s.min_steady_strain = 1;
  s.check_strain = 0.5;
  const auto bottom_wall_stress = [](const ShearCellResult& r) {
    return 2 * r.sigma_wall.value - r.sigma_servo.value;  // sigma_wall: mean of both walls
  };
  const ShearCellResult full = run_shear_cell(s, paper_material());
  EXPECT_EQ(full.ramp_end_strain, 0.0);
  EXPECT_LT(bottom_wall_stress(full), 15);  // Pa of 100: lifted off the moving wall
  EXPECT_LT(full.phi_s.value, 0.46);

  s.ramp_strain = 4;
  const ShearCellResult ramped = run_shear_cell(s, paper_material());
  EXPECT_GT(bottom_wall_stress(ramped), 30);
  EXPECT_LT(std::abs(ramped.wall_disagreement), 0.6);
  EXPECT_GT(ramped.phi_s.value, 0.47);
  EXPECT_GT(ramped.I_c.value, 0.7);
  // The wall travels 4 h0; the strain counted over the growing gap is a little less.
  EXPECT_GT(ramped.ramp_end_strain, 3.0);
  EXPECT_LE(ramped.ramp_end_strain, 4.0);
  EXPECT_GE(ramped.steady_start_strain, ramped.ramp_end_strain);
  EXPECT_EQ(ramped.to_json()["run"]["ramp_end_strain"], ramped.ramp_end_strain);
}
