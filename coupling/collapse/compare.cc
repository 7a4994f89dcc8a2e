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
}  // namespace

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
    row["runout"] = number(m, "runout_m");
    row["final_height"] = number(m, "final_height_m");
    for (const char* k : {"relative_runout", "repose_angle_deg", "max_volume_error"})
      row[k] = number(m, k);
    row["wall_time"] = wall_time(run.summary["results"]);
    const double ref_runout = number(rm, "runout_m");
    row["runout_difference"] = (row["runout"].get<double>() - ref_runout) / ref_runout;
    row["final_height_difference"] =
        (row["final_height"].get<double>() - number(rm, "final_height_m")) / number(rm, "final_height_m");
    row["repose_angle_difference_deg"] =
        row["repose_angle_deg"].get<double>() - number(rm, "repose_angle_deg");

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
      {"front_rms", "RMS of x_f(t) - x_f,ref(t) at the reference's output times, / L0"}};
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
  if (c.contains("experiment"))
    s << "\nExperiment (paper section 4.3): repose angle "
      << c["experiment"]["repose_angle_deg"].get<double>() << " deg.\n";
  return s.str();
}

}  // namespace viscol
