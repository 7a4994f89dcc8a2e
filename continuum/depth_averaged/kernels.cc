#include "continuum/depth_averaged/kernels.h"

#include <map>
#include <string>

namespace viscol::depth_averaged
{
namespace
{
constexpr double I_cap = inertial_number_cap;

/// The compaction ratio phi_m / phi_s(I_c, I_v) of the law, bounded to [1, 1 / phi_floor_fraction]
/// (phi in [phi_floor_fraction phi_m, phi_m]): inline Eq. 3.2, or through RheologyLaw.
struct InlinePhi
{
  const Eq32Parameters& p;
  double phi_m;
  double ratio(double Ic, double Iv) const
  {
    return std::clamp(eq3_2_compaction(p, Ic, Iv), 1.0, 1 / phi_floor_fraction);
  }
};
struct LawPhi
{
  const rheology::RheologyLaw& law;
  double phi_m;
  double ratio(double Ic, double Iv) const
  {
    return phi_m / std::clamp(law.phi(Ic, Iv).value, phi_floor_fraction * phi_m, phi_m);
  }
};
/// The law's mu_eff(I_c, I_v) with its derivatives: inline Eq. 3.1a, or through RheologyLaw.
struct InlineMu
{
  const Eq31aParameters& p;
  rheology::ValueAndGradient operator()(double Ic, double Iv) const { return eq3_1a_mu(p, Ic, Iv); }
};
struct LawMu
{
  const rheology::RheologyLaw& law;
  rheology::ValueAndGradient operator()(double Ic, double Iv) const { return law.mu(Ic, Iv); }
};

/// The Bagnold factors at |u| = a with phi in the basal pressure from Eq. 3.2 at the inertial
/// numbers computed with phi_m (one fixed-point pass), bounded to [phi_floor_fraction phi_m,
/// phi_m]. The factors at phi follow from those at phi_m: k_c ~ phi^(-1/2), k_v ~ 1/phi.
template <class Phi>
InertialFactors closure_factors(double h, double a, double G, const FrictionModel& fm,
                                const Phi& phi_of)
{
  const InertialFactors k0 = bagnold_factors(h, phi_of.phi_m, G, fm.d, fm.rho_p, fm.eta_f);
  const double eta_scale = fm.mode == Friction::mu_i ? 0.0 : 1.0;
  const double r = phi_of.ratio(std::min(k0.kc * a, I_cap), std::min(eta_scale * k0.kv * a, I_cap));
  return {k0.kc * std::sqrt(r), k0.kv * r};
}

InertialFactors closure_factors(double h, double a, double G, const FrictionModel& fm,
                                const FrictionConstants& fc)
{
  return fc.inline_phi ? closure_factors(h, a, G, fm, InlinePhi{fc.phi_p, fc.phi_m})
                       : closure_factors(h, a, G, fm, LawPhi{fm.law, fc.phi_m});
}

/// The rate-dependent branch of friction_update (see there) for |u*| = a > c mu_s, c = dt G, with
/// the closure's k_c, k_v, from v_start in [0, a]: the Coulomb step a - c mu_s or a better iterate.
template <class Mu>
double newton_speed(double a, double c, double kc, double kv, const Mu& mu_of, double v_start)
{
  // F(v) = v - a + c mu(v) on [0, a]; F(0) < 0 (checked by the caller), F(a) > 0.
  // Newton from v_start, each iterate inside the bracket [lo, hi] (else bisection); the Coulomb
  // step v = a - c mu_s (> 0 here; F >= 0 there since mu >= mu_s) bounds the root from above.
  // Quadratic convergence: after a Newton correction below newton_accept * a the remaining error
  // is below round-off (c mu'' dv^2 / 2 with c = dt G << 1), so the corrected iterate is taken
  // without another law evaluation.
  constexpr double newton_accept = 1e-6;
  double lo = 0, hi = a, v = v_start;
  constexpr int max_iterations = 60;
  const double tol = 1e-15 * a;
  for (int it = 0; it < max_iterations; ++it)
  {
    const double Ic = kc * v, Iv = kv * v;
    const rheology::ValueAndGradient m = mu_of(std::min(Ic, I_cap), std::min(Iv, I_cap));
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
  return v;
}
}  // namespace

double paper_newton_speed(double a, double c, double kc, double kv, const FrictionConstants& fc,
                          double v_start)
{
  return newton_speed(a, c, kc, kv, InlineMu{fc.mu_p}, v_start);
}

FrictionConstants FrictionConstants::of(const FrictionModel& fm, double G)
{
  FrictionConstants k;
  k.mu_s = fm.static_mu();
  k.phi_m = fm.mode == Friction::none ? 0.0 : fm.law.phi_max();
  const rheology::RheologyLaw& law = fm.law;
  if (law.law() != rheology::MuLaw::coulomb && law.mu_law_id() == calibration::LawId::eq3_1a_mu)
  {
    const std::map<std::string, double> p = law.mu_parameters();
    k.mu_p = {p.at("mu_1c"), p.at("mu_2c") - p.at("mu_1c"), p.at("I_c0"), p.at("mu_3v"),
              p.at("I_v0")};
    k.inline_mu = true;
  }
  if (law.phi_law_id() == calibration::LawId::eq3_2_phi)
  {
    const std::map<std::string, double> p = law.phi_parameters();
    k.phi_p = {p.at("phi_m"), p.at("beta_c"), p.at("beta_v")};
    k.inline_phi = true;
  }
  if (G > 0 && k.phi_m > 0)
  {
    // bagnold_factors at h = 1: gamma_dot / |u| = 2.5 / h, p / rho_p = phi_m G h.
    const InertialFactors one = bagnold_factors(1.0, k.phi_m, G, fm.d, fm.rho_p, fm.eta_f);
    k.G = G;
    k.kc_h = one.kc;
    k.kv_h = one.kv;
  }
  return k;
}

BasalState basal_inertial_numbers(double h, double u, double G, const FrictionModel& fm)
{
  BasalState s;
  if (fm.mode == Friction::none || fm.mode == Friction::coulomb || h <= 0)
    return s;
  const double a = std::abs(u);
  const InertialFactors k = closure_factors(h, a, G, fm, LawPhi{fm.law, fm.law.phi_max()});
  s.Ic = std::min(k.kc * a, I_cap);
  s.Iv = fm.mode == Friction::mu_i ? 0.0 : std::min(k.kv * a, I_cap);
  return s;
}

BasalState basal_inertial_numbers(double h, double u, double G, const FrictionModel& fm,
                                  const FrictionConstants& fc)
{
  BasalState s;
  if (fm.mode == Friction::none || fm.mode == Friction::coulomb || h <= 0)
    return s;
  const double a = std::abs(u);
  const InertialFactors k = closure_factors(h, a, G, fm, fc);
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
  return friction_update(q_star, h, dt, G, fm, FrictionConstants::of(fm, G));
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
  const double v0 = a - c * mu_s;
  const bool viscous = fm.mode != Friction::mu_i;
  if (fc.inline_mu && fc.inline_phi)
  {
    // The solver runs the same three pieces in passes over the moving cells.
    PaperClosure k{a, 0, 0};
    if (G == fc.G)
      k = paper_closure(q_star, h, fc, viscous);
    else
    {
      const InertialFactors f = closure_factors(h, a, G, fm, InlinePhi{fc.phi_p, fc.phi_m});
      k.kc = f.kc;
      k.kv = viscous ? f.kv : 0.0;
    }
    const OneStep s = paper_one_step(k.a, c, k.kc, k.kv, fc);
    return sign * (s.accepted ? s.v : paper_newton_speed(k.a, c, k.kc, k.kv, fc, s.v));
  }
  const InertialFactors k = closure_factors(h, a, G, fm, fc);
  const double kc = k.kc, kv = viscous ? k.kv : 0.0;
  const double v = fc.inline_mu ? newton_speed(a, c, kc, kv, InlineMu{fc.mu_p}, v0)
                                : newton_speed(a, c, kc, kv, LawMu{fm.law}, v0);
  return sign * v;
}

}  // namespace viscol::depth_averaged
