#include "continuum/depth_averaged/kernels.h"

namespace viscol::depth_averaged
{
namespace
{
/// Largest inertial number handed to the law: thin fast films give I_c, I_v beyond any
/// calibration; every law here has saturated long before (relative change < 1e-10), and the cap
/// keeps I finite (no inf/inf in the saturating terms).
constexpr double I_cap = 1e10;
/// Bounds of the volume fraction in the Bagnold pressure: Eq. 3.2 drops to 0 far outside its
/// calibrated range (I_v^(0.5 + I_c) with large I_c), which would make p -> 0 and I -> inf.
constexpr double phi_floor_fraction = 0.5;  // of phi_m

/// The Bagnold factors at |u| = a with phi in the basal pressure from Eq. 3.2 at the inertial
/// numbers computed with phi_m (one fixed-point pass), bounded to [phi_floor_fraction phi_m,
/// phi_m]. The factors at phi follow from those at phi_m: k_c ~ phi^(-1/2), k_v ~ 1/phi.
InertialFactors closure_factors(double h, double a, double G, const FrictionModel& fm, double phi_m)
{
  const InertialFactors k0 = bagnold_factors(h, phi_m, G, fm.d, fm.rho_p, fm.eta_f);
  const double eta_scale = fm.mode == Friction::mu_i ? 0.0 : 1.0;
  const double phi = std::clamp(
      fm.law.phi(std::min(k0.kc * a, I_cap), std::min(eta_scale * k0.kv * a, I_cap)).value,
      phi_floor_fraction * phi_m, phi_m);
  const double r = phi_m / phi;
  return {k0.kc * std::sqrt(r), k0.kv * r};
}
}  // namespace

BasalState basal_inertial_numbers(double h, double u, double G, const FrictionModel& fm)
{
  BasalState s;
  if (fm.mode == Friction::none || fm.mode == Friction::coulomb || h <= 0)
    return s;
  const double a = std::abs(u);
  const InertialFactors k = closure_factors(h, a, G, fm, fm.law.phi_max());
  s.Ic = std::min(k.kc * a, I_cap);
  s.Iv = fm.mode == Friction::mu_i ? 0.0 : std::min(k.kv * a, I_cap);
  return s;
}

BasalState basal_state(double h, double u, double G, const FrictionModel& fm)
{
  if (fm.mode == Friction::none)
    return {};
  if (fm.mode == Friction::coulomb || h <= 0)
    return {fm.static_mu(), 0, 0};
  BasalState s = basal_inertial_numbers(h, u, G, fm);
  s.mu = fm.law.mu(s.Ic, s.Iv).value;
  return s;
}

double friction_update(double q_star, double h, double dt, double G, const FrictionModel& fm)
{
  return friction_update(q_star, h, dt, G, fm, FrictionConstants::of(fm));
}

double friction_update(double q_star, double h, double dt, double G, const FrictionModel& fm,
                       const FrictionConstants& fc)
{
  const double mu_s = fc.mu_s;
  const double a = std::abs(q_star) / h;  // |u*|
  const double sign = q_star < 0 ? -1.0 : 1.0;
  if (fm.mode == Friction::none)
    return q_star / h;
  const double c = dt * G;  // velocity lost per unit friction coefficient
  // Stop test in momentum form, identical to the solver's "stuck" test (exact rest).
  if (std::abs(q_star) <= c * mu_s * h)
    return 0.0;
  if (fm.mode == Friction::coulomb)
    return sign * (a - c * mu_s);

  // Rate-dependent: F(v) = v - a + c mu(v) on [0, a]; F(0) < 0 (checked above), F(a) > 0.
  const double kv_scale = fm.mode == Friction::mu_i ? 0.0 : 1.0;
  const InertialFactors k = closure_factors(h, a, G, fm, fc.phi_m);
  const double kc = k.kc, kv = kv_scale * k.kv;
  // Newton from the Coulomb step v = a - c mu_s (> 0 here; F >= 0 there since mu >= mu_s, so
  // it bounds the root from above), each iterate inside the bracket [lo, hi] (else bisection).
  // Quadratic convergence: after a Newton correction below newton_accept * a the remaining error
  // is below round-off (c mu'' dv^2 / 2 with c = dt G << 1), so the corrected iterate is taken
  // without another law evaluation.
  constexpr double newton_accept = 1e-6;
  double lo = 0, hi = a, v = a - c * mu_s;
  constexpr int max_iterations = 60;
  const double tol = 1e-15 * a;
  for (int it = 0; it < max_iterations; ++it)
  {
    const double Ic = kc * v, Iv = kv * v;
    const rheology::ValueAndGradient m = fm.law.mu(std::min(Ic, I_cap), std::min(Iv, I_cap));
    const double F = v - a + c * m.value;
    if (F == 0)
      break;
    if (F < 0)
      lo = v;
    else
      hi = v;
    if (hi - lo <= tol)
      break;
    const double dF = 1 + c * ((Ic < I_cap ? m.d_dIc * kc : 0.0) +
                               (kv > 0 && Iv < I_cap ? m.d_dIv * kv : 0.0));
    double v_new = v - F / dF;
    const bool newton = v_new > lo && v_new < hi;
    if (!newton)  // outside the bracket or not finite: bisect
      v_new = 0.5 * (lo + hi);
    if (std::abs(v_new - v) <= tol || (newton && std::abs(v_new - v) <= newton_accept * a))
    {
      v = v_new;
      break;
    }
    v = v_new;
  }
  return sign * v;
}

}  // namespace viscol::depth_averaged
