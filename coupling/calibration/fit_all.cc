// fit_all(): every law of the registry fitted to a point table, with the JSON report.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "coupling/calibration/points.h"

namespace viscol::calibration
{
namespace
{
// Initial gap between a free phi_m of the Eq. 3.5 laws and the densest point.
constexpr double free_phi_m_margin = 0.005;

bool positive(double v)
{
  return std::isfinite(v) && v > 0;
}

// The rows a law is fitted to and the observation it compares with.
struct Selection
{
  FitData data;
  std::vector<std::size_t> rows;  // index in the point table of each fitted row
  std::size_t n_excluded_phi = 0; // rows with phi_s >= phi_m (Eq. 3.5 laws)
};

Selection select(LawId id, const std::vector<CalibrationPoint>& points, const FitAllOptions& o,
                 double phi_m)
{
  const LawInfo& info = law_info(id);
  const bool needs_phi = info.quantity == Quantity::tau_c_over_sigma ||
                         info.quantity == Quantity::f_v || id == LawId::eq3_5_mu;
  Selection s;
  for (std::size_t row = 0; row < points.size(); ++row)
  {
    const CalibrationPoint& p = points[row];
    if (!p.I_c.has() || !p.I_v.has() || p.I_c.value < 0 || p.I_v.value < 0)
      continue;
    if (info.regime == Regime::dry && p.I_v.value > o.dry_Iv_max)
      continue;
    if (info.regime == Regime::viscous && p.I_c.value > o.viscous_Ic_max)
      continue;
    LawInputs x{p.I_c.value, p.I_v.value, p.phi_s.value};
    if (needs_phi)
    {
      if (!p.phi_s.has())
        continue;
      if (x.phi >= phi_m)
      {
        ++s.n_excluded_phi;
        continue;
      }
    }
    double y = missing, se = missing;
    switch (info.quantity)
    {
    case Quantity::mu_eff:
      y = p.mu_eff.value, se = p.mu_eff.se;
      break;
    case Quantity::phi_s:
      y = p.phi_s.value, se = p.phi_s.se;
      break;
    case Quantity::tau_c_over_sigma:
      if (positive(p.sigma))
        y = p.tau_c.value / p.sigma, se = p.tau_c.se / p.sigma;
      break;
    case Quantity::f_v: // tau_v / (eta_f gamma_dot) = tau_v / (sigma I_v); se of I_v ignored
      if (positive(p.sigma) && x.Iv > 0)
        y = p.tau_v.value / (p.sigma * x.Iv), se = p.tau_v.se / (p.sigma * x.Iv);
      break;
    }
    if (!std::isfinite(y))
      continue;
    s.data.x.push_back(x);
    s.data.y.push_back(y);
    s.data.y_se.push_back(se);
    auto se_or_0 = [](const Measured& m) { return std::isfinite(m.se) && m.se > 0 ? m.se : 0.0; };
    s.data.x_se.push_back({se_or_0(p.I_c), se_or_0(p.I_v), needs_phi ? se_or_0(p.phi_s) : 0.0});
    s.rows.push_back(row);
  }
  return s;
}

nlohmann::ordered_json range_json(const std::vector<CalibrationPoint>& points)
{
  double lo_c = HUGE_VAL, hi_c = -HUGE_VAL, lo_v = HUGE_VAL, hi_v = -HUGE_VAL, lo_v_pos = HUGE_VAL;
  std::size_t n = 0;
  for (const CalibrationPoint& p : points)
    if (p.I_c.has() && p.I_v.has())
    {
      ++n;
      lo_c = std::min(lo_c, p.I_c.value), hi_c = std::max(hi_c, p.I_c.value);
      lo_v = std::min(lo_v, p.I_v.value), hi_v = std::max(hi_v, p.I_v.value);
      if (p.I_v.value > 0)
        lo_v_pos = std::min(lo_v_pos, p.I_v.value);
    }
  nlohmann::ordered_json j;
  j["n_points"] = n;
  if (n)
    j.update({{"I_c_min", lo_c},
              {"I_c_max", hi_c},
              {"I_v_min", lo_v},
              {"I_v_max", hi_v},
              {"I_v_min_positive", std::isfinite(lo_v_pos) ? lo_v_pos : 0.0}});
  return j;
}

std::vector<double> log_grid(double lo, double hi, int n)
{
  std::vector<double> g(n);
  for (int i = 0; i < n; ++i)
    g[i] = lo * std::pow(hi / lo, i / double(n - 1));
  return g;
}

// Decades 10^k spanning [lo, hi], plus 0 (the dry / no-inertia curve).
std::vector<double> decades(double lo, double hi)
{
  std::vector<double> v{0.0};
  if (!(lo > 0) || !(hi >= lo))
    return v;
  for (int k = static_cast<int>(std::floor(std::log10(lo)));
       k <= static_cast<int>(std::ceil(std::log10(hi))); ++k)
    v.push_back(std::pow(10.0, k));
  return v;
}

nlohmann::ordered_json curve(LawId id, const ParameterVector& p, const char* xname,
                             nlohmann::ordered_json fixed, const std::vector<double>& xs,
                             const std::vector<LawInputs>& inputs)
{
  std::vector<double> ys(inputs.size());
  for (std::size_t i = 0; i < inputs.size(); ++i)
    ys[i] = evaluate(id, p, inputs[i]).value;
  nlohmann::ordered_json c;
  c["law"] = law_info(id).name;
  c["x"] = xname;
  c["fixed"] = std::move(fixed);
  c["x_values"] = xs;
  c["y_values"] = ys;
  return c;
}

// Sampled curves of a fitted law over the data range, for the plot script: the script draws
// the fits from these samples and never re-implements a formula.
void add_curves(nlohmann::ordered_json& out, const FitResult& r,
                const nlohmann::ordered_json& range, int n)
{
  if (!r.ok() || !range.contains("I_c_max"))
    return;
  const double ic_hi = std::max(2 * range["I_c_max"].get<double>(), 1e-3);
  const double ic_lo = std::max(0.5 * range["I_c_min"].get<double>(), 1e-5 * ic_hi);
  const double iv_hi = std::max(2 * range["I_v_max"].get<double>(), 1e-6);
  const double iv_lo = std::max(0.5 * range["I_v_min_positive"].get<double>(), 1e-8 * iv_hi);
  const std::vector<double> gc = log_grid(ic_lo, ic_hi, n), gv = log_grid(iv_lo, iv_hi, n);
  const LawInfo& info = law_info(r.law);
  const std::string inputs = info.inputs;
  auto along_Ic = [&](double Iv)
  {
    std::vector<LawInputs> x;
    for (double Ic : gc)
      x.push_back({Ic, Iv, 0});
    out.push_back(curve(r.law, r.p, "I_c", {{"I_v", Iv}}, gc, x));
  };
  auto along_Iv = [&](double Ic)
  {
    std::vector<LawInputs> x;
    for (double Iv : gv)
      x.push_back({Ic, Iv, 0});
    out.push_back(curve(r.law, r.p, "I_v", {{"I_c", Ic}}, gv, x));
  };
  if (inputs == "I_c")
    along_Ic(0.0);
  else if (inputs == "I_v")
    along_Iv(0.0);
  else if (inputs == "I_c, I_v")
  {
    for (double Iv :
         decades(range["I_v_min_positive"].get<double>(), range["I_v_max"].get<double>()))
      along_Ic(Iv);
    for (double Ic : decades(range["I_c_min"].get<double>(), range["I_c_max"].get<double>()))
      along_Iv(Ic);
  }
  if (r.law == LawId::ge_phi || r.law == LawId::ge_mu)
  {
    // With I_c = 0: G = 12 I_v and A = a_v, so phi(G) and mu(A G^0.5) are sampled exactly.
    std::vector<double> xs = log_grid(1e-4, 10.0, n);
    std::vector<LawInputs> x;
    const double a_v = r.law == LawId::ge_mu ? r.p[1] : 1.0;
    if (a_v > 0)
    {
      for (double X : xs)
        x.push_back({0.0, r.law == LawId::ge_phi ? X / 12 : (X / a_v) * (X / a_v) / 12, 0});
      out.push_back(curve(r.law, r.p, r.law == LawId::ge_phi ? "G" : "A_sqrtG",
                          nlohmann::ordered_json::object(), xs, x));
    }
  }
  if (r.law == LawId::eq3_5_fc || r.law == LawId::eq3_5_fv)
  {
    // f_c(phi) = (tau_c / sigma) at alpha I_c^2 + I_v = 1; f_v(phi) directly.
    const double phi_m = r.law == LawId::eq3_5_fc ? r.p[3] : r.p[2];
    std::vector<double> xs;
    std::vector<LawInputs> x;
    for (int i = 0; i < n; ++i)
    {
      const double phi = 0.35 + (phi_m - 0.005 - 0.35) * i / double(n - 1);
      xs.push_back(phi);
      x.push_back({0.0, 1.0, phi});
    }
    out.push_back(curve(r.law, r.p, "phi_s", {{"I_c", 0.0}, {"I_v", 1.0}}, xs, x));
  }
}

// Eq. 3.1a/3.1b with the inertial part (parameters 0-2: mu_1c, mu_2c, I_c0) held at the Jop
// fit of the dry cells (`jop`: mu_1c, delta_mu_c, I_c0), the fluid part refitted. Replaces `r`
// when that was asked for (or, automatic, needed) and could be done; `note` says what was done
// and why, for the report; a dry fit asked for or needed but not done is also a warning of `r`.
void inertial_part_from_dry_fit(LawId id, const FitData& data, const FitOptions& fo,
                                const FitAllOptions& o, const FitResult& jop, FitResult& r,
                                nlohmann::ordered_json& note)
{
  using IP = FitAllOptions::InertialPart;
  for (const std::string& h : o.held)
    if (h == "mu_1c" || h == "mu_2c" || h == "I_c0")
    {
      note = {{"from", "joint fit"}, {"reason", h + " held (calibrate/hold)"}};
      return;
    }
  const bool runaway = r.ok() && r.p[2] > o.saturation_factor * r.range.Ic_max;
  std::string reason;
  if (o.inertial_part == IP::dry_fit)
    reason = "asked for (calibrate/inertial_part = dry_fit)";
  else if (o.inertial_part == IP::automatic && !r.ok())
    reason = std::string("the joint fit is ") + status_name(r.status);
  else if (o.inertial_part == IP::automatic && runaway)
  {
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "the joint fit's saturation runs past the data (I_c0 %.3g > %.3g x the largest "
                  "fitted I_c %.3g; mu_2c %.3g): only (mu_2c - mu_1c) / I_c0 = %.3g is set by "
                  "the points",
                  r.p[2], o.saturation_factor, r.range.Ic_max, r.p[1],
                  (r.p[1] - r.p[0]) / r.p[2]);
    reason = buf;
  }
  else
  {
    note = {{"from", "joint fit"}};
    return;
  }
  const bool jop_sane = jop.ok() && jop.n_free == 3 && jop.p[2] <= o.saturation_factor * jop.range.Ic_max;
  if (!jop_sane)
  {
    note = {{"from", "joint fit"},
            {"reason", reason + "; but the dry cells' jop_mu fit is " +
                           (jop.ok() ? std::string("itself unsaturated") : status_name(jop.status)) +
                           ", so the joint fit is kept"}};
    r.warnings.push_back("inertial part: " + note["reason"].get<std::string>());
    return;
  }
  FitOptions f = fo;
  f.initial[0] = jop.p[0];
  f.initial[1] = jop.p[0] + jop.p[1];
  f.initial[2] = jop.p[2];
  f.fixed[0] = f.fixed[1] = f.fixed[2] = true;
  FitResult held = fit_law(id, data, f);
  if (!held.ok())
  {
    note = {{"from", "joint fit"},
            {"reason", reason + "; the fit with the dry part held is " + status_name(held.status) +
                           " (" + held.message + "), so the joint fit is kept"}};
    r.warnings.push_back("inertial part: " + note["reason"].get<std::string>());
    return;
  }
  // The held parameters carry the dry fit's errors (mu_2c = mu_1c + delta_mu_c); the fluid
  // part's errors are conditional on them.
  held.se[0] = jop.se[0];
  held.se[1] = std::sqrt(std::max(0.0, jop.cov(0, 0) + jop.cov(1, 1) + 2 * jop.cov(0, 1)));
  held.se[2] = jop.se[2];
  held.warnings.push_back("inertial part (mu_1c, mu_2c, I_c0) held at the dry cells' jop_mu fit: " +
                          reason);
  note = {{"from", "jop_mu (dry cells)"},
          {"reason", reason},
          {"joint_fit",
           {{"status", status_name(r.status)},
            {"mu_1c", r.p[0]},
            {"mu_2c", r.p[1]},
            {"I_c0", r.p[2]},
            {"rmse", r.rmse}}},
          {"note", "the held parameters' se are the dry fit's; those of the fluid part are "
                   "conditional on them"}};
  r = std::move(held);
}

// The chosen law's parameter covariance, block-diagonal over the fits it comes from, under the
// names rheology.json uses: the inertial part (mu_1c, mu_2c, I_c0) from the dry cells' jop_mu
// fit when `jop` is given (mu_2c = mu_1c + delta_mu_c: C' = A C A^T), the friction fit's free
// parameters, Eq. 3.2's free parameters. Held parameters are exact and not listed.
nlohmann::ordered_json chosen_covariance(const FitResult& rm, const FitResult& rp, const FitResult* jop)
{
  std::vector<std::string> names;
  std::vector<Eigen::MatrixXd> blocks;
  if (jop)
  {
    Eigen::Matrix3d C, A;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        C(a, b) = jop->cov(a, b);
    A << 1, 0, 0, 1, 1, 0, 0, 0, 1;
    names.insert(names.end(), {"mu_1c", "mu_2c", "I_c0"});
    blocks.push_back(A * C * A.transpose());
  }
  for (const FitResult* r : {&rm, &rp})
  {
    const LawInfo& info = law_info(r->law);
    Eigen::MatrixXd C(r->n_free, r->n_free);
    std::size_t a = 0;
    for (std::size_t i = 0; i < info.n_parameters; ++i)
      if (!r->fixed[i])
      {
        names.push_back(info.parameters[i].name);
        for (std::size_t b = 0; b < r->n_free; ++b)
          C(a, b) = r->cov(a, b);
        ++a;
      }
    blocks.push_back(C);
  }
  const std::size_t n = names.size();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);
  std::size_t at = 0;
  for (const Eigen::MatrixXd& B : blocks)
  {
    M.block(at, at, B.rows(), B.cols()) = B;
    at += B.rows();
  }
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (std::size_t a = 0; a < n; ++a)
  {
    nlohmann::ordered_json row = nlohmann::ordered_json::array();
    for (std::size_t b = 0; b < n; ++b)
      row.push_back(M(a, b));
    rows.push_back(row);
  }
  return {{"parameters", names},
          {"matrix", rows},
          {"note", std::string("s^2 (J^T W J)^-1 of each fit, block-diagonal: ") +
                       (jop ? "the inertial part (mu_1c, mu_2c, I_c0) from the dry cells' jop_mu fit "
                              "(mu_2c = mu_1c + delta_mu_c), the fluid part's conditional on it, "
                            : "the friction law's fit, ") +
                       "Eq. 3.2's fit; no covariance between the separate fits; held parameters "
                       "are exact and not listed"}};
}

} // namespace

FitReport fit_all(const std::vector<CalibrationPoint>& points, const FitAllOptions& o)
{
  FitReport report;
  report.results.resize(n_laws);
  nlohmann::ordered_json& j = report.json;
  j["kind"] = "viscol calibration report";
  j["data_range"] = range_json(points);
  j["selection"] = {{"dry_I_v_max", o.dry_Iv_max},
                    {"viscous_I_c_max", o.viscous_Ic_max},
                    {"weighted", o.use_weights},
                    {"input_errors", o.input_errors}};

  // phi laws first: their phi_m is held by the mu laws that contain phi_m.
  const LawId order_first[] = {LawId::jop_phi, LawId::boyer_phi, LawId::eq3_2_phi};
  std::vector<LawId> order(std::begin(order_first), std::end(order_first));
  for (LawId id : all_laws())
    if (std::find(order.begin(), order.end(), id) == order.end())
      order.push_back(id);

  auto phi_m_of = [&](LawId phi_law)
  {
    const FitResult& r = report.results[static_cast<std::size_t>(phi_law)];
    return r.ok() ? r.p[0] : paper_parameters(phi_law)[0];
  };
  nlohmann::ordered_json laws = nlohmann::ordered_json::object();
  for (LawId id : order)
  {
    FitOptions fo = FitOptions::defaults(id);
    fo.use_weights = o.use_weights;
    double phi_m = HUGE_VAL;
    std::string phi_m_from;
    const LawInfo& info = law_info(id);
    for (std::size_t k = 0; k < info.n_parameters; ++k)
      for (const std::string& h : o.held)
        if (h == info.parameters[k].name)
          fo.fixed[k] = true;  // fo.initial holds the paper's value
    for (std::size_t k = 0; k < info.n_parameters; ++k)
      if (std::string(info.parameters[k].name) == "phi_m" && fo.fixed[k])
      {
        const LawId src = id == LawId::boyer_mu ? LawId::boyer_phi : LawId::eq3_2_phi;
        fo.initial[k] = phi_m = phi_m_of(src);
        phi_m_from = law_info(src).name;
        const bool eq3_5 = id == LawId::eq3_5_fc || id == LawId::eq3_5_fv || id == LawId::eq3_5_mu;
        if (eq3_5 && o.free_phi_m_eq3_5)
        {
          double phi_max = 0;
          for (const CalibrationPoint& p : points)
            if (p.phi_s.has())
              phi_max = std::max(phi_max, p.phi_s.value);
          fo.fixed[k] = false;
          fo.initial[k] = phi_m = std::max(phi_m, phi_max + free_phi_m_margin);
          phi_m_from = "fitted";
        }
      }
    // A free phi_m starts above every point: no point is excluded for phi_s >= phi_m.
    const Selection s = select(id, points, o, phi_m_from == "fitted" ? HUGE_VAL : phi_m);
    FitData data = s.data;
    if (!o.input_errors)
      data.x_se.clear();
    FitResult r = fit_law(id, data, fo);
    nlohmann::ordered_json inertial;
    if (id == LawId::eq3_1a_mu || id == LawId::eq3_1b_mu) // after jop_mu (registry order)
      inertial_part_from_dry_fit(id, data, fo, o, report.results[static_cast<std::size_t>(LawId::jop_mu)],
                                 r, inertial);
    nlohmann::ordered_json lj = to_json(r, o.with_residuals);
    if (!inertial.is_null())
      lj["inertial_part"] = inertial;
    lj["regime"] = info.regime == Regime::dry       ? "dry"
                   : info.regime == Regime::viscous ? "viscous"
                                                    : "all";
    if (!phi_m_from.empty())
      lj["phi_m_from"] = phi_m_from;
    if (o.with_residuals)
      lj["rows"] = s.rows;
    if (s.n_excluded_phi)
      lj["n_excluded_phi_above_phi_m"] = s.n_excluded_phi;
    laws[info.name] = lj;
    report.results[static_cast<std::size_t>(id)] = std::move(r);
  }
  // registry order in the JSON
  nlohmann::ordered_json ordered = nlohmann::ordered_json::object();
  for (LawId id : all_laws())
    ordered[law_info(id).name] = laws[law_info(id).name];
  j["laws"] = ordered;

  // ---- the chosen law, with exactly the names RheologyLaw reads -------------------------
  const LawId mu_law = o.chosen_mu == LawId::eq3_1b_mu ? LawId::eq3_1b_mu : LawId::eq3_1a_mu;
  const FitResult& rm = report.results[static_cast<std::size_t>(mu_law)];
  const FitResult& rp = report.results[static_cast<std::size_t>(LawId::eq3_2_phi)];
  nlohmann::ordered_json chosen;
  chosen["mu_law"] = law_info(mu_law).name;
  chosen["phi_law"] = law_info(LawId::eq3_2_phi).name;
  report.chosen_ok = rm.ok() && rp.ok();
  chosen["status"] = report.chosen_ok ? "ok" : "not identifiable";
  if (laws[law_info(mu_law).name].contains("inertial_part"))
    chosen["inertial_part"] = laws[law_info(mu_law).name]["inertial_part"];
  if (!report.chosen_ok)
  {
    chosen["message"] = std::string(law_info(mu_law).name) + ": " + status_name(rm.status) + " (" +
                        rm.message + "); eq3_2_phi: " + status_name(rp.status) + " (" + rp.message +
                        ")";
  }
  else
  {
    nlohmann::ordered_json prm, se;
    for (const FitResult* r : {&rm, &rp})
    {
      const LawInfo& info = law_info(r->law);
      for (std::size_t k = 0; k < info.n_parameters; ++k)
      {
        if (r == &rm && std::string(info.parameters[k].name) == "phi_m")
          continue; // Eq. 3.1b holds Eq. 3.2's phi_m
        prm[info.parameters[k].name] = r->p[k];
        se[info.parameters[k].name] = r->se[k];
      }
    }
    chosen["parameters"] = prm;
    chosen["standard_errors"] = se;
    const bool inertial_from_jop = chosen.contains("inertial_part") &&
                                   chosen["inertial_part"].value("from", "joint fit") != "joint fit";
    chosen["covariance"] = chosen_covariance(
        rm, rp, inertial_from_jop ? &report.results[static_cast<std::size_t>(LawId::jop_mu)] : nullptr);
    chosen["validity"] = {{"I_c_min", std::max(rm.range.Ic_min, rp.range.Ic_min)},
                          {"I_c_max", std::min(rm.range.Ic_max, rp.range.Ic_max)},
                          {"I_v_min", std::max(rm.range.Iv_min, rp.range.Iv_min)},
                          {"I_v_max", std::min(rm.range.Iv_max, rp.range.Iv_max)}};
  }
  j["chosen"] = chosen;

  nlohmann::ordered_json curves = nlohmann::ordered_json::array();
  for (const FitResult& r : report.results)
    add_curves(curves, r, j["data_range"], std::max(o.curve_samples, 2));
  j["curves"] = curves;
  return report;
}

} // namespace viscol::calibration
