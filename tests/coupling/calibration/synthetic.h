#pragma once
// Synthetic calibration data shared by the calibration tests: (I_c, I_v) pairs laid out like a
// shear-cell sweep (paper section 2.4: sets at fixed eta_f, sigma along which U_w varies, so that
// I_v / I_c is constant on each set; one dry set with I_v = 0), restricted to
// I_c in [1e-3, 0.5] and I_v in [1e-5, 1].

#include <cmath>
#include <random>
#include <vector>

#include "coupling/calibration/laws.h"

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
      continue;  // tau_v / (eta_f gamma_dot) needs a fluid
    const double y = evaluate(id, p, x).value;
    s.x.push_back(x);
    s.y.push_back(y * (1 + rel * normal(rng)));
    s.se.push_back(rel * std::abs(y));
  }
  return s;
}

}  // namespace viscol::calibration::testing
