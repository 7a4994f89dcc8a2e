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

/// phi in the basal pressure at |u| = a: Eq. 3.2 at the inertial numbers computed with phi_m
/// (one fixed-point pass), bounded to [phi_floor_fraction phi_m, phi_m].
double closure_phi(double h, double a, double G, const FrictionModel& fm)
{
  const double phi_m = fm.law.phi_max();
  const InertialFactors k0 = bagnold_factors(h, phi_m, G, fm.d, fm.rho_p, fm.eta_f);
  const double eta_scale = fm.mode == Friction::mu_i ? 0.0 : 1.0;
  const double phi =
      fm.law.phi(std::min(k0.kc * a, I_cap), std::min(eta_scale * k0.kv * a, I_cap)).value;
  return std::clamp(phi, phi_floor_fraction * phi_m, phi_m);
}
}  // namespace

BasalState basal_inertial_numbers(double h, double u, double G, const FrictionModel& fm)
{
  BasalState s;
  if (fm.mode == Friction::none || fm.mode == Friction::coulomb || h <= 0)
    return s;
  const double a = std::abs(u);
  const InertialFactors k = bagnold_factors(h, closure_phi(h, a, G, fm), G, fm.d, fm.rho_p, fm.eta_f);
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
  const double a = std::abs(q_star) / h;  // |u*|
  const double sign = q_star < 0 ? -1.0 : 1.0;
  if (fm.mode == Friction::none)
    return q_star / h;
  const double c = dt * G;  // velocity lost per unit friction coefficient
  // Stop test in momentum form, identical to the solver's "stuck" test (exact rest).
  if (std::abs(q_star) <= c * fm.static_mu() * h)
    return 0.0;
  if (fm.mode == Friction::coulomb)
    return sign * (a - c * fm.static_mu());

  // Rate-dependent: F(v) = v - a + c mu(v) on [0, a]; F(0) < 0 (checked above), F(a) > 0.
  const double kv_scale = fm.mode == Friction::mu_i ? 0.0 : 1.0;
  const InertialFactors k = bagnold_factors(h, closure_phi(h, a, G, fm), G, fm.d, fm.rho_p, fm.eta_f);
  const double kc = k.kc, kv = kv_scale * k.kv;
  double lo = 0, hi = a;
  const rheology::ValueAndGradient m_hi = fm.law.mu(std::min(kc * a, I_cap), std::min(kv * a, I_cap));
  double v = std::clamp(a - c * m_hi.value, 0.0, a);  // explicit-friction guess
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
    if (!(v_new > lo && v_new < hi))  // outside the bracket or not finite: bisect
      v_new = 0.5 * (lo + hi);
    if (std::abs(v_new - v) <= tol)
    {
      v = v_new;
      break;
    }
    v = v_new;
  }
  return sign * v;
}

}  // namespace viscol::depth_averaged
