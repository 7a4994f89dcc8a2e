#include "coupling/calibration/fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <unsupported/Eigen/NonLinearOptimization>

namespace viscol::calibration
{
namespace
{
// A residual that cannot be evaluated (e.g. a trial step that overflows) is replaced by this,
// so that the minimiser rejects the step instead of propagating NaN.
constexpr double bad_residual = 1e100;

// Maps the free parameters q (log p for positive ones) to the full parameter vector.
struct Parametrisation
{
  LawId law;
  ParameterVector base;
  std::vector<std::size_t> free; // registry indices of the free parameters
  std::vector<bool> log_scale;

  ParameterVector full(const Eigen::VectorXd& q) const
  {
    ParameterVector p = base;
    for (std::size_t j = 0; j < free.size(); ++j)
      p[free[j]] = log_scale[j] ? std::exp(q[j]) : q[j];
    return p;
  }
};

// Weighted residuals sqrt(w_i) (f_i - y_i) and their Jacobian in q for Eigen's LM.
struct Residuals
{
  const Parametrisation& map;
  const FitData& data;
  const std::vector<double>& sqrt_w;
  int n_evaluations = 0;

  int inputs() const { return static_cast<int>(map.free.size()); }
  int values() const { return static_cast<int>(data.y.size()); }

  int operator()(const Eigen::VectorXd& q, Eigen::VectorXd& r)
  {
    ++n_evaluations;
    const ParameterVector p = map.full(q);
    for (std::size_t i = 0; i < data.y.size(); ++i)
    {
      const double v = sqrt_w[i] * (evaluate(map.law, p, data.x[i]).value - data.y[i]);
      r[i] = std::isfinite(v) ? v : bad_residual;
    }
    return 0;
  }

  int df(const Eigen::VectorXd& q, Eigen::MatrixXd& J)
  {
    const ParameterVector p = map.full(q);
    for (std::size_t i = 0; i < data.y.size(); ++i)
    {
      const LawValue v = evaluate(map.law, p, data.x[i]);
      for (std::size_t j = 0; j < map.free.size(); ++j)
      {
        const std::size_t k = map.free[j];
        const double d = sqrt_w[i] * v.d_dp[k] * (map.log_scale[j] ? p[k] : 1.0);
        J(i, j) = std::isfinite(d) ? d : 0.0;
      }
    }
    return 0;
  }
};

const char* lm_status_text(int s)
{
  switch (s)
  {
  case Eigen::LevenbergMarquardtSpace::RelativeReductionTooSmall:
    return "relative reduction of the sum of squares below ftol";
  case Eigen::LevenbergMarquardtSpace::RelativeErrorTooSmall:
    return "relative change of the parameters below xtol";
  case Eigen::LevenbergMarquardtSpace::RelativeErrorAndReductionTooSmall:
    return "sum of squares and parameters converged";
  case Eigen::LevenbergMarquardtSpace::CosinusTooSmall:
    return "residuals orthogonal to the Jacobian (gtol)";
  case Eigen::LevenbergMarquardtSpace::TooManyFunctionEvaluation:
    return "too many function evaluations";
  case Eigen::LevenbergMarquardtSpace::FtolTooSmall:
  case Eigen::LevenbergMarquardtSpace::XtolTooSmall:
  case Eigen::LevenbergMarquardtSpace::GtolTooSmall:
    return "tolerance too small: no further improvement possible (at machine precision)";
  case Eigen::LevenbergMarquardtSpace::ImproperInputParameters:
    return "improper input parameters";
  default:
    return "stopped";
  }
}

DataRange range_of(const FitData& data)
{
  DataRange r;
  if (data.x.empty())
    return r;
  r.Ic_min = r.Iv_min = r.phi_min = HUGE_VAL;
  r.Ic_max = r.Iv_max = r.phi_max = -HUGE_VAL;
  for (const LawInputs& x : data.x)
  {
    r.Ic_min = std::min(r.Ic_min, x.Ic), r.Ic_max = std::max(r.Ic_max, x.Ic);
    r.Iv_min = std::min(r.Iv_min, x.Iv), r.Iv_max = std::max(r.Iv_max, x.Iv);
    r.phi_min = std::min(r.phi_min, x.phi), r.phi_max = std::max(r.phi_max, x.phi);
  }
  return r;
}

} // namespace

FitOptions FitOptions::defaults(LawId id)
{
  FitOptions o;
  o.initial = paper_parameters(id);
  const LawInfo& info = law_info(id);
  for (std::size_t i = 0; i < info.n_parameters; ++i)
    o.fixed[i] = info.parameters[i].fixed_by_default;
  return o;
}

const char* status_name(FitStatus s)
{
  switch (s)
  {
  case FitStatus::ok:
    return "ok";
  case FitStatus::not_identifiable:
    return "not identifiable";
  case FitStatus::failed:
    return "failed";
  }
  return "?";
}

namespace
{
// One weighted fit with the given weights (1 / se per point).
FitResult fit_weighted(LawId id, const FitData& data, const FitOptions& options,
                       const std::vector<double>& sqrt_w, bool weighted);

// Effective standard errors sqrt(se_y^2 + sum_j (df/dx_j se_xj)^2) at parameters p.
std::vector<double> effective_se(LawId id, const FitData& data, const ParameterVector& p)
{
  std::vector<double> se(data.y.size());
  for (std::size_t i = 0; i < se.size(); ++i)
  {
    const LawValue v = evaluate(id, p, data.x[i]);
    const LawInputs& e = data.x_se[i];
    double var = data.y_se[i] * data.y_se[i];
    for (const auto& [d, s] :
         {std::pair{v.d_dIc, e.Ic}, std::pair{v.d_dIv, e.Iv}, std::pair{v.d_dphi, e.phi}})
      if (std::isfinite(d) && std::isfinite(s) && s > 0)
        var += d * d * s * s;
    se[i] = std::sqrt(var);
  }
  return se;
}
} // namespace

FitResult fit_law(LawId id, const FitData& data, const FitOptions& options)
{
  const std::size_t n = data.y.size();
  const bool weighted = options.use_weights && !data.y_se.empty() && data.y_se.size() == n &&
                        std::all_of(data.y_se.begin(), data.y_se.end(),
                                    [](double s) { return std::isfinite(s) && s > 0; });
  std::vector<double> sqrt_w(n, 1.0);
  if (weighted)
    for (std::size_t i = 0; i < n; ++i)
      sqrt_w[i] = 1.0 / data.y_se[i];
  FitResult res = fit_weighted(id, data, options, sqrt_w, weighted);
  if (options.use_weights && !data.y_se.empty() && !weighted)
    res.warnings.push_back("unweighted: some points have no standard error");
  if (!weighted || data.x_se.size() != n || !res.ok())
    return res;
  // Effective variance: reweight at the fitted parameters until they settle.
  constexpr int max_passes = 5;
  constexpr double settle = 1e-6; // relative change of every parameter
  FitOptions next = options;
  for (int pass = 1; pass <= max_passes; ++pass)
  {
    // A positive parameter driven to 0 (its log went to -infinity: the data want the term
    // gone) cannot start another fit: keep this one and say so.
    bool degenerate = false;
    for (std::size_t k = 0; k < law_info(id).n_parameters; ++k)
      if (!options.fixed[k] && law_info(id).parameters[k].bound == Bound::positive &&
          !(res.p[k] > 0))
      {
        res.warnings.push_back(std::string("poorly constrained: ") + law_info(id).parameters[k].name +
                               " went to 0 (the data do not support this term); effective-"
                               "variance passes stopped");
        degenerate = true;
      }
    if (degenerate)
      break;
    const std::vector<double> se = effective_se(id, data, res.p);
    for (std::size_t i = 0; i < n; ++i)
      sqrt_w[i] = 1.0 / se[i];
    next.initial = res.p;
    FitResult again = fit_weighted(id, data, next, sqrt_w, true);
    again.n_reweightings = pass;
    again.n_evaluations += res.n_evaluations;
    if (!again.ok())
      return again;
    double change = 0;
    for (std::size_t k = 0; k < law_info(id).n_parameters; ++k)
      change =
          std::max(change, std::abs(again.p[k] - res.p[k]) / std::max(std::abs(res.p[k]), 1e-300));
    res = std::move(again);
    if (change < settle)
      break;
  }
  return res;
}

namespace
{
FitResult fit_weighted(LawId id, const FitData& data, const FitOptions& options,
                       const std::vector<double>& sqrt_w, bool weighted)
{
  const LawInfo& info = law_info(id);
  FitResult res;
  res.law = id;
  res.p = options.initial;
  res.fixed = options.fixed;
  res.n_points = data.y.size();
  res.range = range_of(data);

  Parametrisation map{id, options.initial, {}, {}};
  for (std::size_t i = 0; i < info.n_parameters; ++i)
    if (!options.fixed[i])
    {
      map.free.push_back(i);
      map.log_scale.push_back(info.parameters[i].bound == Bound::positive);
    }
  const std::size_t n = data.y.size(), k = map.free.size();
  res.n_free = k;

  // ---- the data must be able to constrain k parameters -----------------------------------
  if (data.x.size() != n || (!data.y_se.empty() && data.y_se.size() != n) ||
      (!data.x_se.empty() && data.x_se.size() != n))
  {
    res.message = "inputs, values and standard errors differ in length";
    return res;
  }
  if (n <= k)
  {
    res.status = FitStatus::not_identifiable;
    res.message = "too few points: " + std::to_string(n) + " for " + std::to_string(k) +
                  " free parameters (need at least " + std::to_string(k + 1) + ")";
    return res;
  }
  for (std::size_t j = 0; j < k; ++j)
    if (map.log_scale[j] && !(options.initial[map.free[j]] > 0))
    {
      res.message = std::string("initial value of positive parameter ") +
                    info.parameters[map.free[j]].name + " must be > 0";
      return res;
    }

  res.weighted = weighted;

  // ---- Levenberg-Marquardt in q ------------------------------------------------------------
  Eigen::VectorXd q(k);
  for (std::size_t j = 0; j < k; ++j)
  {
    const double p0 = options.initial[map.free[j]];
    q[j] = map.log_scale[j] ? std::log(p0) : p0;
  }
  Residuals functor{map, data, sqrt_w};
  Eigen::LevenbergMarquardt<Residuals> lm(functor);
  lm.parameters.maxfev = options.max_evaluations;
  lm.parameters.ftol = 1e-14;
  lm.parameters.xtol = 1e-14;
  const int status = lm.minimize(q);
  res.n_evaluations = functor.n_evaluations;
  res.message = lm_status_text(status);
  res.p = map.full(q);

  // ---- residuals and goodness of fit -------------------------------------------------------
  res.fitted.resize(n);
  res.residuals.resize(n);
  double ss_res = 0, ss_w = 0, mean = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    res.fitted[i] = evaluate(id, res.p, data.x[i]).value;
    res.residuals[i] = data.y[i] - res.fitted[i];
    ss_res += res.residuals[i] * res.residuals[i];
    ss_w += sqrt_w[i] * sqrt_w[i] * res.residuals[i] * res.residuals[i];
    mean += data.y[i];
  }
  mean /= n;
  double ss_tot = 0;
  for (double y : data.y)
    ss_tot += (y - mean) * (y - mean);
  res.rmse = std::sqrt(ss_res / n);
  res.r2 = ss_tot > 0 ? 1 - ss_res / ss_tot : 0.0;
  res.reduced_chi2 = ss_w / (n - k);
  if (!std::isfinite(ss_w) || ss_w >= bad_residual)
  {
    res.status = FitStatus::failed;
    res.message = std::string("no finite minimum (") + lm_status_text(status) + ")";
    return res;
  }
  if (status == Eigen::LevenbergMarquardtSpace::ImproperInputParameters ||
      status == Eigen::LevenbergMarquardtSpace::TooManyFunctionEvaluation)
  {
    res.status = FitStatus::failed;
    return res;
  }

  // ---- covariance s^2 (J^T W J)^-1 in p, via the SVD of the column-scaled Jacobian -------
  Eigen::MatrixXd J(n, k);
  for (std::size_t i = 0; i < n; ++i)
  {
    const LawValue v = evaluate(id, res.p, data.x[i]);
    for (std::size_t j = 0; j < k; ++j)
      J(i, j) = sqrt_w[i] * v.d_dp[map.free[j]];
  }
  Eigen::VectorXd scale = J.colwise().norm().transpose();
  if (!J.allFinite() || (scale.array() <= 0).any())
  {
    res.status = FitStatus::not_identifiable;
    std::ostringstream m;
    m << "the data do not depend on parameter(s):";
    for (std::size_t j = 0; j < k; ++j)
      if (!(scale[j] > 0) || !std::isfinite(scale[j]))
        m << ' ' << info.parameters[map.free[j]].name;
    res.message = m.str();
    return res;
  }
  const Eigen::MatrixXd Js = J * scale.cwiseInverse().asDiagonal();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Js, Eigen::ComputeThinV);
  const Eigen::VectorXd s = svd.singularValues();
  res.condition_number = s[0] / s[k - 1];
  if (!(s[k - 1] > options.rank_tolerance * s[0]))
  {
    // The right singular vector of the smallest singular value names the degenerate combination.
    const Eigen::VectorXd v = svd.matrixV().col(k - 1);
    std::ostringstream m;
    m << "singular J^T W J (condition " << res.condition_number << "): the data cannot separate";
    for (std::size_t j = 0; j < k; ++j)
      if (std::abs(v[j]) > 0.2)
        m << ' ' << info.parameters[map.free[j]].name;
    res.status = FitStatus::not_identifiable;
    res.message = m.str();
    return res;
  }
  const Eigen::MatrixXd V = svd.matrixV();
  const Eigen::MatrixXd inv_scaled =
      V * s.array().square().inverse().matrix().asDiagonal() * V.transpose();
  const Eigen::MatrixXd cov = res.reduced_chi2 * (scale.cwiseInverse().asDiagonal() * inv_scaled *
                                                  scale.cwiseInverse().asDiagonal());
  res.covariance.resize(k * k);
  for (std::size_t a = 0; a < k; ++a)
    for (std::size_t b = 0; b < k; ++b)
      res.covariance[a * k + b] = cov(a, b);
  for (std::size_t j = 0; j < k; ++j)
  {
    const std::size_t i = map.free[j];
    res.se[i] = std::sqrt(cov(j, j));
    if (res.se[i] > std::abs(res.p[i]))
      res.warnings.push_back(std::string("poorly constrained: ") + info.parameters[i].name +
                             " (se larger than the value)");
  }
  res.status = FitStatus::ok;
  return res;
}

} // namespace

nlohmann::ordered_json law_table_json()
{
  nlohmann::ordered_json table = nlohmann::ordered_json::array();
  for (LawId id : all_laws())
  {
    const LawInfo& info = law_info(id);
    nlohmann::ordered_json e;
    e["name"] = info.name;
    e["formula"] = info.formula;
    e["source"] = info.source;
    e["quantity"] = quantity_name(info.quantity);
    e["inputs"] = info.inputs;
    e["fitted_to"] = info.regime == Regime::dry       ? "dry points"
                     : info.regime == Regime::viscous ? "viscous points"
                                                      : "all points";
    nlohmann::ordered_json prm = nlohmann::ordered_json::array();
    for (std::size_t k = 0; k < info.n_parameters; ++k)
    {
      const ParameterInfo& p = info.parameters[k];
      prm.push_back({{"name", p.name},
                     {"paper_value", p.paper_value},
                     {"bound", p.bound == Bound::positive ? "positive" : "free"},
                     {"fixed_by_default", p.fixed_by_default},
                     {"note", p.note}});
    }
    e["parameters"] = prm;
    table.push_back(e);
  }
  return table;
}

nlohmann::ordered_json to_json(const FitResult& r, bool with_residuals)
{
  const LawInfo& info = law_info(r.law);
  nlohmann::ordered_json j;
  j["law"] = info.name;
  j["formula"] = info.formula;
  j["source"] = info.source;
  j["quantity"] = quantity_name(info.quantity);
  j["inputs"] = info.inputs;
  j["status"] = status_name(r.status);
  j["message"] = r.message;
  if (!r.warnings.empty())
    j["warnings"] = r.warnings;
  nlohmann::ordered_json prm = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < info.n_parameters; ++i)
  {
    nlohmann::ordered_json e;
    e["value"] = r.p[i];
    e["se"] = r.se[i]; // 0 for a held parameter, unless it carries the error of its source
    e["fixed"] = static_cast<bool>(r.fixed[i]);
    e["paper_value"] = info.parameters[i].paper_value;
    prm[info.parameters[i].name] = e;
  }
  j["parameters"] = prm;
  if (r.ok() && r.covariance.size() == r.n_free * r.n_free && r.n_free > 0)
  {
    // The free parameters' covariance s^2 (J^T W J)^-1, in registry order (the se are the roots
    // of its diagonal).
    nlohmann::ordered_json names = nlohmann::ordered_json::array(), rows = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < info.n_parameters; ++i)
      if (!r.fixed[i])
        names.push_back(info.parameters[i].name);
    for (std::size_t a = 0; a < r.n_free; ++a)
    {
      nlohmann::ordered_json row = nlohmann::ordered_json::array();
      for (std::size_t b = 0; b < r.n_free; ++b)
        row.push_back(r.cov(a, b));
      rows.push_back(row);
    }
    j["covariance"] = {{"parameters", names}, {"matrix", rows}};
  }
  j["n_points"] = r.n_points;
  j["n_free"] = r.n_free;
  j["weighted"] = r.weighted;
  j["effective_variance_passes"] = r.n_reweightings;
  j["rmse"] = r.rmse;
  j["r2"] = r.r2;
  j["reduced_chi2"] = r.reduced_chi2;
  j["condition_number"] = r.condition_number;
  j["n_evaluations"] = r.n_evaluations;
  j["validity"] = {{"I_c_min", r.range.Ic_min},    {"I_c_max", r.range.Ic_max},
                   {"I_v_min", r.range.Iv_min},    {"I_v_max", r.range.Iv_max},
                   {"phi_s_min", r.range.phi_min}, {"phi_s_max", r.range.phi_max}};
  if (with_residuals)
    j["residuals"] = r.residuals;
  return j;
}

} // namespace viscol::calibration
