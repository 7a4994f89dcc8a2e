// Steady flows of a periodic layer on an incline, no free-surface tracking:
// the Bagnold profile with its convergence rate, a layer below mu_s at rest, the cap's effect.
#include "continuum/mu_i_2d/two_phase_solver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <mpi.h>

using namespace viscol;
using namespace viscol::mu_i_2d;

namespace
{
// The test case (dimensionless): alpha = 0.43 rad, mu_s = 0.38, dmu = 0.26, I0 = 0.3, d = 0.04, g = h = 1.
constexpr double mu_s = 0.38, dmu = 0.26, I0 = 0.3, d = 0.04;

FlowConfig incline(double alpha, unsigned int nz, double eta_max)
{
  rheology::PaperParameters p;
  p.mu_1c = mu_s;
  p.mu_2c = mu_s + dmu;
  p.I_c0 = I0;
  p.mu_3v = 0;
  FlowConfig c;
  c.law = rheology::RheologyLaw(rheology::MuLaw::paper_3_1a, p);
  c.length = 0.25;
  c.height = 1;
  c.coarse_nx = 2;
  c.coarse_nz = nz;
  c.adaptive_levels = 0;
  c.periodic_x = true;
  c.gx = std::sin(alpha);
  c.gz = -std::cos(alpha);
  c.granular.d = d;
  c.granular.rho_p = 1;
  c.granular.eta_f = 0;  // dry: I_v = 0
  c.granular.eta_max = eta_max;
  c.rho_granular = 1;
  c.eta_ambient = 1e-9;  // only a floor here: the layer is all granular
  c.track_phase = false;
  return c;
}

double bagnold_Ia(double alpha) { return I0 * (std::tan(alpha) - mu_s) / (mu_s + dmu - std::tan(alpha)); }

/// u(y) = (2/3)(I_a/d) sqrt(g cos alpha) h^1.5 [1 - (1 - y/h)^1.5]   (g = h = 1)
double bagnold_u(double alpha, double y)
{
  return 2.0 / 3.0 * bagnold_Ia(alpha) / d * std::sqrt(std::cos(alpha)) *
         (1 - std::pow(1 - y, 1.5));
}

struct Result
{
  double error, surface;
  unsigned int iterations;
  unsigned long halvings, fallbacks;  // Newton's line search: step halvings, Picard fallbacks
};

Result solve_incline(double alpha, unsigned int nz, double eta_max = 1e4, bool newton = false,
                     unsigned int anderson_depth = 0)
{
  FlowConfig cfg = incline(alpha, nz, eta_max);
  cfg.newton = newton;
  cfg.anderson_depth = anderson_depth;
  TwoPhaseSolver s(cfg, MPI_COMM_WORLD);
  s.setup([](double, double) { return 1.0; });
  Result r;
  r.iterations = s.solve_steady(1e-11, 2000);
  r.error = s.relative_l2_error_ux([alpha](double y) { return bagnold_u(alpha, y); });
  r.surface = s.velocity_x_at(0.1, 1.0);
  r.halvings = s.solver_stats().halvings;
  r.fallbacks = s.solver_stats().newton_fallbacks;
  return r;
}
}  // namespace

TEST(MuI2dIncline, BagnoldConstantsOfTheBrief)
{
  EXPECT_NEAR(bagnold_Ia(0.43), 0.13004, 5e-6);
  EXPECT_NEAR(bagnold_u(0.43, 1.0), 2.06631, 5e-5);
}

TEST(MuI2dIncline, BagnoldProfileConverges)
{
  const double alpha = 0.43;
  const unsigned int n[3] = {4, 8, 16};
  double e[3];
  for (int k = 0; k < 3; ++k)
  {
    const Result r = solve_incline(alpha, n[k]);
    e[k] = r.error;
    std::printf("Bagnold nz = %u: relative L2 error %.3e, surface u %.6f (exact 2.06631), %u "
                "Picard iterations\n", n[k], r.error, r.surface, r.iterations);
    if (k == 2)
    {
      EXPECT_NEAR(r.surface, bagnold_u(alpha, 1.0), 2e-3 * bagnold_u(alpha, 1.0));
    }
  }
  const double rate1 = std::log2(e[0] / e[1]), rate2 = std::log2(e[1] / e[2]);
  std::printf("Bagnold observed L2 rates: %.2f %.2f\n", rate1, rate2);
  EXPECT_LT(e[2], 1e-3);
  EXPECT_GT(rate2, 1.8);
}

TEST(MuI2dIncline, LayerBelowStaticFrictionStaysAtRest)
{
  // tan(alpha) = 0.3 < mu_s: only creep through the viscosity cap, scaling as 1/eta_max.
  const double alpha = std::atan(0.3);
  const Result a = solve_incline(alpha, 8, 1e4), b = solve_incline(alpha, 8, 1e6);
  std::printf("static layer: surface u %.3e (cap 1e4), %.3e (cap 1e6)\n", a.surface, b.surface);
  EXPECT_LT(std::abs(a.surface), 1e-4);  // Bagnold speeds at 0.43 rad are ~2
  EXPECT_NEAR(a.surface / b.surface, 100, 1);
}

TEST(MuI2dIncline, CapDoesNotChangeAFlowingLayer)
{
  const Result a = solve_incline(0.43, 8, 1e3), b = solve_incline(0.43, 8, 1e7);
  EXPECT_NEAR(a.surface, b.surface, 1e-6 * b.surface);
}

TEST(MuI2dIncline, NewtonGivesThePicardProfileInFewIterations)
{
  // The same steady Bagnold layer by Newton's method on the stress 2 eta(|gamma_dot|, p) D:
  // the same solution, and quadratic convergence instead of Picard's linear one.
  const Result picard = solve_incline(0.43, 8), newton = solve_incline(0.43, 8, 1e4, true);
  std::printf("Bagnold nz = 8: Picard %u iterations, Newton %u (%lu halvings, %lu fallbacks); "
              "surface u %.8f / %.8f\n", picard.iterations, newton.iterations, newton.halvings,
              newton.fallbacks, picard.surface, newton.surface);
  EXPECT_NEAR(newton.surface, picard.surface, 1e-8 * picard.surface);
  EXPECT_NEAR(newton.error, picard.error, 1e-6);
  EXPECT_LT(newton.iterations, 20u);
  EXPECT_LT(4 * newton.iterations, picard.iterations);
  // Full Newton steps near the solution: no Picard fallback (every iterate fell back while the
  // residual still counted the constrained rows).
  EXPECT_EQ(newton.fallbacks, 0u);
}

TEST(MuI2dIncline, AndersonAcceleratedPicardGivesTheProfileInFewIterations)
{
  // Anderson mixing of the Picard solves: the same fixed point, reached in a fraction of the
  // iterates once they contract (Picard's linear rate here is about 0.88 per iterate).
  const Result picard = solve_incline(0.43, 8);
  for (unsigned int m : {1u, 3u, 5u})
  {
    const Result aa = solve_incline(0.43, 8, 1e4, false, m);
    std::printf("Bagnold nz = 8: Picard %u iterations, Anderson(%u) %u; surface u %.8f / %.8f\n",
                picard.iterations, m, aa.iterations, picard.surface, aa.surface);
    EXPECT_NEAR(aa.surface, picard.surface, 1e-8 * picard.surface);
    EXPECT_NEAR(aa.error, picard.error, 1e-6);
    // Measured 143 / 82 / 84 against Picard's 245: the first ~60 iterates (the flowing layer
    // growing down from the rigid start, |g - x| rising) are plain Picard by the safeguard.
    EXPECT_LT(aa.iterations, (m == 1 ? 0.7 : 0.4) * picard.iterations);
  }
}
