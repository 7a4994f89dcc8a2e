#pragma once
// Pure kernels of the depth-averaged (Savage-Hutter type) granular flow solver: slope limiter,
// HLL flux of the shallow-water system with earth pressure, Bagnold closure of the inertial
// numbers and the implicit basal-friction update. No state, no allocation; values passed in.
//
// Equations (x along the bed, bed inclined at theta, G = g cos(theta), k earth pressure):
//   h_t + (h u)_x = 0
//   (h u)_t + (h u^2 + k G h^2 / 2)_x = g sin(theta) h - sign(u) mu_eff G h
// (Savage & Hutter 1989; Mangeney et al. 2000 for the 1-D form).

#include "coupling/rheology/rheology_law.h"

#include <algorithm>
#include <cmath>

namespace viscol::depth_averaged
{
/// minmod(a, b): the smaller slope when both have the same sign, else 0 (TVD, positivity).
inline double minmod(double a, double b)
{
  if (a * b <= 0)
    return 0;
  return std::abs(a) < std::abs(b) ? a : b;
}

/// Slope limiters of the piecewise-linear reconstruction.
enum class Limiter
{
  minmod,  // minmod(dl, dr): the most diffusive TVD limiter
  mc       // monotonised central (van Leer 1977): minmod(2 dl, (dl + dr) / 2, 2 dr)
};

/// mc(a, b) = minmod(2a, (a + b) / 2, 2b): second order on smooth data, TVD. The face values
/// c -/+ dx/2 * slope of a uniform mesh stay within the neighbours' range (positivity).
inline double mc_limiter(double a, double b)
{
  if (a * b <= 0)
    return 0;
  const double m = std::min({2 * std::abs(a), 2 * std::abs(b), 0.5 * std::abs(a + b)});
  return a > 0 ? m : -m;
}

/// The limited slope from the left and right one-sided slopes.
inline double limited_slope(double left, double right, Limiter l)
{
  return l == Limiter::mc ? mc_limiter(left, right) : minmod(left, right);
}

struct Flux
{
  double mass = 0, momentum = 0;
  double max_speed = 0;  // largest |signal speed| of this Riemann problem (for the CFL check)
};

/// HLL flux (Harten, Lax & van Leer 1983) for the state (h, u) on both sides, `kG` = k g cos(theta).
/// Wave-speed bounds after Toro (2001, "Shock-capturing methods for free-surface shallow flows",
/// section 10.5): Davis bounds for wet states, u -/+ 2c for a dry neighbour. With these bounds the
/// scheme is positivity preserving under CFL <= 1/2 per forward-Euler stage.
inline Flux hll_flux(double hL, double uL, double hR, double uR, double kG)
{
  Flux f;
  const bool wetL = hL > 0, wetR = hR > 0;
  if (!wetL && !wetR)
    return f;
  const double cL = std::sqrt(kG * hL), cR = std::sqrt(kG * hR);
  double sL, sR;
  if (!wetL)
  {
    sL = uR - 2 * cR;
    sR = uR + cR;
  }
  else if (!wetR)
  {
    sL = uL - cL;
    sR = uL + 2 * cL;
  }
  else
  {
    sL = std::min(uL - cL, uR - cR);
    sR = std::max(uL + cL, uR + cR);
  }
  f.max_speed = std::max(std::abs(sL), std::abs(sR));
  const double qL = hL * uL, qR = hR * uR;
  const double fmL = qL, fqL = qL * uL + 0.5 * kG * hL * hL;
  const double fmR = qR, fqR = qR * uR + 0.5 * kG * hR * hR;
  if (sL >= 0)
  {
    f.mass = fmL;
    f.momentum = fqL;
  }
  else if (sR <= 0)
  {
    f.mass = fmR;
    f.momentum = fqR;
  }
  else
  {
    const double inv = 1.0 / (sR - sL);
    f.mass = (sR * fmL - sL * fmR + sL * sR * (hR - hL)) * inv;
    f.momentum = (sR * fqL - sL * fqR + sL * sR * (qR - qL)) * inv;
  }
  return f;
}

/// Bagnold closure of the basal inertial numbers from depth h and depth-averaged speed |u|:
/// a Bagnold profile u(z) ~ 1 - (1 - z/h)^(3/2) has mean 3/5 of its surface value and basal
/// shear rate gamma_dot = 5 |u| / (2 h); the basal grain pressure is p = phi rho_p g cos(theta) h.
/// Then I_c = gamma_dot d / sqrt(p / rho_p) and I_v = eta_f gamma_dot / p (paper Eq. 1.1a/b).
/// Both are linear in |u|: returns the factors kc = I_c/|u| and kv = I_v/|u|.
struct InertialFactors
{
  double kc = 0, kv = 0;
};
constexpr double bagnold_shear_factor = 2.5;  // gamma_dot = 2.5 |u| / h

inline InertialFactors bagnold_factors(double h, double phi, double G, double d, double rho_p,
                                       double eta_f)
{
  const double gamma_per_u = bagnold_shear_factor / h;
  const double p_over_rho = phi * G * h;  // p / rho_p
  return {gamma_per_u * d / std::sqrt(p_over_rho), eta_f * gamma_per_u / (rho_p * p_over_rho)};
}

/// Basal friction model handed to the friction update.
enum class Friction
{
  full,     // mu_eff(I_c, I_v) from the rheology law
  mu_i,     // the law's inertial part only (I_v = 0): Jop-type mu(I_c)
  coulomb,  // mu = the law's static value mu(0, 0)
  none      // frictionless (dam-break checks)
};

struct FrictionModel
{
  Friction mode = Friction::full;
  rheology::RheologyLaw law = rheology::RheologyLaw::paper_default();
  double d = 1e-3;      // m, grain diameter in I_c
  double rho_p = 2650;  // kg/m^3
  double eta_f = 0.12;  // Pa s
  double static_mu() const { return mode == Friction::none ? 0.0 : law.mu_static(); }
};

/// The law's constants the friction update needs, evaluated once (not per cell).
struct FrictionConstants
{
  double mu_s = 0;   // static friction mu(0, 0) (0 without friction)
  double phi_m = 0;  // solid fraction at rest phi(0, 0)
  static FrictionConstants of(const FrictionModel& fm)
  {
    return {fm.static_mu(), fm.mode == Friction::none ? 0.0 : fm.law.phi_max()};
  }
};

/// Implicit basal friction over one step: the velocity after the explicit update is u* = q*/h;
/// returns u solving u = u* - dt G mu(|u|) sign(u*) with |u| in [0, |u*|] (it cannot reverse).
/// When |q*| <= dt G mu_static h the material stops exactly (u = 0): a deposit whose driving force
/// is within the static friction stays at rest, without creep. mu(|u|) is increasing for these laws,
/// so the root is unique; a safeguarded Newton iteration finds it to round-off.
/// The volume fraction in the Bagnold pressure is Eq. 3.2 evaluated once at the explicit speed |u*|
/// (inertial numbers from phi_m), bounded to [phi_m / 2, phi_m]; I_c, I_v are capped at 1e10.
double friction_update(double q_star, double h, double dt, double G, const FrictionModel& fm);
/// The same with the law's constants passed in (the solver evaluates them once per run).
double friction_update(double q_star, double h, double dt, double G, const FrictionModel& fm,
                       const FrictionConstants& k);

/// mu_eff at depth h and speed |u| (for output), with the inertial numbers.
struct BasalState
{
  double mu = 0, Ic = 0, Iv = 0;
};
BasalState basal_state(double h, double u, double G, const FrictionModel& fm);
/// The basal I_c, I_v of basal_state without mu_eff (the calibrated-range monitor).
BasalState basal_inertial_numbers(double h, double u, double G, const FrictionModel& fm);

}  // namespace viscol::depth_averaged
