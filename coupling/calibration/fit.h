#pragma once
// Weighted non-linear least squares for one calibration law (laws.h): Levenberg-Marquardt
// (Eigen's unsupported MINPACK port) with the laws' analytic Jacobians, positive parameters
// fitted through their logarithm, parameter standard errors from s^2 (J^T W J)^-1, and a
// rank test that reports a law the data cannot constrain as "not identifiable" instead of
// returning numbers.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "coupling/calibration/laws.h"

namespace viscol::calibration
{
/// The observations one law is fitted to: inputs, measured values and their standard errors.
struct FitData
{
  std::vector<LawInputs> x;
  std::vector<double> y;
  std::vector<double> y_se; // empty, or one per point; used as weights 1/se^2 when all > 0
  /// Optional standard errors of the inputs (empty, or one per point; 0 = exact). When given,
  /// the weights use the effective variance se_y^2 + sum_j (df/dx_j se_xj)^2, re-evaluated at
  /// the fitted parameters and refitted until the parameters settle (Orear 1982).
  std::vector<LawInputs> x_se;
};

struct FitOptions
{
  ParameterVector initial{}; // initial guess (and value of fixed parameters)
  std::array<bool, max_parameters> fixed{};
  bool use_weights = true; // weights 1/se^2 if every point has a finite se > 0
  int max_evaluations = 4000;
  /// Relative singular-value threshold of the column-scaled Jacobian below which the free
  /// parameters are declared not identifiable.
  double rank_tolerance = 1e-9;
  /// The registry's defaults: the paper's values, its fixed parameters held.
  static FitOptions defaults(LawId id);
};

/// The (I_c, I_v, phi_s) box covered by the points a law was fitted to.
struct DataRange
{
  double Ic_min = 0, Ic_max = 0, Iv_min = 0, Iv_max = 0, phi_min = 0, phi_max = 0;
};

enum class FitStatus
{
  ok,
  not_identifiable, // too few points or a (numerically) singular J^T W J
  failed            // the minimiser did not reach a finite minimum
};

struct FitResult
{
  LawId law = LawId::jop_mu;
  FitStatus status = FitStatus::failed;
  std::string message;               // why not ok, or the minimiser's stop reason
  std::vector<std::string> warnings; // e.g. a parameter with se > |value|
  ParameterVector p{}, se{};         // se = 0 for fixed parameters
  std::array<bool, max_parameters> fixed{};
  std::vector<double> fitted, residuals; // f(x_i) and y_i - f(x_i), unweighted
  double rmse = 0, r2 = 0;               // unweighted
  double reduced_chi2 = 0;               // s^2 = sum w r^2 / (n - k)
  std::size_t n_points = 0, n_free = 0;
  int n_evaluations = 0; // residual evaluations, all passes
  bool weighted = false;
  int n_reweightings = 0;      // effective-variance passes (0: inputs taken as exact)
  double condition_number = 0; // of the column-scaled weighted Jacobian
  DataRange range;
  /// Covariance of the free parameters (n_free x n_free, row-major, free parameters in registry
  /// order). Plain storage: the header stays free of Eigen types, whose alignment depends on
  /// the compile flags of the including program.
  std::vector<double> covariance;
  double cov(std::size_t i, std::size_t j) const { return covariance[i * n_free + j]; }
  bool ok() const { return status == FitStatus::ok; }
};

/// Fit law `id` to `data`. Never throws for bad data: a law that cannot be fitted comes back
/// with status not_identifiable or failed and a message saying why.
FitResult fit_law(LawId id, const FitData& data, const FitOptions& options);
inline FitResult fit_law(LawId id, const FitData& data)
{
  return fit_law(id, data, FitOptions::defaults(id));
}

const char* status_name(FitStatus s);
/// The registry as JSON, for reports and documentation: per law its name, formula, source,
/// quantity, inputs, the points it is fitted to, and its parameters (name, paper value, bound,
/// fixed by default, note).
nlohmann::ordered_json law_table_json();
/// The result as JSON: law, formula, status, parameters {name: {value, se, fixed}}, RMSE, R^2,
/// n points, validity range and (optionally) the residuals.
nlohmann::ordered_json to_json(const FitResult& r, bool with_residuals = true);

} // namespace viscol::calibration
