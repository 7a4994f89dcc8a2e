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

/// Eq. 3.1a of the paper, mu = mu_1c + (mu_2c - mu_1c) / (1 + I_c0 / I_c) + mu_3v / (1 + I_v0 / I_v),
/// with its derivatives in I_c and I_v (the registry's formula, coupling/calibration/laws.cc,
/// eq3_1, without the parameter derivatives the calibration needs, and with one division per
/// saturating term), so that the friction update can evaluate it inline in every cell and step.
/// Tested against RheologyLaw::mu.
struct Eq31aParameters
{
  double mu_1c = 0, delta_mu_c = 0, I_c0 = 1, mu_3v = 0, I_v0 = 1;  // delta_mu_c = mu_2c - mu_1c
};
inline rheology::ValueAndGradient eq3_1a_mu(const Eq31aParameters& p, double Ic, double Iv)
{
  const double rc = 1 / (Ic + p.I_c0), rv = 1 / (Iv + p.I_v0);  // I/(I + I0) = I rc, d/dI = I0 rc^2
  return {p.mu_1c + p.delta_mu_c * (Ic * rc) + p.mu_3v * (Iv * rv),
          p.delta_mu_c * p.I_c0 * (rc * rc), p.mu_3v * p.I_v0 * (rv * rv)};
}

/// Eq. 3.2 of the paper, phi = phi_m / ((1 + beta_c I_c)(1 + beta_v I_v^(0.5 + I_c))): the
/// compaction ratio phi_m / phi = (1 + beta_c I_c)(1 + beta_v I_v^(0.5 + I_c)) that the Bagnold
/// pressure needs, without the log and the parameter derivatives of the registry's evaluation
/// (laws.cc, eq3_2). Tested against RheologyLaw::phi.
struct Eq32Parameters
{
  double phi_m = 0, beta_c = 0, beta_v = 0;
};
inline double eq3_2_compaction(const Eq32Parameters& p, double Ic, double Iv)
{
  const double w = Iv > 0 ? std::pow(Iv, 0.5 + Ic) : 0.0;
  return (1 + p.beta_c * Ic) * (1 + p.beta_v * w);
}
inline double eq3_2_phi(const Eq32Parameters& p, double Ic, double Iv)
{
  return p.phi_m / eq3_2_compaction(p, Ic, Iv);
}

/// The law's constants the friction update needs, evaluated once (not per cell): the static
/// friction, phi_m, and for the paper's Eq. 3.1a and Eq. 3.2 (the default law) their parameters,
/// which the update then evaluates inline; any other law goes through RheologyLaw.
struct FrictionConstants
{
  double mu_s = 0;   // static friction mu(0, 0) (0 without friction)
  double phi_m = 0;  // solid fraction at rest phi(0, 0)
  bool inline_mu = false, inline_phi = false;  // the law is Eq. 3.1a / Eq. 3.2
  Eq31aParameters mu_p;
  Eq32Parameters phi_p;
  /// The Bagnold factors at phi_m (bagnold_factors) times h^(3/2) and h^2, for the G given to
  /// of(): k_c = kc_h h^(-3/2), k_v = kv_h h^(-2).
  double G = 0, kc_h = 0, kv_h = 0;
  static FrictionConstants of(const FrictionModel& fm, double G = 0);
};

/// Largest inertial number handed to the law: thin fast films give I_c, I_v beyond any
/// calibration; every law here has saturated long before (relative change < 1e-10), and the cap
/// keeps I finite (no inf/inf in the saturating terms).
constexpr double inertial_number_cap = 1e10;
/// Bounds of the volume fraction in the Bagnold pressure: Eq. 3.2 drops to 0 far outside its
/// calibrated range (I_v^(0.5 + I_c) with large I_c), which would make p -> 0 and I -> inf.
constexpr double phi_floor_fraction = 0.5;  // of phi_m

/// The friction update of Eq. 3.1a with Eq. 3.2 (friction_update) in three pieces, so that the
/// solver can run each as one pass over all moving cells (independent cells, short loops):
/// paper_closure, paper_one_step, and paper_newton_speed where the one step is not accepted.
/// Valid for the G of FrictionConstants::of(fm, G).
///
/// |u*| = a = |q*| / h and k_c, k_v there: bagnold_factors at phi_m from the precomputed
/// kc_h h^(-3/2), kv_h h^(-2), times (phi_m / phi)^(1/2) and phi_m / phi, phi from Eq. 3.2 at
/// those inertial numbers (capped), bounded to [phi_floor_fraction phi_m, phi_m].
/// viscous = false: k_v = 0 (Friction::mu_i).
struct PaperClosure
{
  double a = 0, kc = 0, kv = 0;
};
inline PaperClosure paper_closure(double q, double h, const FrictionConstants& fc, bool viscous)
{
  const double ih = 1 / h, a = std::abs(q) * ih;
  const double kc0 = fc.kc_h * ih * std::sqrt(ih), kv0 = viscous ? fc.kv_h * ih * ih : 0.0;
  const double r = std::clamp(eq3_2_compaction(fc.phi_p, std::min(kc0 * a, inertial_number_cap),
                                               std::min(kv0 * a, inertial_number_cap)),
                              1.0, 1 / phi_floor_fraction);
  return {a, fc.kc_h * ih * std::sqrt(ih * r), kv0 * r};
}

/// Relative error bound below which paper_one_step's iterate is taken as the root.
constexpr double one_step_accept = 1e-14;

/// One law evaluation for u = u* - c mu(|u|) sign(u*), c = dt G, |u*| = a > c mu_s: the Chebyshev
/// step from the Coulomb step v0 = a - c mu_s for F(v) = v - a + c mu(v),
///   v1 = v0 - d - F2 d^2 / (2 F1),   d = F(v0) / F1,   F1 = F'(v0), F2 = F''(v0),
/// with the derivatives of Eq. 3.1a's saturating terms A k v / (k v + I0) in closed form. F is
/// increasing (F' >= 1) and concave (F'' <= 0), so the root lies in [v0 - d, v0]; Taylor's
/// remainder bounds the error of v1 by d^3 (F2^2 / 2 + M3 (1 + |F2| d) / 6), M3 bounding the
/// third derivative of F on [v0 - d, v0]. Returns v1, accepted when that bound is below
/// one_step_accept * a; v1 is v0 (not accepted) where the step leaves (0, v0], is not small
/// against the law's scales (k d > 0.1 (k v0 + I0)) or an inertial number reaches the cap.
struct OneStep
{
  double v = 0;
  bool accepted = false;
};
inline OneStep paper_one_step(double a, double c, double kc, double kv, const FrictionConstants& fc)
{
  const Eq31aParameters& p = fc.mu_p;
  const double v0 = a - c * fc.mu_s;
  const double Ic = kc * v0, Iv = kv * v0;
  const double sc = Ic + p.I_c0, sv = Iv + p.I_v0;
  const double rr = 1 / (sc * sv);
  const double rc = sv * rr, rv = sc * rr;                   // 1 / (I + I0) of both terms
  const double gc = p.delta_mu_c * p.I_c0 * (rc * rc) * kc;  // d/dv of the I_c term
  const double gv = p.mu_3v * p.I_v0 * (rv * rv) * kv;       // d/dv of the I_v term
  const double F0 = c * (p.delta_mu_c * (Ic * rc) + p.mu_3v * (Iv * rv));  // c (mu(v0) - mu_s)
  const double F1 = 1 + c * (gc + gv);
  const double F2 = -2 * c * (gc * kc * rc + gv * kv * rv);
  const double d = F0 / F1;
  const double v1 = v0 - d - F2 * d * d / (2 * F1);
  // The third derivative of F, 6 c sum A I0 k^3 / (k v + I0)^4, falls with v; on [v0 - d, v0]
  // it is at most its value at v0 times (1 - x)^-4 <= 1 + 8 x, x = k d / (k v0 + I0) <= 0.1.
  const double xc = kc * d * rc, xv = kv * d * rv;
  const double M3 =
      6 * c * (gc * (kc * kc) * (rc * rc) * (1 + 8 * xc) + gv * (kv * kv) * (rv * rv) * (1 + 8 * xv));
  const double bound = d * d * d * (0.5 * F2 * F2 + M3 * (1 - F2 * d) / 6);
  const bool usable = v1 > 0 && v1 <= v0 && xc <= 0.1 && xv <= 0.1 && Ic < inertial_number_cap &&
                      Iv < inertial_number_cap;
  return {usable ? v1 : v0, usable && bound <= one_step_accept * a};
}

/// The safeguarded Newton iteration of friction_update for Eq. 3.1a from v_start in [0, a]
/// (the Coulomb step or paper_one_step's iterate), with the closure's k_c, k_v.
double paper_newton_speed(double a, double c, double kc, double kv, const FrictionConstants& fc,
                          double v_start);

/// Implicit basal friction over one step: the velocity after the explicit update is u* = q*/h;
/// returns u solving u = u* - dt G mu(|u|) sign(u*) with |u| in [0, |u*|] (it cannot reverse).
/// When |q*| <= dt G mu_static h the material stops exactly (u = 0): a deposit whose driving force
/// is within the static friction stays at rest, without creep. mu(|u|) is increasing for these laws,
/// so the root is unique; a safeguarded Newton iteration finds it to round-off. For Eq. 3.1a with
/// Eq. 3.2 one third-order (Chebyshev) step from the Coulomb step is taken where its error bound
/// is below 1e-14 |u*| (most moving cells: c = dt G is small), else the Newton iteration goes on
/// from it.
/// The volume fraction in the Bagnold pressure is Eq. 3.2 evaluated once at the explicit speed |u*|
/// (inertial numbers from phi_m), bounded to [phi_m / 2, phi_m]; I_c, I_v are capped at 1e10.
double friction_update(double q_star, double h, double dt, double G, const FrictionModel& fm);
/// The same with the law's constants passed in (the solver evaluates them once per run, with
/// FrictionConstants::of(fm, G) for this G).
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
/// The same with the law's constants passed in.
BasalState basal_inertial_numbers(double h, double u, double G, const FrictionModel& fm,
                                  const FrictionConstants& k);

}  // namespace viscol::depth_averaged
