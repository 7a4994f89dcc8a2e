// Analytic checks of the depth-averaged solver: Ritter dam break (frictionless) with its observed
// L1 convergence rate, and the Coulomb dam break on a slope of Mangeney et al. (2000).
#include "continuum/depth_averaged/solver.h"
#include "continuum/depth_averaged/study.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using namespace viscol;
using namespace viscol::depth_averaged;

namespace
{
constexpr double g = 9.81;
constexpr double pi = 3.141592653589793238462643383279502884;

// Exact solution of the dam break on a slope theta with Coulomb friction tan(delta), reservoir of
// depth h0 in x < 0 at t = 0 (Mangeney et al. 2000; delta = theta = 0 is Ritter's solution).
struct DamBreak
{
  double h0 = 1, theta = 0, tan_delta = 0;
  double Gc() const { return g * std::cos(theta); }
  double c0() const { return std::sqrt(Gc() * h0); }
  double m0() const { return Gc() * (std::tan(theta) - tan_delta); }
  double front(double t) const { return 2 * c0() * t + 0.5 * m0() * t * t; }
  double h(double x, double t) const
  {
    const double shift = 0.5 * m0() * t * t;
    if (x <= -c0() * t + shift)
      return h0;
    if (x >= front(t))
      return 0;
    const double s = 2 * c0() - x / t + 0.5 * m0() * t;
    return s * s / (9 * Gc());
  }
  /// x where h = thr on the front side.
  double x_at_depth(double thr, double t) const { return front(t) - 3 * t * std::sqrt(Gc() * thr); }
  /// Cell average by 8-point Gauss-Legendre on 4 sub-intervals (the kinks are resolved well enough).
  double mean(double a, double b, double t) const
  {
    static const double xg[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                                 0.8611363115940526};
    static const double wg[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                                 0.3478548451374538};
    double s = 0;
    const int m = 8;
    for (int j = 0; j < m; ++j)
    {
      const double lo = a + (b - a) * j / m, hi = a + (b - a) * (j + 1) / m;
      for (int i = 0; i < 4; ++i)
        s += 0.5 * wg[i] * h(0.5 * (lo + hi) + 0.5 * (hi - lo) * xg[i], t) * (hi - lo);
    }
    return s / (b - a);
  }
};

ShallowProblem dam_problem(const DamBreak& d, double x_min, double x_max, int n)
{
  ShallowProblem p;
  p.x_min = x_min;
  p.x_max = x_max;
  p.n_cells = n;
  p.gravity = g;
  p.slope_rad = d.theta;
  p.left = Boundary::outflow;
  p.right = Boundary::outflow;
  if (d.tan_delta > 0)
  {
    p.friction.mode = Friction::coulomb;
    rheology::PaperParameters pp;
    pp.mu_1c = d.tan_delta;
    p.friction.law = rheology::RheologyLaw(rheology::MuLaw::coulomb, pp);
  }
  else
    p.friction.mode = Friction::none;
  p.initial_depth = [h0 = d.h0](double a, double b) {
    if (b <= 0)
      return h0;
    if (a >= 0)
      return 0.0;
    return h0 * (0 - a) / (b - a);
  };
  return p;
}

double l1_error(const Solver& s, const DamBreak& d, double t)
{
  double e = 0;
  for (int k = 0; k < s.n_cells(); ++k)
  {
    const double a = s.x()[k] - 0.5 * s.dx()[k], b = a + s.dx()[k];
    e += std::abs(s.h()[k] - d.mean(a, b, t)) * s.dx()[k];
  }
  return e;
}

double numerical_front(const Solver& s, double thr) { return front_position(s.profile(), thr); }
}  // namespace

TEST(Ritter, L1ConvergenceRate)
{
  const DamBreak d;  // h0 = 1, frictionless, flat
  const double t = 0.1;
  for (const auto rec : {Reconstruction::first_order, Reconstruction::muscl})
  {
    SchemeSettings sch;
    sch.reconstruction = rec;
    std::vector<double> err;
    std::vector<int> cells = {100, 200, 400, 800, 1600};
    for (const int n : cells)
    {
      Solver s(dam_problem(d, -1, 1, n), sch);
      const double m0 = s.mass();
      s.advance_to(t);
      EXPECT_NEAR(s.mass() + s.mass_out(), m0, 1e-13 * m0);
      err.push_back(l1_error(s, d, t));
      for (const double h : s.h())
        ASSERT_GE(h, 0.0);
    }
    std::cout << (rec == Reconstruction::muscl ? "MUSCL" : "first order") << " Ritter L1(h):";
    for (std::size_t i = 0; i < err.size(); ++i)
      std::cout << " N=" << cells[i] << ": " << err[i]
                << (i ? " (rate " + std::to_string(std::log2(err[i - 1] / err[i])) + ")" : "");
    std::cout << "\n";
    const double rate = std::log2(err[err.size() - 2] / err.back());
    const double overall = std::log2(err.front() / err.back()) / (err.size() - 1);
    if (rec == Reconstruction::muscl)
    {
      EXPECT_GT(overall, 0.8);
      EXPECT_GT(rate, 0.8);
      EXPECT_LT(err.back(), 4e-4);  // MC limiter: 2.7e-4 at N = 1600
    }
    else
      EXPECT_GT(overall, 0.5);
  }
}

TEST(Mangeney, CoulombDamBreakOnSlopeFront)
{
  // theta = 30 deg, delta = 20 deg, h0 = 1 m, t = 0.5 s: the front travels 3.14 m.
  DamBreak d;
  d.theta = 30 * pi / 180;
  d.tan_delta = std::tan(20 * pi / 180);
  const double t = 0.5;
  // The front is where h = thr (the metrics' definition); the exact position of that depth is
  // x_f - 3 t sqrt(g cos(theta) thr). The thin tip (h ~ (x_f - x)^2) converges at first order.
  const double thr_coarse = 1e-2, thr_fine = 1e-3;
  SchemeSettings sch;
  std::vector<double> rel2, rel3, l1;
  for (const int n : {225, 450, 900, 1800, 3600})
  {
    Solver s(dam_problem(d, -4, 5, n), sch);
    const double m0 = s.mass();
    s.advance_to(t);
    EXPECT_NEAR(s.mass() + s.mass_out(), m0, 1e-13 * m0);
    rel2.push_back(std::abs(numerical_front(s, thr_coarse) - d.x_at_depth(thr_coarse, t)) / d.front(t));
    rel3.push_back(std::abs(numerical_front(s, thr_fine) - d.x_at_depth(thr_fine, t)) / d.front(t));
    l1.push_back(l1_error(s, d, t));
    std::cout << "Mangeney N=" << n << ": front error at h = 1e-2 h0: " << rel2.back()
              << ", at h = 1e-3 h0: " << rel3.back() << ", L1(h) = " << l1.back() << "\n";
  }
  EXPECT_LT(rel2.back(), 0.003);  // MC + one-sided front slopes: 0.13 % at N = 3600
  EXPECT_LT(rel3.back(), 0.008);  // 0.40 %
  for (std::size_t i = 1; i < rel3.size(); ++i)
  {
    EXPECT_LT(rel3[i], rel3[i - 1]);
    EXPECT_GT(std::log2(l1[i - 1] / l1[i]), 0.9);  // L1 rate of h
  }
}

TEST(Limiter, MonotonisedCentralSlopes)
{
  EXPECT_DOUBLE_EQ(mc_limiter(1.0, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(mc_limiter(1.0, 3.0), 2.0);    // 2 min(|a|, |b|) bounds the centred 2
  EXPECT_DOUBLE_EQ(mc_limiter(1.0, 1.5), 1.25);   // centred
  EXPECT_DOUBLE_EQ(mc_limiter(-1.0, -3.0), -2.0);
  EXPECT_EQ(mc_limiter(1.0, -1.0), 0.0);          // extremum: flat
  EXPECT_EQ(mc_limiter(0.0, 2.0), 0.0);
  EXPECT_DOUBLE_EQ(limited_slope(1.0, 3.0, Limiter::minmod), 1.0);
  EXPECT_DOUBLE_EQ(limited_slope(1.0, 3.0, Limiter::mc), 2.0);
}

TEST(Richardson, RecoversTheLimitAndOrderOfAPowerSequence)
{
  // v_i = 2 + 0.1 h_i^1.5 with h halving: exact limit 2, order 1.5.
  std::vector<double> v;
  for (int i = 0; i < 4; ++i)
    v.push_back(2 + 0.1 * std::pow(0.5, 1.5 * i));
  const Richardson r = richardson(v);
  EXPECT_TRUE(r.observed);
  EXPECT_NEAR(r.order, 1.5, 1e-12);
  EXPECT_NEAR(r.limit, 2.0, 1e-12);
  // Non-monotone differences: order 1 assumed.
  const Richardson f = richardson({1.0, 1.2, 1.1});
  EXPECT_FALSE(f.observed);
  EXPECT_NEAR(f.limit, 1.0, 1e-12);
}

TEST(CoulombColumn, StopsAtTheExactTimeWithTheExtrapolatedRunout)
{
  // The default scheme at 80 cells per H0 (the default column's resolution), a = 1, mu = 0.45:
  // the flow stops at 2/mu sqrt(H0/g) = 0.2244 s, and the runouts are those extrapolated from
  // meshes up to 1280 cells per H0 (docs/depth_averaged.md, convergence study): L - L0 = 0.08510 m
  // at h = 1e-2 H0 and 0.1018 m at 1e-3 H0.
  CoulombColumn c;
  c.aspect = 1;
  c.mu = 0.45;
  c.channel = c.L0() + 0.25;
  const int n = static_cast<int>(std::lround(c.channel / (c.H0 / 80)));
  const CoulombRun r = run_coulomb_column(c, n, SchemeSettings{});
  ASSERT_TRUE(r.stopped);
  const double ts = c.exact_stop_time();
  std::cout << "Coulomb column a = 1, mu = 0.45, " << n << " cells: stop " << r.stop_time
            << " s (exact " << ts << "), L - L0 = " << r.runout_1e2 - c.L0() << " m (1e-2 H0), "
            << r.runout_1e3 - c.L0() << " m (1e-3 H0)\n";
  EXPECT_NEAR(r.stop_time, ts, 0.02 * ts);
  EXPECT_NEAR(r.runout_1e2 - c.L0(), 0.08510, 0.01 * 0.08510);
  EXPECT_NEAR(r.runout_1e3 - c.L0(), 0.1018, 0.02 * 0.1018);
}
