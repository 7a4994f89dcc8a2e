#pragma once
// Synthetic calibration data shared by the calibration tests: (I_c, I_v) pairs laid out like a
// shear-cell sweep (paper section 2.4: sets at fixed eta_f, sigma along which U_w varies, so that
// I_v / I_c is constant on each set; one dry set with I_v = 0), restricted to
// I_c in [1e-3, 0.5] and I_v in [1e-5, 1].

#include <cmath>
#include <random>
#include <vector>

#include "coupling/calibration/laws.h"
#include "coupling/calibration/points.h"

namespace viscol::calibration::testing
{
inline std::vector<LawInputs> sweep_inputs()
{
  // I_v / I_c of each set (0 = dry); 12 shear rates per set, log-spaced in I_c.
  const double ratios[] = {0.0, 1e-4, 1e-3, 1e-2, 0.1, 1.0, 10.0};
  constexpr int n_rates = 12;
  const double Ic_lo = 1e-3, Ic_hi = 0.5;
  std::vector<LawInputs> out;
  for (double r : ratios)
    for (int i = 0; i < n_rates; ++i)
    {
      const double Ic = Ic_lo * std::pow(Ic_hi / Ic_lo, i / double(n_rates - 1));
      const double Iv = r * Ic;
      if (r > 0 && (Iv < 1e-5 || Iv > 1.0))
        continue;
      out.push_back({Ic, Iv, 0.0});
    }
  return out;
}

/// Parameters of the synthetic "truth": the paper's values moved by +10 % (fixed parameters
/// stay at the paper's values), so that no fit starts at the answer.
inline ParameterVector truth(LawId id)
{
  ParameterVector p = paper_parameters(id);
  const LawInfo& info = law_info(id);
  for (std::size_t i = 0; i < info.n_parameters; ++i)
    if (!info.parameters[i].fixed_by_default)
      p[i] *= 1.1;
  return p;
}

/// phi_s for the inputs of the Eq. 3.5 laws: Eq. 3.2 with phi_m = 0.59 (below the 0.605 the
/// Eq. 3.5 laws hold fixed, so that (phi_m - phi_s) stays >= 0.015).
inline double synthetic_phi(double Ic, double Iv)
{
  return evaluate(LawId::eq3_2_phi, {0.59, 0.25, 0.78}, {Ic, Iv, 0}).value;
}

struct Synthetic
{
  std::vector<LawInputs> x;
  std::vector<double> y, se;
};

/// Values of law `id` with parameters p on the sweep, with relative Gaussian noise `rel`
/// (and standard errors rel |y|).
inline Synthetic synthetic(LawId id, const ParameterVector& p, double rel, unsigned seed)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Synthetic s;
  for (LawInputs x : sweep_inputs())
  {
    x.phi = synthetic_phi(x.Ic, x.Iv);
    if (law_info(id).quantity == Quantity::f_v && x.Iv <= 0)
      continue; // tau_v / (eta_f gamma_dot) needs a fluid
    const double y = evaluate(id, p, x).value;
    s.x.push_back(x);
    s.y.push_back(y * (1 + rel * normal(rng)));
    s.se.push_back(rel * std::abs(y));
  }
  return s;
}

/// A full synthetic point table on the sweep: mu_eff from Eq. 3.1a and phi_s from Eq. 3.2 with
/// the paper's parameters, tau_c and tau_v from Eq. 3.5 forms (phi_m 0.62, so that the fits that
/// hold Eq. 3.2's phi_m misfit them somewhat, as real data would), fabric and temperature from
/// the paper's reference lines; every value with relative noise `rel` and its standard error.
/// Controls: d = 2.5 mm, rho_p = 2650 kg/m^3, sigma = 200 Pa, gap 20 d.
inline std::vector<CalibrationPoint> synthetic_points(double rel, unsigned seed)
{
  constexpr double d = 2.5e-3, rho_p = 2650, sigma = 200, gap = 20 * d;
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  auto noisy = [&](double v) { return Measured{v * (1 + rel * normal(rng)), rel * std::abs(v)}; };
  const ParameterVector mu_p = paper_parameters(LawId::eq3_1a_mu);
  const ParameterVector phi_p = paper_parameters(LawId::eq3_2_phi);
  std::vector<CalibrationPoint> out;
  for (const LawInputs& x : sweep_inputs())
  {
    CalibrationPoint p;
    const double gamma_dot = x.Ic * std::sqrt(sigma / rho_p) / d;
    p.sigma = sigma;
    p.U_w = gamma_dot * gap;
    p.eta_f = x.Iv * sigma / gamma_dot;
    p.I_c = {x.Ic, 0.02 * rel * x.Ic};
    p.I_v = {x.Iv, 0.02 * rel * x.Iv};
    const double phi = evaluate(LawId::eq3_2_phi, phi_p, x).value;
    p.mu_eff = noisy(evaluate(LawId::eq3_1a_mu, mu_p, x).value);
    p.phi_s = noisy(phi);
    double G, a, b;
    ge_number(x.Ic, x.Iv, G, a, b);
    p.St = {x.Iv > 0 ? x.Ic * x.Ic / x.Iv : HUGE_VAL, 0.0};
    p.G = {G, 0.0};
    p.A = {ge_factor_A(4.0, 3.0, 41.0, x.Ic, x.Iv), 0.0};
    const LawInputs xp{x.Ic, x.Iv, phi};
    p.tau_c = noisy(sigma * evaluate(LawId::eq3_5_fc, {1.0 / 55, 2.6, 0.5, 0.62}, xp).value);
    p.tau_v = noisy(sigma * x.Iv * evaluate(LawId::eq3_5_fv, {1.0 / 15, 2.0, 0.62}, xp).value);
    const double phi_NR = phi * (1 - std::min(0.9, 2 * x.Ic + x.Iv));
    p.phi_NR = noisy(phi_NR);
    p.Z_c = noisy(6.5 * phi_NR);
    p.T_g = noisy(sigma * x.Ic * x.Ic / 55 * std::pow(0.605 - phi, -0.88));
    p.wall_time = 60.0;
    out.push_back(p);
  }
  return out;
}

} // namespace viscol::calibration::testing
