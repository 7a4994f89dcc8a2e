// Exact rest of a pile held by friction, slumping of a steep pile, mass conservation, stress tests
// (time step at and beyond the stability limit, thin films, dry regions, impossible settings).
#include "continuum/depth_averaged/solver.h"
#include "coupling/common/parameters.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using namespace viscol;
using namespace viscol::depth_averaged;

namespace
{
constexpr double pi = 3.141592653589793238462643383279502884;

FrictionModel coulomb(double angle_deg)
{
  FrictionModel f;
  f.mode = Friction::coulomb;
  rheology::PaperParameters pp;
  pp.mu_1c = std::tan(angle_deg * pi / 180);
  f.law = rheology::RheologyLaw(rheology::MuLaw::coulomb, pp);
  return f;
}

/// Cell average of a symmetric triangular pile of height H and surface gradient s, centred at c.
std::function<double(double, double)> pile(double c, double H, double s)
{
  return [=](double a, double b) {
    constexpr int m = 64;  // the apex and toes are the only kinks: midpoint sub-sampling
    double sum = 0;
    for (int i = 0; i < m; ++i)
    {
      const double x = a + (b - a) * (i + 0.5) / m;
      sum += std::max(0.0, H - s * std::abs(x - c));
    }
    return sum / m;
  };
}

std::function<double(double, double)> column(double L, double H)
{
  return [=](double a, double b) { return H * std::max(0.0, std::min(b, L) - a) / (b - a); };
}

void expect_sane(const Solver& s)
{
  for (int k = 0; k < s.n_cells(); ++k)
  {
    ASSERT_TRUE(std::isfinite(s.h()[k]) && std::isfinite(s.q()[k])) << "cell " << k;
    ASSERT_GE(s.h()[k], 0.0) << "cell " << k;
  }
}
}  // namespace

TEST(Rest, PileBelowFrictionAngleStaysExactlyAtRest)
{
  // On a 10-degree slope with a 30-degree Coulomb friction, the pile's driving force per unit
  // area G h (tan(theta) - dh/dx) stays below tan(30 deg) G h on both flanks (|dh/dx| = 0.3).
  for (const auto& [slope_deg, friction] :
       {std::pair{10.0, coulomb(30)}, std::pair{0.0, FrictionModel{}}})
  {
    ShallowProblem p;
    p.x_min = 0;
    p.x_max = 1;
    p.n_cells = 400;
    p.slope_rad = slope_deg * pi / 180;
    p.friction = friction;
    // The paper law (mu_static = 0.265) holds a pile with gradient 0.2 on a flat bed.
    const double grad = slope_deg > 0 ? 0.3 : 0.2;
    p.initial_depth = pile(0.5, 0.05, grad);
    Solver s(p, SchemeSettings{});
    const std::vector<double> h0 = s.h();
    s.advance_to(2.0);
    EXPECT_GT(s.n_steps(), 1000);
    double max_dh = 0, max_q = 0;
    for (int k = 0; k < s.n_cells(); ++k)
    {
      max_dh = std::max(max_dh, std::abs(s.h()[k] - h0[k]));
      max_q = std::max(max_q, std::abs(s.q()[k]));
    }
    EXPECT_EQ(max_dh, 0.0) << "slope " << slope_deg;
    EXPECT_EQ(max_q, 0.0) << "slope " << slope_deg;
  }
}

TEST(Rest, SteepColumnSlumpsAndStopsExactly)
{
  // Coulomb friction of 20 deg: a square column slumps, stops in finite time with u = 0 exactly,
  // and the deposit surface is no steeper than the friction angle (a depth-averaged deposit).
  ShallowProblem p;
  p.x_min = 0;
  p.x_max = 0.4;
  p.n_cells = 400;
  p.friction = coulomb(20);
  p.initial_depth = column(0.04, 0.04);
  Solver s(p, SchemeSettings{});
  const double m0 = s.mass();
  double t_stop = -1;
  while (s.time() < 3.0)
  {
    s.step();
    if (s.max_velocity(0) == 0)
    {
      t_stop = s.time();
      break;
    }
  }
  ASSERT_GT(t_stop, 0) << "the slump did not stop exactly";
  EXPECT_NEAR(s.mass(), m0, 1e-13 * m0);
  expect_sane(s);
  double max_grad = 0;
  for (int k = 0; k + 1 < s.n_cells(); ++k)
    if (s.h()[k] > 1e-3 && s.h()[k + 1] > 1e-3)
      max_grad = std::max(max_grad, std::abs(s.h()[k + 1] - s.h()[k]) / (s.x()[k + 1] - s.x()[k]));
  std::cout << "Coulomb 20 deg slump: stopped at t = " << t_stop << " s, steepest surface "
            << std::atan(max_grad) * 180 / pi << " deg\n";
  // A cell stays at rest when its HLL face pressures (from the reconstructed face depths) are
  // within the friction, so the cell-to-cell gradient of the averages may exceed tan(20 deg) by
  // a little (20.17 deg next to the back wall, with friction applied once per step).
  EXPECT_LT(std::atan(max_grad) * 180 / pi, 20.5);
  // Once stopped it stays stopped, bit for bit.
  const std::vector<double> h_stop = s.h();
  for (int i = 0; i < 200; ++i)
    s.step();
  EXPECT_EQ(s.h(), h_stop);
  EXPECT_EQ(s.max_velocity(0), 0.0);
}

TEST(Stress, TimeStepAtAndBeyondTheStabilityLimit)
{
  for (const double cfl : {0.5, 0.45})
  {
    ShallowProblem p;
    p.x_max = 0.2;
    p.n_cells = 200;
    p.initial_depth = column(0.04, 0.04);
    SchemeSettings sch;
    sch.cfl = cfl;
    sch.max_dt = 1e3;  // a requested step far beyond the stability limit: the CFL step holds it
    Solver s(p, sch);
    const double m0 = s.mass();
    s.advance_to(0.5);
    expect_sane(s);
    EXPECT_NEAR(s.mass(), m0, 1e-13 * m0);
  }
  ShallowProblem p;
  p.initial_depth = column(0.04, 0.04);
  SchemeSettings sch;
  sch.cfl = 0.9;
  EXPECT_THROW(Solver(p, sch), InputError);
  sch.cfl = 0.45;
  sch.max_dt = 0;
  EXPECT_THROW(Solver(p, sch), InputError);
}

TEST(Stress, ThinFilmsAndDryRegionsOnSlopes)
{
  // A column on a 20-degree slope over a film of 1e-9 m, friction above (25 deg, stops) and below
  // (15 deg, keeps accelerating out of the channel) the slope angle, paper law, frictionless.
  for (const double friction_deg : {25.0, 15.0, -1.0, 0.0})
  {
    ShallowProblem p;
    p.x_max = 0.5;
    p.n_cells = 250;
    p.slope_rad = 20 * pi / 180;
    p.right = Boundary::outflow;
    if (friction_deg > 0)
      p.friction = coulomb(friction_deg);
    else if (friction_deg == 0)
      p.friction.mode = Friction::none;
    const auto col = column(0.05, 0.05);
    p.initial_depth = [col](double a, double b) { return col(a, b) + 1e-9; };
    Solver s(p, SchemeSettings{});
    const double m0 = s.mass();
    s.advance_to(friction_deg == 25.0 ? 3.0 : 1.0);
    expect_sane(s);
    EXPECT_NEAR(s.mass() + s.mass_out(), m0, 1e-12 * m0) << friction_deg;
    std::cout << "20-deg slope, friction " << friction_deg << " deg: max |u| " << s.max_velocity(0)
              << " m/s at t = " << s.time() << " s, " << s.n_steps() << " steps\n";
    if (friction_deg == 25.0)
    {
      EXPECT_EQ(s.max_velocity(0), 0.0);
    }
    if (friction_deg == 15.0)
    {
      EXPECT_GT(s.mass_out(), 0.5 * m0);
    }
  }
  ShallowProblem p;
  p.initial_depth = [](double, double) { return -1.0; };
  EXPECT_THROW(Solver(p, SchemeSettings{}), InputError);
  p.initial_depth = column(0.04, 0.04);
  p.slope_rad = pi / 2;
  EXPECT_THROW(Solver(p, SchemeSettings{}), InputError);
  p.slope_rad = 0;
  p.n_cells = 1;
  EXPECT_THROW(Solver(p, SchemeSettings{}), InputError);
  p.n_cells = 100;
  p.mesh_file = "/nonexistent/mesh.msh";
  EXPECT_THROW(Solver(p, SchemeSettings{}), InputError);
}

TEST(Adaptive, FollowsTheFrontAndConservesMass)
{
  // Paper law collapse: uniform 800 cells against 200 coarse cells with 2 refinement levels
  // near the front and steep gradients (the same finest width).
  ShallowProblem p;
  p.x_max = 0.2;
  p.initial_depth = column(0.04, 0.04);
  p.n_cells = 800;
  Solver uniform(p, SchemeSettings{});
  p.n_cells = 200;
  SchemeSettings sch;
  sch.adaptive = true;
  sch.max_refinement = 2;
  Solver amr(p, sch);
  const double m0 = amr.mass();
  EXPECT_NEAR(m0, uniform.mass(), 1e-15);
  uniform.advance_to(0.3);
  amr.advance_to(0.3);
  expect_sane(amr);
  EXPECT_NEAR(amr.mass(), m0, 1e-12 * m0);
  const double thr = 1e-3;
  const double xf_u = front_position(uniform.profile(), thr), xf_a = front_position(amr.profile(), thr);
  std::cout << "front at 0.3 s: uniform 800 cells " << xf_u << " m, adaptive " << xf_a << " m with "
            << amr.n_cells() << " cells\n";
  EXPECT_NEAR(xf_a, xf_u, 0.01 * xf_u);
  EXPECT_LT(amr.n_cells(), 600);
}
