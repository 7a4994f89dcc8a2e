#include "coupling/calibration/laws.h"

#include <cmath>
#include <sstream>

#include "coupling/common/parameters.h"

namespace viscol::calibration
{
namespace
{
constexpr double inf_derivative = HUGE_VAL;
// Eq. 3.1b / Boyer et al. (2011): the Einstein-like coefficient 5/2 of phi_m I_v^0.5.
constexpr double boyer_einstein = 2.5;
// Ge et al. (2023), paper Eq. 2.6: G = 12 (I_v + lambda_St I_c^2) and St = 18 / x.
constexpr double ge_prefactor = 12.0;
constexpr double ge_stokes = 18.0;

// a I / (I + I0) = a / (1 + I0/I), exact at I = 0. Derivatives in I, a and I0.
struct Saturating
{
  double value, d_dI, d_da, d_dI0;
};
inline Saturating saturating(double a, double I0, double I)
{
  const double s = I + I0;
  const double h = I / s;
  return {a * h, a * I0 / (s * s), h, -a * I / (s * s)};
}

// sqrt(I) with its derivative (infinite at 0).
inline void sqrt_d(double I, double& r, double& dr)
{
  r = std::sqrt(I);
  dr = r > 0 ? 0.5 / r : inf_derivative;
}

// Chain rule for a parameter fitted through a positive-combination input, guarding 0*inf.
inline double times(double a, double b)
{
  return (a == 0 || b == 0) ? 0.0 : a * b;
}

using P = ParameterInfo;
constexpr Bound F = Bound::free;
constexpr Bound Pos = Bound::positive;

// Paper values: Table 1 (fits of the paper's data with the literature forms), Eqs. 3.1a, 3.1b,
// 3.2 and the caption of Fig. 11 (f_c, f_v). Tapia's a_mu and a_phi are given as ranges in
// Table 1; the midpoints of the ranges are used. alpha in Eq. 3.5 has no published value: 1.
const std::array<LawInfo, n_laws> registry = {{
    {LawId::jop_mu,
     "jop_mu",
     "mu_1c + delta_mu_c / (1 + I_c0 / I_c)",
     "paper Table 1 row 1; Jop, Forterre & Pouliquen (2006)",
     Quantity::mu_eff,
     Regime::dry,
     "I_c",
     3,
     {P{"mu_1c", 0.265, F, false, "static friction"},
      P{"delta_mu_c", 0.36, F, false, "mu_2c - mu_1c"}, P{"I_c0", 0.35, Pos, false, ""}}},
    {LawId::jop_phi,
     "jop_phi",
     "phi_m / (1 + beta_c I_c)",
     "paper Table 1 row 1; Jop et al. (2006)",
     Quantity::phi_s,
     Regime::dry,
     "I_c",
     2,
     {P{"phi_m", 0.605, Pos, false, ""}, P{"beta_c", 0.25, Pos, false, ""}}},
    {LawId::boyer_mu,
     "boyer_mu",
     "mu_1v + delta_mu_v / (1 + I_v0 / I_v) + I_v + 5/2 phi_m I_v^0.5",
     "paper Table 1 row 2; Boyer, Guazzelli & Pouliquen (2011)",
     Quantity::mu_eff,
     Regime::viscous,
     "I_v",
     4,
     {P{"mu_1v", 0.265, F, false, ""},
      P{"delta_mu_v", 0.36, F, false, "written delta_mu_c in Table 1"},
      P{"I_v0", 0.035, Pos, false, ""},
      P{"phi_m", 0.605, Pos, true, "held at the phi fit's phi_m"}}},
    {LawId::boyer_phi,
     "boyer_phi",
     "phi_m / (1 + beta_v I_v^0.5)",
     "paper Table 1 row 2; Boyer et al. (2011)",
     Quantity::phi_s,
     Regime::viscous,
     "I_v",
     2,
     {P{"phi_m", 0.605, Pos, false, ""}, P{"beta_v", 0.78, Pos, false, ""}}},
    {LawId::trulsson_mu,
     "trulsson_mu",
     "mu_1s + (mu_2s - mu_1s) / (1 + (I_s0 / I_s)^0.5), I_s = I_v + alpha_s I_c",
     "paper Table 1 row 3 (I_s as the paper writes it); Trulsson, Andreotti & Claudin (2012)",
     Quantity::mu_eff,
     Regime::all,
     "I_c, I_v",
     4,
     {P{"mu_1s", 0.265, F, false, ""}, P{"mu_2s", 2.2, F, false, ""},
      P{"I_s0", 0.25, Pos, false, ""},
      P{"alpha_s", 0.03, Pos, false, "Table 1; the text quotes 0.035"}}},
    {LawId::trulsson_phi,
     "trulsson_phi",
     "phi_m / (1 + beta_s1 I_s^0.5), I_s = I_v + alpha_s I_c",
     "paper Table 1 row 3; Trulsson et al. (2012)",
     Quantity::phi_s,
     Regime::all,
     "I_c, I_v",
     3,
     {P{"phi_m", 0.605, Pos, false, ""}, P{"beta_s1", 0.80, Pos, false, ""},
      P{"alpha_s", 0.03, Pos, false, "fitted separately from the mu law's alpha_s"}}},
    {LawId::tapia_mu,
     "tapia_mu",
     "mu_c [1 + a_mu (I_v + alpha_mu I_c^2)^0.5]",
     "paper Table 1 row 4; Tapia, Ichihara, Pouliquen & Guazzelli (2022)",
     Quantity::mu_eff,
     Regime::all,
     "I_c, I_v",
     3,
     {P{"mu_c", 0.265, F, false, ""},
      P{"a_mu", 6.875, Pos, false, "Table 1 range [3.79, 9.96], midpoint"},
      P{"alpha_mu", 0.0088, Pos, false, ""}}},
    {LawId::tapia_phi,
     "tapia_phi",
     "phi_c [1 - a_phi (I_v + alpha_phi I_c^2)^0.5]",
     "paper Table 1 row 4; Tapia et al. (2022)",
     Quantity::phi_s,
     Regime::all,
     "I_c, I_v",
     3,
     {P{"phi_c", 0.605, Pos, false, ""},
      P{"a_phi", 0.335, Pos, false, "Table 1 range [0.25, 0.42], midpoint"},
      P{"alpha_phi", 0.1, Pos, false, ""}}},
    {LawId::ge_mu,
     "ge_mu",
     "mu_c (1 + A G^0.5), A = a_v - delta_a / (1 + c I_v / I_c), G = 12 (I_v + lambda_St I_c^2)",
     "paper Table 1 row 5, Eqs. 2.6-2.8; Ge, Man, Huppert, Hill & Galindo-Torres (2023)",
     Quantity::mu_eff,
     Regime::all,
     "I_c, I_v",
     4,
     {P{"mu_c", 0.265, F, false, ""}, P{"a_v", 4.0, F, false, ""}, P{"delta_a", 3.0, F, false, ""},
      P{"c", 41.0, Pos, false, ""}}},
    {LawId::ge_phi,
     "ge_phi",
     "phi_m / (1 + b_phi G^0.5)",
     "paper Table 1 row 5 (printed phi_m (1 + b_phi G^0.5); the sign cannot be right since phi_s "
     "falls with G in Fig. 5a, see docs/calibration.md); Ge et al. (2023)",
     Quantity::phi_s,
     Regime::all,
     "I_c, I_v",
     2,
     {P{"phi_m", 0.605, Pos, false, ""}, P{"b_phi", 0.188, Pos, false, ""}}},
    {LawId::eq3_1a_mu,
     "eq3_1a_mu",
     "mu_1c + (mu_2c - mu_1c) / (1 + I_c0 / I_c) + mu_3v / (1 + I_v0 / I_v)",
     "paper Eq. 3.1a",
     Quantity::mu_eff,
     Regime::all,
     "I_c, I_v",
     5,
     {P{"mu_1c", 0.265, F, false, ""}, P{"mu_2c", 0.625, F, false, ""},
      P{"I_c0", 0.35, Pos, false, ""}, P{"mu_3v", 1.1, F, false, ""},
      P{"I_v0", 0.05, Pos, false, ""}}},
    {LawId::eq3_1b_mu,
     "eq3_1b_mu",
     "mu_1c + (mu_2c - mu_1c) / (1 + I_c0 / I_c) + I_v + 5/2 phi_m I_v^0.5",
     "paper Eq. 3.1b",
     Quantity::mu_eff,
     Regime::all,
     "I_c, I_v",
     4,
     {P{"mu_1c", 0.265, F, false, ""}, P{"mu_2c", 0.625, F, false, ""},
      P{"I_c0", 0.35, Pos, false, ""},
      P{"phi_m", 0.605, Pos, true, "held at the Eq. 3.2 fit's phi_m"}}},
    {LawId::eq3_2_phi,
     "eq3_2_phi",
     "phi_m / ((1 + beta_c I_c) (1 + beta_v I_v^(0.5 + I_c)))",
     "paper Eq. 3.2",
     Quantity::phi_s,
     Regime::all,
     "I_c, I_v",
     3,
     {P{"phi_m", 0.605, Pos, false, ""}, P{"beta_c", 0.25, Pos, false, ""},
      P{"beta_v", 0.78, Pos, false, ""}}},
    {LawId::eq3_5_fc,
     "eq3_5_fc",
     "tau_c / sigma = f_c(phi_s) (alpha I_c^2 + I_v), f_c = k_c (phi_m - phi_s)^(-n_c)",
     "paper Eq. 3.5a contact part, f_c from the caption of Fig. 11 (1/55, 2.6)",
     Quantity::tau_c_over_sigma,
     Regime::all,
     "phi_s, I_c, I_v",
     4,
     {P{"k_c", 1.0 / 55.0, Pos, false, ""}, P{"n_c", 2.6, Pos, false, ""},
      P{"alpha", 1.0, Pos, false, "no published value"},
      P{"phi_m", 0.605, Pos, true, "held at the Eq. 3.2 fit's phi_m"}}},
    {LawId::eq3_5_fv,
     "eq3_5_fv",
     "tau_v / (eta_f gamma_dot) = f_v(phi_s) = k_v (phi_m - phi_s)^(-n_v)",
     "paper Eq. 3.5a viscous part, f_v from the caption of Fig. 11 (1/15, 2)",
     Quantity::f_v,
     Regime::all,
     "phi_s",
     3,
     {P{"k_v", 1.0 / 15.0, Pos, false, ""}, P{"n_v", 2.0, Pos, false, ""},
      P{"phi_m", 0.605, Pos, true, "held at the Eq. 3.2 fit's phi_m"}}},
    {LawId::eq3_5_mu,
     "eq3_5_mu",
     "f_c(phi_s) alpha I_c^2 + [f_c(phi_s) + f_v(phi_s)] I_v with f_c, f_v as eq3_5_fc, eq3_5_fv",
     "paper Eq. 3.5b",
     Quantity::mu_eff,
     Regime::all,
     "phi_s, I_c, I_v",
     6,
     {P{"k_c", 1.0 / 55.0, Pos, false, ""}, P{"n_c", 2.6, Pos, false, ""},
      P{"alpha", 1.0, Pos, false, "no published value"}, P{"k_v", 1.0 / 15.0, Pos, false, ""},
      P{"n_v", 2.0, Pos, false, ""},
      P{"phi_m", 0.605, Pos, true, "held at the Eq. 3.2 fit's phi_m"}}},
}};

const std::array<LawId, n_laws> law_list = []
{
  std::array<LawId, n_laws> ids{};
  for (std::size_t i = 0; i < n_laws; ++i)
    ids[i] = registry[i].id;
  return ids;
}();

// k (phi_m - phi)^(-n): value and derivatives in k, n, phi_m, phi. Requires phi < phi_m.
struct PowerGap
{
  double value, d_dk, d_dn, d_dphim, d_dphi;
};
inline PowerGap power_gap(double k, double n, double phi_m, double phi)
{
  const double gap = phi_m - phi;
  if (!(gap > 0))
    return {HUGE_VAL, HUGE_VAL, HUGE_VAL, HUGE_VAL, HUGE_VAL};
  const double g = std::pow(gap, -n);
  const double v = k * g;
  return {v, g, -v * std::log(gap), -n * v / gap, n * v / gap};
}

// ---- one function per law family -------------------------------------------------------------

LawValue jop_mu(const ParameterVector& p, const LawInputs& x)
{
  const Saturating s = saturating(p[1], p[2], x.Ic);
  LawValue out;
  out.value = p[0] + s.value;
  out.d_dIc = s.d_dI;
  out.d_dp = {1.0, s.d_da, s.d_dI0};
  return out;
}

// phi_m / (1 + beta J) for an input J with dJ/dIc, dJ/dIv given.
LawValue phi_over(double phi_m, double beta, double J, double dJ_dIc, double dJ_dIv)
{
  const double den = 1 + beta * J;
  LawValue out;
  out.value = phi_m / den;
  const double d_dJ = -phi_m * beta / (den * den);
  out.d_dIc = times(d_dJ, dJ_dIc);
  out.d_dIv = times(d_dJ, dJ_dIv);
  out.d_dp[0] = 1 / den;
  out.d_dp[1] = -phi_m * J / (den * den);
  return out;
}

LawValue boyer_mu(const ParameterVector& p, const LawInputs& x)
{
  const Saturating s = saturating(p[1], p[2], x.Iv);
  double r, dr;
  sqrt_d(x.Iv, r, dr);
  LawValue out;
  out.value = p[0] + s.value + x.Iv + boyer_einstein * p[3] * r;
  out.d_dIv = s.d_dI + 1 + (dr == inf_derivative ? inf_derivative : boyer_einstein * p[3] * dr);
  out.d_dp = {1.0, s.d_da, s.d_dI0, boyer_einstein * r};
  return out;
}

// I_s = I_v + alpha_s I_c, the combination of Table 1 row 3 as the paper writes it.
LawValue trulsson_mu(const ParameterVector& p, const LawInputs& x)
{
  const double Is = x.Iv + p[3] * x.Ic;
  const double r = std::sqrt(Is), r0 = std::sqrt(p[2]);
  const double s = r + r0;
  const double dmu = p[1] - p[0];
  const double h = r / s; // 1 / (1 + sqrt(I_s0 / I_s))
  LawValue out;
  out.value = p[0] + dmu * h;
  const double d_dIs = r > 0 ? dmu * r0 / (s * s) * 0.5 / r : inf_derivative;
  out.d_dIc = times(d_dIs, p[3]);
  out.d_dIv = d_dIs;
  out.d_dp = {1 - h, h, r0 > 0 ? -dmu * r / (s * s) * 0.5 / r0 : 0.0, times(d_dIs, x.Ic)};
  return out;
}

LawValue trulsson_phi(const ParameterVector& p, const LawInputs& x)
{
  const double Is = x.Iv + p[2] * x.Ic;
  double r, dr;
  sqrt_d(Is, r, dr);
  LawValue out = phi_over(p[0], p[1], r, times(dr, p[2]), dr);
  const double d_dr = -p[0] * p[1] / ((1 + p[1] * r) * (1 + p[1] * r));
  out.d_dp[2] = times(times(d_dr, dr), x.Ic);
  return out;
}

// Tapia: scale [1 + sign a (I_v + alpha I_c^2)^0.5], sign = +1 for mu, -1 for phi.
LawValue tapia(const ParameterVector& p, const LawInputs& x, double sign)
{
  const double J = x.Iv + p[2] * x.Ic * x.Ic;
  double r, dr;
  sqrt_d(J, r, dr);
  LawValue out;
  out.value = p[0] * (1 + sign * p[1] * r);
  const double d_dr = sign * p[0] * p[1];
  out.d_dIc = times(times(d_dr, dr), 2 * p[2] * x.Ic);
  out.d_dIv = times(d_dr, dr);
  out.d_dp = {1 + sign * p[1] * r, sign * p[0] * r, times(times(d_dr, dr), x.Ic * x.Ic)};
  return out;
}

LawValue ge_mu(const ParameterVector& p, const LawInputs& x)
{
  double G, dG_dIc, dG_dIv;
  ge_number(x.Ic, x.Iv, G, dG_dIc, dG_dIv);
  double r, dr;
  sqrt_d(G, r, dr);
  // A = a_v - delta_a q, q = I_c / (I_c + c I_v) (q = 1 at I_c = I_v = 0, the inertial limit)
  const double s = x.Ic + p[3] * x.Iv;
  const double q = s > 0 ? x.Ic / s : 1.0;
  const double A = p[1] - p[2] * q;
  const double dq_dIc = s > 0 ? p[3] * x.Iv / (s * s) : 0.0;
  const double dq_dIv = s > 0 ? -p[3] * x.Ic / (s * s) : 0.0;
  const double dq_dc = s > 0 ? -x.Ic * x.Iv / (s * s) : 0.0;
  LawValue out;
  out.value = p[0] * (1 + A * r);
  const double d_dr = p[0] * A;
  const double d_dA = p[0] * r;
  out.d_dIc = times(times(d_dr, dr), dG_dIc) - d_dA * p[2] * dq_dIc;
  out.d_dIv = times(times(d_dr, dr), dG_dIv) - d_dA * p[2] * dq_dIv;
  out.d_dp = {1 + A * r, d_dA, -d_dA * q, -d_dA * p[2] * dq_dc};
  return out;
}

LawValue ge_phi(const ParameterVector& p, const LawInputs& x)
{
  double G, dG_dIc, dG_dIv;
  ge_number(x.Ic, x.Iv, G, dG_dIc, dG_dIv);
  double r, dr;
  sqrt_d(G, r, dr);
  return phi_over(p[0], p[1], r, times(dr, dG_dIc), times(dr, dG_dIv));
}

LawValue eq3_1(const ParameterVector& p, const LawInputs& x, bool variant_a)
{
  const Saturating c = saturating(p[1] - p[0], p[2], x.Ic);
  LawValue out;
  out.value = p[0] + c.value;
  out.d_dIc = c.d_dI;
  out.d_dp[0] = 1 - c.d_da;
  out.d_dp[1] = c.d_da;
  out.d_dp[2] = c.d_dI0;
  if (variant_a)
  {
    const Saturating v = saturating(p[3], p[4], x.Iv);
    out.value += v.value;
    out.d_dIv = v.d_dI;
    out.d_dp[3] = v.d_da;
    out.d_dp[4] = v.d_dI0;
  }
  else
  {
    double r, dr;
    sqrt_d(x.Iv, r, dr);
    out.value += x.Iv + boyer_einstein * p[3] * r;
    out.d_dIv = 1 + (dr == inf_derivative ? inf_derivative : boyer_einstein * p[3] * dr);
    out.d_dp[3] = boyer_einstein * r;
  }
  return out;
}

LawValue eq3_2(const ParameterVector& p, const LawInputs& x)
{
  // phi = phi_m / (A B), A = 1 + beta_c I_c, B = 1 + beta_v I_v^(0.5 + I_c)
  const double A = 1 + p[1] * x.Ic;
  const double e = 0.5 + x.Ic;
  const double w = x.Iv > 0 ? std::pow(x.Iv, e) : 0.0;
  const double B = 1 + p[2] * w;
  LawValue out;
  out.value = p[0] / (A * B);
  const double dB_dIc = x.Iv > 0 ? p[2] * w * std::log(x.Iv) : 0.0;
  const double dB_dIv = x.Iv > 0 ? p[2] * e * w / x.Iv : (e < 1 ? inf_derivative : 0.0);
  out.d_dIc = -out.value * (p[1] / A + dB_dIc / B);
  out.d_dIv = dB_dIv == inf_derivative ? -inf_derivative : -out.value * dB_dIv / B;
  out.d_dp = {1 / (A * B), -out.value * x.Ic / A, -out.value * w / B};
  return out;
}

LawValue eq3_5_fc(const ParameterVector& p, const LawInputs& x)
{
  const PowerGap f = power_gap(p[0], p[1], p[3], x.phi);
  const double J = p[2] * x.Ic * x.Ic + x.Iv;
  LawValue out;
  out.value = f.value * J;
  out.d_dIc = f.value * 2 * p[2] * x.Ic;
  out.d_dIv = f.value;
  out.d_dphi = f.d_dphi * J;
  out.d_dp = {f.d_dk * J, f.d_dn * J, f.value * x.Ic * x.Ic, f.d_dphim * J};
  return out;
}

LawValue eq3_5_fv(const ParameterVector& p, const LawInputs& x)
{
  const PowerGap f = power_gap(p[0], p[1], p[2], x.phi);
  LawValue out;
  out.value = f.value;
  out.d_dphi = f.d_dphi;
  out.d_dp = {f.d_dk, f.d_dn, f.d_dphim};
  return out;
}

LawValue eq3_5_mu(const ParameterVector& p, const LawInputs& x)
{
  const PowerGap fc = power_gap(p[0], p[1], p[5], x.phi);
  const PowerGap fv = power_gap(p[3], p[4], p[5], x.phi);
  const double Ic2 = x.Ic * x.Ic;
  const double wc = p[2] * Ic2 + x.Iv; // multiplies f_c
  LawValue out;
  out.value = fc.value * wc + fv.value * x.Iv;
  out.d_dIc = fc.value * 2 * p[2] * x.Ic;
  out.d_dIv = fc.value + fv.value;
  out.d_dphi = fc.d_dphi * wc + fv.d_dphi * x.Iv;
  out.d_dp = {fc.d_dk * wc,   fc.d_dn * wc,   fc.value * Ic2,
              fv.d_dk * x.Iv, fv.d_dn * x.Iv, fc.d_dphim * wc + fv.d_dphim * x.Iv};
  return out;
}

} // namespace

void lambda_st(double x, double& lambda, double& dlambda_dx)
{
  // lambda = x E / (18 M), E = 1 - exp(-x), M = x - E = x - 1 + exp(-x)  (x = 18 / St).
  // Small x: Taylor series 1/9 - x/54 + x^2/324 - x^3/4860 - x^4/58320 + x^5/244944 (sympy).
  constexpr double x_series = 0.05;
  if (x < x_series)
  {
    lambda = 1.0 / 9 + x * (-1.0 / 54 +
                            x * (1.0 / 324 + x * (-1.0 / 4860 + x * (-1.0 / 58320 + x / 244944))));
    dlambda_dx =
        -1.0 / 54 + x * (2.0 / 324 + x * (-3.0 / 4860 + x * (-4.0 / 58320 + x * 5.0 / 244944)));
    return;
  }
  if (std::isinf(x)) // St = 0 (I_c = 0): lambda = 1/18
  {
    lambda = 1.0 / ge_stokes;
    dlambda_dx = 0;
    return;
  }
  const double E = -std::expm1(-x);
  const double M = x - E;
  lambda = x * E / (ge_stokes * M);
  // d/dx (x E / M) with E' = 1 - E, M' = E
  dlambda_dx = ((E + x * (1 - E)) * M - x * E * E) / (ge_stokes * M * M);
}

void ge_number(double Ic, double Iv, double& G, double& dG_dIc, double& dG_dIv)
{
  // x = 18/St = 18 I_v / I_c^2; d(lambda I_c^2)/dI_c = 2 I_c (lambda - x lambda'),
  // d(lambda I_c^2)/dI_v = 18 lambda' (independent of I_c).
  const double Ic2 = Ic * Ic;
  const double x = Ic2 > 0 ? ge_stokes * Iv / Ic2 : (Iv > 0 ? HUGE_VAL : 0.0);
  double lam, dlam;
  lambda_st(x, lam, dlam);
  G = ge_prefactor * (Iv + lam * Ic2);
  dG_dIc = ge_prefactor * 2 * Ic * (lam - (std::isinf(x) ? 0.0 : x * dlam));
  dG_dIv = ge_prefactor * (1 + ge_stokes * dlam);
}

double ge_factor_A(double a_v, double delta_a, double c, double Ic, double Iv)
{
  const double s = Ic + c * Iv;
  return a_v - delta_a * (s > 0 ? Ic / s : 1.0);
}

const LawInfo& law_info(LawId id)
{
  return registry[static_cast<std::size_t>(id)];
}
const std::array<LawId, n_laws>& all_laws()
{
  return law_list;
}

LawId law_from_name(const std::string& name)
{
  std::ostringstream known;
  for (const LawInfo& info : registry)
  {
    if (name == info.name)
      return info.id;
    known << ' ' << info.name;
  }
  throw InputError("calibration law '" + name + "' unknown; known:" + known.str());
}

ParameterVector paper_parameters(LawId id)
{
  ParameterVector p{};
  const LawInfo& info = law_info(id);
  for (std::size_t i = 0; i < info.n_parameters; ++i)
    p[i] = info.parameters[i].paper_value;
  return p;
}

std::size_t parameter_index(LawId id, const std::string& name)
{
  const LawInfo& info = law_info(id);
  for (std::size_t i = 0; i < info.n_parameters; ++i)
    if (name == info.parameters[i].name)
      return i;
  throw InputError(std::string("calibration law ") + info.name + " has no parameter '" + name +
                   "'");
}

const char* quantity_name(Quantity q)
{
  switch (q)
  {
  case Quantity::mu_eff:
    return "mu_eff";
  case Quantity::phi_s:
    return "phi_s";
  case Quantity::tau_c_over_sigma:
    return "tau_c/sigma";
  case Quantity::f_v:
    return "tau_v/(eta_f gamma_dot)";
  }
  return "?";
}

LawValue evaluate(LawId id, const ParameterVector& p, const LawInputs& x)
{
  switch (id)
  {
  case LawId::jop_mu:
    return jop_mu(p, x);
  case LawId::jop_phi:
    return phi_over(p[0], p[1], x.Ic, 1.0, 0.0);
  case LawId::boyer_mu:
    return boyer_mu(p, x);
  case LawId::boyer_phi:
  {
    double r, dr;
    sqrt_d(x.Iv, r, dr);
    LawValue out = phi_over(p[0], p[1], r, 0.0, 1.0);
    out.d_dIv = dr == inf_derivative ? -inf_derivative : out.d_dIv * dr;
    return out;
  }
  case LawId::trulsson_mu:
    return trulsson_mu(p, x);
  case LawId::trulsson_phi:
    return trulsson_phi(p, x);
  case LawId::tapia_mu:
    return tapia(p, x, +1.0);
  case LawId::tapia_phi:
    return tapia(p, x, -1.0);
  case LawId::ge_mu:
    return ge_mu(p, x);
  case LawId::ge_phi:
    return ge_phi(p, x);
  case LawId::eq3_1a_mu:
    return eq3_1(p, x, true);
  case LawId::eq3_1b_mu:
    return eq3_1(p, x, false);
  case LawId::eq3_2_phi:
    return eq3_2(p, x);
  case LawId::eq3_5_fc:
    return eq3_5_fc(p, x);
  case LawId::eq3_5_fv:
    return eq3_5_fv(p, x);
  case LawId::eq3_5_mu:
    return eq3_5_mu(p, x);
  }
  return {};
}

} // namespace viscol::calibration
