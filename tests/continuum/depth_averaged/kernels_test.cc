// The friction kernels of the depth-averaged solver: the inline Eq. 3.1a / Eq. 3.2 against the
// registry's evaluation (RheologyLaw), and the one-evaluation friction step against the
// safeguarded Newton iteration through RheologyLaw on the states of a collapse.
#include "continuum/depth_averaged/kernels.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace viscol;
using namespace viscol::depth_averaged;

namespace
{
constexpr double g = 9.81;

// I_c, I_v from 0 over the collapse's range (1e-7 .. 1e2) to the cap.
const double inertial_numbers[] = {0, 1e-7, 1e-4, 3e-3, 0.05, 0.35, 1, 7, 100, 1e10};

FrictionModel paper_model()
{
  FrictionModel fm;  // the paper's Eq. 3.1a with Eq. 3.2; FAM grains
  fm.d = 1e-3;
  fm.rho_p = 2650;
  fm.eta_f = 0.12;
  return fm;
}

// The constants with the inline laws switched off: friction_update then evaluates the law
// through RheologyLaw with the safeguarded Newton iteration from the Coulomb step.
FrictionConstants through_the_registry(const FrictionModel& fm)
{
  FrictionConstants k = FrictionConstants::of(fm, g);
  k.inline_mu = k.inline_phi = false;
  return k;
}
}  // namespace

TEST(FrictionKernels, InlinePaperLawsEqualTheRegistry)
{
  const rheology::RheologyLaw law = rheology::RheologyLaw::paper_default();
  const FrictionConstants k = FrictionConstants::of(paper_model(), g);
  ASSERT_TRUE(k.inline_mu && k.inline_phi);
  EXPECT_EQ(k.mu_s, 0.265);
  EXPECT_EQ(k.phi_m, 0.605);
  double worst_mu = 0, worst_phi = 0;
  for (const double Ic : inertial_numbers)
    for (const double Iv : inertial_numbers)
    {
      const rheology::ValueAndGradient ref = law.mu(Ic, Iv), m = eq3_1a_mu(k.mu_p, Ic, Iv);
      worst_mu = std::max(worst_mu, std::abs(m.value - ref.value) / ref.value);
      EXPECT_NEAR(m.d_dIc, ref.d_dIc, 1e-14 * std::abs(ref.d_dIc)) << Ic << " " << Iv;
      EXPECT_NEAR(m.d_dIv, ref.d_dIv, 1e-14 * std::abs(ref.d_dIv)) << Ic << " " << Iv;
      const double phi_ref = law.phi(Ic, Iv).value;
      worst_phi = std::max(worst_phi, std::abs(eq3_2_phi(k.phi_p, Ic, Iv) - phi_ref) / phi_ref);
    }
  std::printf("inline Eq. 3.1a / Eq. 3.2 against the registry: relative %.1e / %.1e\n", worst_mu,
              worst_phi);
  EXPECT_LT(worst_mu, 1e-15);
  EXPECT_LT(worst_phi, 1e-15);
  // The static values: mu(0, 0) = mu_1c, phi(0, 0) = phi_m.
  EXPECT_EQ(eq3_1a_mu(k.mu_p, 0, 0).value, 0.265);
  EXPECT_EQ(eq3_2_phi(k.phi_p, 0, 0), 0.605);
}

TEST(FrictionKernels, OneStepUpdateEqualsTheNewtonIterationThroughTheRegistry)
{
  // Depths from a thin front (1e-6 m) to the column (25 mm), speeds from creep (1e-4 m/s) to the
  // front's 2 sqrt(g H0), and the steps of 100 to 3200 cells of the default collapse.
  const FrictionModel fm = paper_model();
  const FrictionConstants fast = FrictionConstants::of(fm, g), ref = through_the_registry(fm);
  int cells = 0, one_step = 0, stopped = 0;
  double worst = 0;
  for (const double h : {1e-6, 1e-5, 1e-4, 1e-3, 5e-3, 0.012, 0.025})
    for (const double u : {1e-4, 1e-3, 0.01, 0.05, 0.2, 0.5, 1.0})
      for (const double dt : {1.6e-3, 3.2e-4, 8e-5, 4e-5, 1e-5})
        for (const double sign : {1.0, -1.0})
        {
          const double q = sign * u * h;
          const double v = friction_update(q, h, dt, g, fm, fast);
          const double v_ref = friction_update(q, h, dt, g, fm, ref);
          ++cells;
          stopped += v_ref == 0;
          if (v_ref == 0)
          {
            EXPECT_EQ(v, 0.0);
            continue;
          }
          // The root of u = u* - dt G mu(|u|) sign(u*), same sign, not reversed.
          EXPECT_GT(v * sign, 0.0);
          EXPECT_LT(std::abs(v), u);
          worst = std::max(worst, std::abs(v - v_ref) / u);
          const PaperClosure k = paper_closure(q, h, fast, true);
          one_step += paper_one_step(k.a, dt * g, k.kc, k.kv, fast).accepted;
        }
  std::printf("%d states (%d at rest): one-step update taken in %d, worst |u - u_ref| / |u*| "
              "%.1e\n",
              cells, stopped, one_step, worst);
  EXPECT_GT(stopped, 0);
  EXPECT_GT(one_step, cells / 5);
  EXPECT_LT(worst, 1e-13);
}
