#include "coupling/collapse/compare.h"

#include "coupling/common/parameters.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace viscol
{
using Json = nlohmann::ordered_json;

double interpolate(const std::vector<double>& x, const std::vector<double>& y, double xi)
{
  if (x.empty())
    return 0;
  if (xi <= x.front())
    return y.front();
  if (xi >= x.back())
    return y.back();
  const auto it = std::upper_bound(x.begin(), x.end(), xi);
  const std::size_t i = static_cast<std::size_t>(it - x.begin());
  const double w = (xi - x[i - 1]) / (x[i] - x[i - 1]);
  return (1 - w) * y[i - 1] + w * y[i];
}

namespace
{
std::vector<double> doubles(const Json& j)
{
  std::vector<double> v;
  if (j.is_array())
    for (const auto& e : j)
      v.push_back(e.get<double>());
  return v;
}

const Json& metrics_of(const CollapseRun& r) { return r.summary["results"]["metrics"]; }

Json not_estimated_json(const std::string& reason) { return {{"method", "not estimated"}, {"reason", reason}}; }

double number(const Json& j, const char* key)
{
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : std::nan("");
}

// Wall time of a run: the models report it under different names.
double wall_time(const Json& results)
{
  for (const char* k : {"wall_time", "wall_time_s"})
    if (results.contains(k) && results[k].is_number())
      return results[k].get<double>();
  if (results.contains("solver"))
    for (const char* k : {"wall_time_s", "wall_seconds"})
      if (results["solver"].contains(k) && results["solver"][k].is_number())
        return results["solver"][k].get<double>();
  return std::nan("");
}

// h(x) of a final profile, with h = 0 beyond its last sample.
double profile_at(const std::vector<double>& x, const std::vector<double>& h, double xi)
{
  if (x.empty() || xi > x.back() || xi < x.front())
    return 0;
  return interpolate(x, h, xi);
}
const Json& uncertainty_of(const CollapseRun& r)
{
  static const Json none;
  const Json& res = r.summary.contains("results") ? r.summary["results"] : none;
  return res.is_object() && res.contains("uncertainty") ? res["uncertainty"] : none;
}

// A DEM collapse's packing ensemble (dem_collapse/seeds >= 2): results/ensemble, else null.
const Json& packing_ensemble_of(const CollapseRun& r)
{
  static const Json none;
  const Json& res = r.summary.contains("results") ? r.summary["results"] : none;
  if (!res.is_object() || !res.contains("ensemble"))
    return none;
  const Json& e = res["ensemble"];
  return e.is_object() && e.value("n_packings", 0) >= 2 ? e : none;
}

// One statistic of the packing ensemble (mean, standard_deviation, standard_error); NaN if absent.
double ensemble_number(const CollapseRun& r, const char* key, const char* stat)
{
  const Json& e = packing_ensemble_of(r);
  if (e.is_null() || !e.contains(key) || !e[key].is_object())
    return std::nan("");
  return number(e[key], stat);
}

// A run's value of runout_m, final_height_m, relative_runout, repose_angle_deg: the packing
// ensemble's mean where there is one (its profiles and fronts stay the first packing's).
double metric(const CollapseRun& r, const char* key)
{
  const double mean = ensemble_number(r, key, "mean");
  return std::isfinite(mean) ? mean : number(metrics_of(r), key);
}

bool has_ensemble(const CollapseRun& r)
{
  const Json& u = uncertainty_of(r);
  return u.is_object() && u.value("method", "") == "calibration ensemble" && u.contains("runout_m");
}

// The setting of a run that decides its law or its column: equal runs share the same text.
std::string setting(const CollapseRun& r, const char* section, const char* key)
{
  if (!r.summary.contains("parameters") || !r.summary["parameters"].contains(section))
    return "";
  const Json& s = r.summary["parameters"][section];
  return s.contains(key) ? s[key].dump() : "";
}

constexpr const char* band_metrics[] = {"runout_m", "repose_angle_deg", "final_height_m"};
}  // namespace

Json run_uncertainty(const CollapseRun& run, const std::vector<CollapseRun>& runs, bool linearised)
{
  if (has_ensemble(run))
  {
    const Json& u = uncertainty_of(run);
    Json out;
    out["method"] = "calibration ensemble";
    out["description"] = "the run's own ensemble of " + std::to_string(u.value("n", 0)) +
                         " laws drawn from the fitted parameters' distribution (" +
                         u["draw"].value("distribution", std::string("?")) +
                         "); band: 16th-84th percentile of the members";
    out["n"] = u.value("n", 0);
    for (const char* k : band_metrics)
      out[k] = {{"value", u[k]["value"]}, {"mean", u[k]["mean"]}, {"low", u[k]["low"]}, {"high", u[k]["high"]}};
    return out;
  }
  if (run.model == "dem" && !packing_ensemble_of(run).is_null())
  {
    const Json& e = packing_ensemble_of(run);
    Json out;
    out["method"] = "packing ensemble";
    out["n"] = e.value("n_packings", 0);
    out["description"] = "the DEM collapse over " + std::to_string(e.value("n_packings", 0)) +
                         " random packings (dem_collapse/seeds): value = their mean, band = mean "
                         "+- its standard error (sd / sqrt(N)); standard_deviation is one "
                         "packing's scatter";
    for (const char* k : band_metrics)
    {
      const double mean = ensemble_number(run, k, "mean"), se = ensemble_number(run, k, "standard_error");
      if (!std::isfinite(mean) || !std::isfinite(se))
        continue;
      out[k] = {{"value", mean}, {"mean", mean}, {"low", mean - se}, {"high", mean + se},
                {"standard_deviation", ensemble_number(run, k, "standard_deviation")},
                {"standard_error", se}};
    }
    return out;
  }
  if (run.model == "dem")
    return not_estimated_json("the DEM collapse's packing scatter is not sampled here (one packing): its value "
                              "alone");
  if (run.model == "mu-i-2d")
  {
    if (!linearised)
      return not_estimated_json("the 2-D model runs no calibration ensemble (compare/uncertainty_2d = none)");
    for (const CollapseRun& da : runs)
      if (da.model == "depth-averaged" && has_ensemble(da) &&
          setting(da, "collapse", "rheology") == setting(run, "collapse", "rheology") &&
          setting(da, "collapse", "rheology_law") == setting(run, "collapse", "rheology_law") &&
          setting(da, "column", "length") == setting(run, "column", "length") &&
          setting(da, "column", "height") == setting(run, "column", "height"))
      {
        const Json& u = uncertainty_of(da);
        const Json& m = metrics_of(run);
        Json out;
        out["method"] = "linearised from the depth-averaged ensemble";
        out["description"] =
            "no 2-D member is run: the depth-averaged ensemble of the same law and column (" + da.label +
            ", " + std::to_string(u.value("n", 0)) +
            " laws) carried over to the 2-D value by its relative offsets (low/value, high/value), "
            "for runout and H_inf; assumes the 2-D model responds to the law's parameters as the "
            "depth-averaged one does (two members checked: docs/closed_loop.md)";
        out["n"] = u.value("n", 0);
        out["from"] = da.label;
        for (const char* k : {"runout_m", "final_height_m"})
        {
          const double v = number(m, k), dv = u[k]["value"].get<double>();
          out[k] = {{"value", v},
                    {"low", v * u[k]["low"].get<double>() / dv},
                    {"high", v * u[k]["high"].get<double>() / dv}};
        }
        out["not_estimated"] = {
            {"repose_angle_deg",
             "the 2-D angle does not follow the depth-averaged one across the ensemble's laws (it "
             "moved 1 deg where the depth-averaged moved 0.1: docs/closed_loop.md); its value alone"}};
        return out;
      }
    return not_estimated_json("the 2-D model runs no calibration ensemble, and no depth-averaged ensemble of "
                              "the same law and column is in this comparison");
  }
  const Json& u = uncertainty_of(run);
  return not_estimated_json(u.is_object() && u.contains("reason") ? u["reason"].get<std::string>()
                                                                  : std::string("the run has no calibration ensemble"));
}

Verdict judge_target(double value, double limit, double low, double high)
{
  if (!std::isfinite(value))
    return Verdict::missed;
  if (!std::isfinite(low) || !std::isfinite(high))
    return std::abs(value) <= limit ? Verdict::met : Verdict::missed;
  if (low > high)
    std::swap(low, high);
  if (low >= -limit && high <= limit)
    return Verdict::met;
  if (high < -limit || low > limit)
    return Verdict::missed;
  return Verdict::not_resolved;
}

const char* verdict_name(Verdict v)
{
  switch (v)
  {
    case Verdict::met:
      return "met";
    case Verdict::missed:
      return "missed";
    case Verdict::not_resolved:
      return "not resolved";
  }
  return "?";
}

CollapseRun read_collapse_run(const std::string& directory)
{
  const std::string file = directory + "/summary.json";
  std::ifstream in(file);
  if (!in)
    throw InputError(file + ": cannot open (is " + directory + " a collapse output folder?)");
  CollapseRun r;
  try
  {
    in >> r.summary;
  }
  catch (const std::exception&)
  {
    throw InputError(file + ": not valid JSON");
  }
  if (!r.summary.contains("results") || !r.summary["results"].contains("metrics"))
    throw InputError(file + ": not a collapse summary (no results/metrics)");
  r.label = directory;
  while (r.label.size() > 1 && r.label.back() == '/')
    r.label.pop_back();
  r.label = r.label.substr(r.label.find_last_of('/') + 1);
  const auto& p = r.summary["parameters"];
  r.model = p.contains("collapse") ? p["collapse"]["model"].get<std::string>() : "unknown";
  return r;
}

Json compare_runs(const std::vector<CollapseRun>& runs, const ComparisonSettings& settings)
{
  if (runs.empty())
    throw InputError("compare/runs: no runs to compare");
  std::size_t ref = runs.size();
  for (std::size_t i = 0; i < runs.size() && ref == runs.size(); ++i)
    if (runs[i].label == settings.reference)
      ref = i;
  for (std::size_t i = 0; i < runs.size() && ref == runs.size(); ++i)
    if (runs[i].model == settings.reference)
      ref = i;
  if (ref == runs.size())
    ref = 0;  // documented fallback: the first run

  const auto& R = runs[ref];
  const auto& rm = metrics_of(R);
  const auto& column = R.summary["parameters"]["column"];
  const double L0 = column["length"].get<double>(), H0 = column["height"].get<double>();
  const auto rx = doubles(rm["final_profile"]["x_m"]), rh = doubles(rm["final_profile"]["h_m"]);
  const auto rt = doubles(rm["front"]["time_s"]), rf = doubles(rm["front"]["x_f_m"]);

  Json out;
  out["reference"] = R.label;
  out["reference_model"] = R.model;
  out["column"] = {{"L0", L0}, {"H0", H0}};
  Json table = Json::array();
  for (const auto& run : runs)
  {
    const auto& m = metrics_of(run);
    Json row;
    row["label"] = run.label;
    row["model"] = run.model;
    row["runout"] = metric(run, "runout_m");
    row["final_height"] = metric(run, "final_height_m");
    for (const char* k : {"relative_runout", "repose_angle_deg"})
      row[k] = metric(run, k);
    row["max_volume_error"] = number(m, "max_volume_error");
    row["wall_time"] = wall_time(run.summary["results"]);
    const double ref_runout = metric(R, "runout_m"), ref_height = metric(R, "final_height_m"),
                 ref_angle = metric(R, "repose_angle_deg");
    row["runout_difference"] = (row["runout"].get<double>() - ref_runout) / ref_runout;
    row["final_height_difference"] = (row["final_height"].get<double>() - ref_height) / ref_height;
    row["repose_angle_difference_deg"] = row["repose_angle_deg"].get<double>() - ref_angle;

    // Deposit profile difference on a common grid.
    const auto x = doubles(m["final_profile"]["x_m"]), h = doubles(m["final_profile"]["h_m"]);
    const double X = 1.1 * std::max(x.empty() ? 0.0 : x.back(), rx.empty() ? 0.0 : rx.back());
    const int n = 2000;
    double l1 = 0, mx = 0;
    for (int i = 0; i < n; ++i)
    {
      const double xi = (i + 0.5) * X / n;
      const double d = std::abs(profile_at(x, h, xi) - profile_at(rx, rh, xi));
      l1 += d / n;
      mx = std::max(mx, d);
    }
    row["profile_l1"] = l1 / H0;
    row["profile_max"] = mx / H0;

    // Front x_f(t) difference at the reference's times.
    const auto t = doubles(m["front"]["time_s"]), f = doubles(m["front"]["x_f_m"]);
    double s2 = 0, fmax = 0;
    int count = 0;
    for (std::size_t i = 0; i < rt.size() && !t.empty(); ++i)
      if (rt[i] >= t.front() && rt[i] <= t.back())
      {
        const double d = interpolate(t, f, rt[i]) - rf[i];
        s2 += d * d;
        fmax = std::max(fmax, std::abs(d));
        ++count;
      }
    row["front_rms"] = count ? std::sqrt(s2 / count) / L0 : std::nan("");
    row["front_max"] = count ? fmax / L0 : std::nan("");
    if (settings.compare_with_experiment)
      row["repose_angle_vs_experiment_deg"] =
          row["repose_angle_deg"].get<double>() - settings.experiment_repose_angle_deg;

    // The calibration band, and the differences' bands against the reference's value.
    Json u = run_uncertainty(run, runs, settings.linearised_2d_uncertainty);
    // The difference's band: the run's band against the reference's value, widened (in
    // quadrature, each side) by the reference's standard error where the reference is a DEM
    // packing ensemble (with_reference); the reference against itself has none.
    const bool is_reference = &run == &R;
    const auto band = [&](const char* into, const char* k, double ref_value, bool relative,
                          bool with_reference) {
      const double se = with_reference && !is_reference ? ensemble_number(R, k, "standard_error")
                                                        : std::nan("");
      const bool own = u.contains(k) && u[k].contains("low");
      if (!own && !std::isfinite(se))
        return;
      const double v = metric(run, k);
      double lo = own ? u[k]["low"].get<double>() : v, hi = own ? u[k]["high"].get<double>() : v;
      if (std::isfinite(se))
      {
        lo = v - std::hypot(v - lo, se);
        hi = v + std::hypot(hi - v, se);
      }
      u[into] = relative ? Json{{"low", (lo - ref_value) / ref_value}, {"high", (hi - ref_value) / ref_value}}
                         : Json{{"low", lo - ref_value}, {"high", hi - ref_value}};
      if (std::isfinite(se))
        u[into]["reference_standard_error"] = se;
    };
    band("runout_difference", "runout_m", ref_runout, true, true);
    band("final_height_difference", "final_height_m", ref_height, true, true);
    band("repose_angle_difference_deg", "repose_angle_deg", ref_angle, false, true);
    if (settings.compare_with_experiment)
      band("repose_angle_vs_experiment_deg", "repose_angle_deg", settings.experiment_repose_angle_deg,
           false, false);
    row["uncertainty"] = u;
    table.push_back(row);
  }
  out["runs"] = table;
  if (settings.compare_with_experiment)
    out["experiment"] = {{"repose_angle_deg", settings.experiment_repose_angle_deg},
                         {"source", "FAM experiment, paper section 4.3"}};
  out["definitions"] = {
      {"runout_difference", "(L_inf - L_inf,ref)/L_inf,ref"},
      {"profile_l1", "(1/X) int |h - h_ref| dx / H0 over [0, X], X = 1.1 max runout"},
      {"profile_max", "max |h - h_ref| / H0"},
      {"front_rms", "RMS of x_f(t) - x_f,ref(t) at the reference's output times, / L0"},
      {"uncertainty", "the run's 68 % calibration band (16th-84th percentile) of runout_m, "
                      "repose_angle_deg, final_height_m (a DEM packing ensemble: its mean +- "
                      "standard error), and of the differences against the reference's value "
                      "(a DEM ensemble reference's standard error folded in, in quadrature)"}};
  return out;
}

std::string comparison_markdown(const Json& c)
{
  std::ostringstream s;
  s << std::setprecision(4);
  s << "| run | model | runout [m] | (L-L0)/L0 | H_inf [m] | repose [deg] | d runout | d angle [deg] "
       "| profile L1/H0 | front RMS/L0 | volume err | wall [s] |\n";
  s << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  const auto cell = [&](const Json& v) {
    std::ostringstream o;
    o << std::setprecision(4);
    if (v.is_number() && std::isfinite(v.get<double>()))
      o << v.get<double>();
    else
      o << "-";
    return o.str();
  };
  for (const auto& r : c["runs"])
  {
    s << "| " << r["label"].get<std::string>() << (r["label"] == c["reference"] ? " (ref)" : "")
      << " | " << r["model"].get<std::string>() << " | " << cell(r["runout"]) << " | "
      << cell(r["relative_runout"]) << " | " << cell(r["final_height"]) << " | "
      << cell(r["repose_angle_deg"]) << " | " << cell(r["runout_difference"]) << " | "
      << cell(r["repose_angle_difference_deg"]) << " | " << cell(r["profile_l1"]) << " | "
      << cell(r["front_rms"]) << " | " << cell(r["max_volume_error"]) << " | "
      << cell(r["wall_time"]) << " |\n";
  }
  bool any_band = false;
  for (const auto& r : c["runs"])
    any_band = any_band || (r.contains("uncertainty") && r["uncertainty"].contains("runout_m"));
  if (any_band)
  {
    s << "\nCalibration uncertainty (68 % band, 16th-84th percentile):\n\n"
         "| run | runout [m] | H_inf [m] | repose [deg] | how |\n|---|---|---|---|---|\n";
    for (const auto& r : c["runs"])
    {
      const Json& u = r.contains("uncertainty") ? r["uncertainty"] : Json();
      s << "| " << r["label"].get<std::string>() << " | ";
      if (u.is_object() && u.contains("runout_m"))
      {
        for (const char* k : {"runout_m", "final_height_m", "repose_angle_deg"})
          s << (u.contains(k) ? cell(u[k]["low"]) + " - " + cell(u[k]["high"]) : std::string("not estimated"))
            << " | ";
        s << u["method"].get<std::string>() << " (" << u.value("n", 0) << " laws) |\n";
      }
      else
        s << "- | - | - | not estimated" << (u.is_object() && u.contains("reason") ? ": " + u["reason"].get<std::string>() : "")
          << " |\n";
    }
  }
  if (c.contains("experiment"))
    s << "\nExperiment (paper section 4.3): repose angle "
      << c["experiment"]["repose_angle_deg"].get<double>() << " deg.\n";
  return s.str();
}

}  // namespace viscol
