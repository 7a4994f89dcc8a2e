#pragma once
// Pointwise effective viscosity of the granular phase of the 2-D mu(I) solver.
//
// Jop, Forterre & Pouliquen (Nature 2006), in the regularised form of Lagree, Staron & Popinet
// (JFM 2011, Eq. 2.3-2.5), with the visco-collisional friction of the paper (Eq. 3.1a/3.1b):
//   |gamma_dot| = sqrt(2 D:D)                  (= du/dy in simple shear)
//   I_c = |gamma_dot| d / sqrt(p / rho_p)      (paper Eq. 1.1a)
//   I_v = eta_f |gamma_dot| / p                (paper Eq. 1.1b)
//   eta = min( mu_eff(I_c, I_v) p / |gamma_dot|, eta_max )
// The cap eta_max ("viscosity_cap") stands in for the yield criterion: a region below yield creeps
// at a speed of order stress * depth / eta_max (shown not to change the deposit in
// docs/mu_i_2d.md). A suspension is never less viscous than its fluid: eta >= eta_f.
// Where p <= 0 (the free surface, tension) there is no confinement: eta = eta_f, I_c = I_v = 0.

#include "coupling/rheology/rheology_law.h"

#include <algorithm>
#include <cmath>

namespace viscol::mu_i_2d
{
struct GranularConstants
{
  double d = 1e-3;        // m, mean grain diameter
  double rho_p = 2650;    // kg/m^3, grain density (in I_c)
  double eta_f = 0.12;    // Pa s, interstitial fluid viscosity (in I_v; also the floor of eta)
  double eta_max = 1e4;   // Pa s, viscosity cap (regularisation at small shear rate)
};

struct LocalRheology
{
  double eta = 0, Ic = 0, Iv = 0, mu = 0;
  // Partial derivatives of eta in |gamma_dot| (Pa s^2) and in p (s), for the Newton linearisation
  // of the stress 2 eta D; zero where eta is held by the cap eta_max or the floor eta_f:
  //   d eta/d gamma_dot = p (I_c mu_Ic + I_v mu_Iv - mu) / gamma_dot^2
  //   d eta/d p         = (mu - I_c mu_Ic / 2 - I_v mu_Iv) / gamma_dot
  double deta_dgamma = 0, deta_dp = 0;
};

/// Below this granular fraction the intrinsic pressure p/c is taken as p/min_fraction.
inline constexpr double min_granular_fraction = 1e-3;

/// Intrinsic pressure of the granular phase in a mixture cell of granular fraction c: the grains
/// carry all of the mixture pressure p on the fraction c of the area, p_g = p/c. With it the
/// mixture shear stress c eta_g |gamma_dot| = c mu p_g = mu p has the full Coulomb strength inside
/// the diffuse interface too (with p instead, the layer where c < tan(theta)/mu_s yields at any
/// slope and the surface creeps below the repose angle).
inline double granular_pressure(double p, double c)
{
  return p / std::max(c, min_granular_fraction);
}

/// Effective viscosity at one point from the shear rate |gamma_dot| (1/s) and pressure p (Pa).
inline LocalRheology granular_viscosity(const rheology::RheologyLaw& law, const GranularConstants& k,
                                        double gamma_dot, double p)
{
  LocalRheology r;
  if (!(p > 0))
  {
    r.eta = k.eta_f;
    r.mu = law.mu_static();
    return r;
  }
  if (!(gamma_dot > 0))
  {
    r.eta = k.eta_max;
    r.mu = law.mu_static();
    return r;
  }
  r.Ic = gamma_dot * k.d / std::sqrt(p / k.rho_p);
  r.Iv = k.eta_f * gamma_dot / p;
  const rheology::ValueAndGradient mu = law.mu(r.Ic, r.Iv);
  r.mu = mu.value;
  const double eta = r.mu * p / gamma_dot;
  r.eta = std::max(std::min(eta, k.eta_max), k.eta_f);
  if (eta < k.eta_max && eta > k.eta_f)
  {
    const double rate_part = r.Ic * mu.d_dIc + r.Iv * mu.d_dIv;  // gamma_dot d mu/d gamma_dot
    r.deta_dgamma = p * (rate_part - r.mu) / (gamma_dot * gamma_dot);
    r.deta_dp = (r.mu - 0.5 * r.Ic * mu.d_dIc - r.Iv * mu.d_dIv) / gamma_dot;
  }
  return r;
}

}  // namespace viscol::mu_i_2d
