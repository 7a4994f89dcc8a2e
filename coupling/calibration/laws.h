#pragma once
// The rheology laws the calibration fits to shear-cell points (paper Table 1, Eqs. 2.6-2.7,
// 3.1a, 3.1b, 3.2, 3.5), each a small pure function of (parameter vector, inputs) that returns
// the value with its analytic derivatives in the parameters (for the Jacobian of the fit) and in
// the inputs I_c, I_v, phi_s.
//
//   I_c = gamma_dot d / sqrt(sigma / rho_p)   (paper Eq. 1.1a)
//   I_v = eta_f gamma_dot / sigma              (paper Eq. 1.1b)
//
// The registry (law_info) names every law, its formula, its parameters with the paper's values
// (used as defaults and initial guesses) and its inputs, so that reports can list them.
// The continuum solvers reach these kernels through rheology::RheologyLaw (which holds a law of
// this registry with its parameters), never through a copy of the formulas.

#include <array>
#include <cstddef>
#include <string>

namespace viscol::calibration
{
/// Every law the calibration knows. The order is the registry's order.
enum class LawId
{
  jop_mu,       // Table 1 row 1 (Jop et al. 2006), mu_eff(I_c)
  jop_phi,      // Table 1 row 1, phi_s(I_c)
  boyer_mu,     // Table 1 row 2 (Boyer et al. 2011), mu_eff(I_v)
  boyer_phi,    // Table 1 row 2, phi_s(I_v)
  trulsson_mu,  // Table 1 row 3 (Trulsson et al. 2012), mu_eff(I_s), I_s = I_v + alpha_s I_c
  trulsson_phi, // Table 1 row 3, phi_s(I_s)
  tapia_mu,     // Table 1 row 4 (Tapia et al. 2022), mu_eff(I_v + alpha_mu I_c^2)
  tapia_phi,    // Table 1 row 4, phi_s(I_v + alpha_phi I_c^2)
  ge_mu,        // Table 1 row 5 (Ge et al. 2023), mu_eff(A G^0.5), Eqs. 2.6, 2.7
  ge_phi,       // Table 1 row 5, phi_s(G)
  eq3_1a_mu,    // paper Eq. 3.1a, mu_eff(I_c, I_v)
  eq3_1b_mu,    // paper Eq. 3.1b, mu_eff(I_c, I_v)
  eq3_2_phi,    // paper Eq. 3.2, phi_s(I_c, I_v)
  eq3_5_fc,     // paper Eq. 3.5a contact part: tau_c/sigma = f_c(phi_s) (alpha I_c^2 + I_v)
  eq3_5_fv,     // paper Eq. 3.5a viscous part: tau_v/(eta_f gamma_dot) = f_v(phi_s)
  eq3_5_mu      // paper Eq. 3.5b: mu_eff = f_c alpha I_c^2 + (f_c + f_v) I_v
};
inline constexpr std::size_t n_laws = 16;
/// The largest number of parameters of any law (Eq. 3.5b has six).
inline constexpr std::size_t max_parameters = 6;

/// What a law predicts; it selects the measured column a fit compares with.
enum class Quantity
{
  mu_eff,           // tau / sigma
  phi_s,            // bulk solid fraction
  tau_c_over_sigma, // contact shear stress / sigma
  f_v               // tau_v / (eta_f gamma_dot) = tau_v / (sigma I_v)
};

/// Which points the calibration fits a law to (paper section 2.4: the Jop row to dry systems,
/// the Boyer row to systems with I_c < 0.01; all other laws to every point).
enum class Regime
{
  all,
  dry,    // I_v <= dry_Iv_max (FitAllOptions)
  viscous // I_c <= viscous_Ic_max (FitAllOptions)
};

/// How a parameter is kept in bounds during the fit.
enum class Bound
{
  free,    // any real value
  positive // fitted as log(p)
};

struct ParameterInfo
{
  const char* name;
  double paper_value; // the paper's value for its material (default and initial guess)
  Bound bound;
  bool fixed_by_default; // held at its value unless the caller frees it (e.g. phi_m in Boyer mu)
  const char* note;
};

/// The inputs of a law at one point. phi is used only by the Eq. 3.5 laws.
struct LawInputs
{
  double Ic = 0, Iv = 0, phi = 0;
};

/// A law's value with its derivatives in the inputs and in each parameter.
struct LawValue
{
  double value = 0;
  double d_dIc = 0, d_dIv = 0, d_dphi = 0;
  std::array<double, max_parameters> d_dp{};
};

struct LawInfo
{
  LawId id;
  const char* name;    // stable key used in reports, e.g. "eq3_1a_mu"
  const char* formula; // plain text
  const char* source;  // paper equation / table row and original reference
  Quantity quantity;
  Regime regime;
  const char* inputs; // e.g. "I_c, I_v"
  std::size_t n_parameters;
  std::array<ParameterInfo, max_parameters> parameters;
};

using ParameterVector = std::array<double, max_parameters>;

/// The registry entry of a law.
const LawInfo& law_info(LawId id);
/// All laws in registry order.
const std::array<LawId, n_laws>& all_laws();
/// The law with this name (throws InputError with the list of names if there is none).
LawId law_from_name(const std::string& name);
/// The paper's parameter values of a law, in registry order (unused slots are zero).
ParameterVector paper_parameters(LawId id);
/// Index of a parameter by name (throws InputError if the law has none of that name).
std::size_t parameter_index(LawId id, const std::string& name);
const char* quantity_name(Quantity q);

/// Evaluate a law: value, derivatives in (I_c, I_v, phi) and in the parameters p.
/// I_c, I_v >= 0. A derivative that is infinite at a boundary (sqrt at I = 0) is HUGE_VAL.
LawValue evaluate(LawId id, const ParameterVector& p, const LawInputs& x);

/// Ge et al. (2023) granular Stokes-number weight, paper Eq. 2.7 (St = I_c^2 / I_v):
///   lambda_St = (1 - exp(-18/St)) / (18 - St [1 - exp(-18/St)]),
/// finite for all St: 1/9 as St -> infinity (dry), 1/18 as St -> 0 (viscous).
/// Returns lambda and d lambda / d x with x = 18 / St (both accurate for every x >= 0).
void lambda_st(double x, double& lambda, double& dlambda_dx);

/// Ge's length-scale number G = 12 (I_v + lambda_St I_c^2) (paper Eq. 2.6) with its
/// derivatives in I_c and I_v.
void ge_number(double Ic, double Iv, double& G, double& dG_dIc, double& dG_dIv);

/// Ge's factor A = a_v - Delta_a / (1 + c I_v / I_c) (paper Eq. 2.8), written as
/// a_v - Delta_a I_c / (I_c + c I_v) so that I_c = 0 (A = a_v) is exact; I_c = I_v = 0 gives
/// the inertial limit a_v - Delta_a.
double ge_factor_A(double a_v, double delta_a, double c, double Ic, double Iv);

} // namespace viscol::calibration
