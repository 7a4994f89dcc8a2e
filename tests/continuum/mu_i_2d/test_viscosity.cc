// The pointwise granular viscosity of the 2-D solver and the derivatives its Newton iteration uses.
#include "continuum/mu_i_2d/granular_viscosity.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace viscol;
using namespace viscol::mu_i_2d;

namespace
{
GranularConstants fam()
{
  GranularConstants k;
  k.d = 1e-3;
  k.rho_p = 2650;
  k.eta_f = 0.12;
  k.eta_max = 1e4;
  return k;
}
}  // namespace

TEST(MuI2dViscosity, DerivativesEqualFiniteDifferences)
{
  const rheology::RheologyLaw law = rheology::RheologyLaw::paper_default();
  const GranularConstants k = fam();
  // Shear rates and pressures of a collapse: dry-like to viscous, all between cap and floor.
  for (const double gamma_dot : {0.5, 5.0, 50.0})
    for (const double p : {20.0, 200.0, 2000.0})
    {
      const LocalRheology r = granular_viscosity(law, k, gamma_dot, p);
      ASSERT_LT(r.eta, k.eta_max);
      ASSERT_GT(r.eta, k.eta_f);
      const double hg = 1e-6 * gamma_dot, hp = 1e-6 * p;
      const double fd_gamma = (granular_viscosity(law, k, gamma_dot + hg, p).eta -
                               granular_viscosity(law, k, gamma_dot - hg, p).eta) / (2 * hg);
      const double fd_p = (granular_viscosity(law, k, gamma_dot, p + hp).eta -
                           granular_viscosity(law, k, gamma_dot, p - hp).eta) / (2 * hp);
      EXPECT_NEAR(r.deta_dgamma, fd_gamma, 1e-6 * std::abs(fd_gamma) + 1e-12)
          << "gamma_dot " << gamma_dot << " p " << p;
      EXPECT_NEAR(r.deta_dp, fd_p, 1e-6 * std::abs(fd_p) + 1e-12) << "gamma_dot " << gamma_dot << " p " << p;
      // The stress mu p rises with the shear rate (mu(I) increasing): d(eta gamma_dot)/d gamma_dot > 0.
      EXPECT_GT(r.eta + gamma_dot * r.deta_dgamma, 0);
      // ... and eta rises with the pressure (mu p / gamma_dot, mu falling slowly in p).
      EXPECT_GT(r.deta_dp, 0);
    }
}

TEST(MuI2dViscosity, NoDerivativesWhereCapOrFloorHold)
{
  const rheology::RheologyLaw law = rheology::RheologyLaw::paper_default();
  const GranularConstants k = fam();
  const LocalRheology capped = granular_viscosity(law, k, 1e-4, 200);  // mu p/gamma_dot ~ 1e6
  EXPECT_EQ(capped.eta, k.eta_max);
  EXPECT_EQ(capped.deta_dgamma, 0);
  EXPECT_EQ(capped.deta_dp, 0);
  const LocalRheology floor = granular_viscosity(law, k, 1e4, 1e-2);   // mu p/gamma_dot << eta_f
  EXPECT_EQ(floor.eta, k.eta_f);
  EXPECT_EQ(floor.deta_dgamma, 0);
  const LocalRheology tension = granular_viscosity(law, k, 1.0, -5);
  EXPECT_EQ(tension.eta, k.eta_f);
  EXPECT_EQ(tension.deta_dp, 0);
}
