// viscol calibrate: a table of steady shear-cell points (from a sweep of shear cells, or from a
// CSV of points measured elsewhere) -> every law of the paper's Table 1 and Eqs. 3.1-3.5 fitted
// -> rheology.json (the chosen law) + fit_report.json + plots.

#include "apps/command.h"
#include "apps/commands/calibration_sweep.h"
#include "coupling/calibration/plots.h"
#include "coupling/calibration/points.h"
#include "coupling/calibration/points_hdf5.h"
#include "coupling/calibration/rheology_record.h"
#include "coupling/calibration/targets.h"
#include "coupling/common/material.h"
#include "coupling/common/summary.h"
#include "coupling/rheology/range_monitor.h"

#include <algorithm>
#include <functional>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace viscol::app
{
namespace
{
std::vector<std::string> held_parameters(const Parameters& prm)
{
  static const std::vector<std::string> names = {"mu_1c", "mu_2c", "I_c0",   "mu_3v",
                                                 "I_v0",  "phi_m", "beta_c", "beta_v"};
  std::vector<std::string> held;
  std::stringstream ss(prm.get("calibrate/hold"));
  for (std::string cell; std::getline(ss, cell, ',');)
  {
    const auto b = cell.find_first_not_of(" \t");
    if (b == std::string::npos)
      continue;
    const std::string name = cell.substr(b, cell.find_last_not_of(" \t") - b + 1);
    if (std::find(names.begin(), names.end(), name) == names.end())
      throw InputError("calibrate/hold: '" + printable(name) +
                       "' is not a parameter; allowed: mu_1c, mu_2c, I_c0, mu_3v, I_v0, phi_m, "
                       "beta_c, beta_v");
    held.push_back(name);
  }
  return held;
}

std::vector<std::string> comma_list(const std::string& text)
{
  std::vector<std::string> v;
  std::stringstream ss(text);
  for (std::string cell; std::getline(ss, cell, ',');)
  {
    const auto b = cell.find_first_not_of(" \t");
    if (b != std::string::npos)
      v.push_back(cell.substr(b, cell.find_last_not_of(" \t") - b + 1));
  }
  return v;
}

/// The targets chosen from the flow of calibrate/target_runs (docs/closed_loop.md), as the
/// "I_c:I_v, ..." text the sweep appends to sweep/targets. Throws InputError naming
/// calibrate/target_runs for a run folder that holds no flow histogram.
struct RunTargets
{
  std::vector<std::string> runs;
  calibration::TargetChoice choice;
  std::string text;
};
RunTargets targets_from_runs(const Parameters& prm, const std::string& points_folder = "")
{
  using namespace calibration;
  RunTargets t;
  t.runs = comma_list(prm.get("calibrate/target_runs"));
  std::vector<rheology::FlowHistogram> histograms;
  rheology::ValidityRange box;
  bool have_box = false;
  for (const std::string& dir : t.runs)
  {
    FlowRun run;
    try
    {
      run = read_flow_run(dir);
    }
    catch (const InputError& e)
    {
      throw InputError(std::string("calibrate/target_runs: ") + e.what());
    }
    histograms.push_back(run.histogram);
    if (!have_box && rheology::is_calibrated(run.box))
    {
      box = run.box;
      have_box = true;
    }
  }
  // Covered already: the sweep's cells (measured where finished in `points_folder`, else their
  // targets) and the measured points of the file.
  std::vector<ShearPoint> points = sweep_target_points(prm, points_folder);
  const std::string source = prm.get("calibrate/source"), file = prm.get("calibrate/points_file");
  if ((source == "file" || source == "both") && !file.empty())
    for (const CalibrationPoint& p : read_csv(file))
      if (p.I_c.has() && p.I_v.has())
        points.push_back({p.I_c.value, p.I_v.value});
  TargetRule rule;
  rule.cover_factor = prm.get_double("calibrate/target_cover_factor");
  rule.Ic_min = prm.get_double("calibrate/target_Ic_min");
  rule.correction_reach = prm.get_double("calibrate/target_correction_reach");
  t.choice = choose_targets(combine_normalised(histograms), points, box,
                            static_cast<int>(prm.get_integer("calibrate/target_budget")), rule);
  std::ostringstream text;
  text << std::setprecision(2);
  for (const Target& c : t.choice.targets)
    text << (text.tellp() > 0 ? ", " : "") << c.I_c << ":" << c.I_v;
  t.text = text.str();
  return t;
}
/// results/targets_from_runs: the choice (targets, fractions), the runs, the budget, the text.
Json targets_record(const RunTargets& t, const Parameters& prm)
{
  Json j = t.choice.to_json();
  j["runs"] = t.runs;
  j["budget"] = prm.get_integer("calibrate/target_budget");
  j["chosen"] = t.text;
  return j;
}

std::string targets_line(const RunTargets& t, const Json& record)
{
  std::ostringstream line;
  line << std::setprecision(3) << "calibrate: " << t.choice.targets.size()
       << " target(s) from the flow of " << t.runs.size() << " run(s): "
       << (t.text.empty() ? "none needed" : t.text) << "; flow not covered by a cell: "
       << 100 * record["fraction_uncovered_before"].get<double>() << " % before, "
       << 100 * record["fraction_uncovered_after"].get<double>() << " % after";
  return line.str();
}

/// The points the laws are fitted to: all but the unsteady ones (with sweep/require_steady) and
/// those whose walls miss the imposed sigma by more than sweep/max_normal_stress_error (not a
/// homogeneous steady shear); each left out is listed with its controls and reason.
struct FitSelection
{
  std::vector<calibration::CalibrationPoint> fitted;
  Json not_fitted = Json::array();
};
FitSelection select_fitted(const std::vector<calibration::CalibrationPoint>& points,
                           const Parameters& prm, const std::function<void(const std::string&)>& say)
{
  FitSelection sel;
  const bool require_steady = prm.get_bool("sweep/require_steady");
  const double max_sigma_error = prm.get_double("sweep/max_normal_stress_error");
  std::size_t n_unsteady = 0;
  for (const auto& p : points)
  {
    const Json controls = {{"sigma", p.sigma}, {"U_w", p.U_w}, {"eta_f", p.eta_f}};
    if (require_steady && p.steady == 0)
    {
      ++n_unsteady;
      sel.not_fitted.push_back({{"controls", controls}, {"reason", "not steady"}});
      continue;
    }
    const double e = calibration::normal_stress_error(p);
    if (e > max_sigma_error)
    {
      std::ostringstream o;
      o << std::setprecision(4) << "calibrate: the point at sigma " << p.sigma << " Pa, U_w "
        << p.U_w << " m/s, eta_f " << p.eta_f << " Pa s (I_c " << p.I_c.value << ", phi_s "
        << p.phi_s.value << ") is not fitted: its walls carry " << p.sigma_wall.value
        << " Pa, " << 100 * e << " % from sigma (sweep/max_normal_stress_error = "
        << max_sigma_error << "): not a homogeneous steady shear";
      say(o.str());
      sel.not_fitted.push_back({{"controls", controls},
                                {"reason", "normal stress error"},
                                {"normal_stress_error", e}});
      continue;
    }
    sel.fitted.push_back(p);
  }
  if (n_unsteady > 0)
    say("calibrate: " + std::to_string(n_unsteady) +
        " point(s) did not reach a steady state and are not fitted "
        "(sweep/require_steady; see points.csv, column steady)");
  return sel;
}

calibration::FitAllOptions fit_options(const Parameters& prm)
{
  using calibration::FitAllOptions;
  FitAllOptions options;
  options.held = held_parameters(prm);
  options.chosen_mu = prm.get("calibrate/law") == "eq3_1b" ? calibration::LawId::eq3_1b_mu
                                                           : calibration::LawId::eq3_1a_mu;
  const std::string inertial = prm.get("calibrate/inertial_part");
  options.inertial_part = inertial == "joint"     ? FitAllOptions::InertialPart::joint
                          : inertial == "dry_fit" ? FitAllOptions::InertialPart::dry_fit
                                                  : FitAllOptions::InertialPart::automatic;
  return options;
}
/// Fits every law to `fitted` (fit_report.json), writes rheology.json (its source names the
/// points, the held parameters and the revision) and the figures, and records them in `results`.
void fit_and_write(RunContext& ctx, const std::vector<calibration::CalibrationPoint>& fitted,
                   std::string source, Json& results)
{
  using namespace calibration;
  const FitAllOptions options = fit_options(ctx.prm);
  const FitReport report = fit_all(fitted, options);
  ctx.out.write("fit_report.json", report.json.dump(2) + "\n");
  std::string held_text;
  for (const auto& h : options.held)
    held_text += (held_text.empty() ? "" : ", ") + h;
  if (!held_text.empty())
    source += "; " + held_text + " held at the paper's values";
  const auto rheology = rheology_json_from_report(report, source + " (viscol " + git_revision() + ")");
  ctx.out.write("rheology.json", rheology.dump(2) + "\n");

  results["held_parameters"] = options.held;
  results["rheology"] = rheology;
  results["rheology_file"] = ctx.out.path("rheology.json");
  Json laws = Json::object();
  for (const auto& [name, law] : report.json["laws"].items())
    laws[name] = Json{{"status", law.value("status", "")}, {"rmse", law.value("rmse", 0.0)}};
  results["laws"] = laws;
  if (ctx.prm.get_bool("calibrate/plots"))
  {
    const auto plots = make_calibration_plots(
        ctx.out.path("points.csv"), ctx.out.path("fit_report.json"), ctx.out.directory(), {},
        ctx.prm.get_bool("calibrate/plot_paper_laws"));
    results["plots"] = Json{{"ok", plots.ok}, {"files", plots.files}, {"message", plots.message}};
  }
  const auto& p = rheology["parameters"];
  std::cout << "rheology.json: " << rheology["law"].get<std::string>() << "  mu_1c=" << p["mu_1c"]
            << " mu_2c=" << p["mu_2c"] << " I_c0=" << p["I_c0"] << " phi_m=" << p["phi_m"] << "\n";
}
}  // namespace

Command calibrate_command()
{
  Command c;
  c.name = "calibrate";
  c.summary = "Sweep of shear cells and fitted rheology laws -> rheology.json";
  c.description = "Runs a sweep of (I_c, I_v) points (or reads calibrate/points_file) and fits the "
                  "laws of the paper's Table 1 and Eqs. 3.1-3.5; writes rheology.json.";
  c.declare = [](Parameters& prm) {
    prm.declare("calibrate/points_file", "", Pattern::text(), "",
                "CSV of measured points (columns as written by a sweep, see docs/calibration.md)");
    prm.declare("calibrate/source", "auto", Pattern::choice({"auto", "sweep", "file", "both"}), "",
                "Points to fit: auto = calibrate/points_file when set, else the sweep; both = the "
                "file's points plus the sweep's");
    prm.declare("calibrate/law", "eq3_1a", Pattern::choice({"eq3_1a", "eq3_1b"}), "",
                "mu_eff law written to rheology.json (phi_s is always Eq. 3.2)");
    prm.declare("calibrate/hold", "", Pattern::text(), "",
                "Comma-separated parameters held at the paper's values in every fit (e.g. "
                "mu_3v, I_v0, beta_v for a dry-only sweep); names: mu_1c mu_2c I_c0 mu_3v I_v0 "
                "phi_m beta_c beta_v");
    prm.declare("calibrate/inertial_part", "auto", Pattern::choice({"auto", "joint", "dry_fit"}), "",
                "Eq. 3.1a/b's inertial part mu_1c, mu_2c, I_c0: fitted with the fluid part (joint), "
                "held at the dry cells' Jop fit as the paper does (dry_fit), or auto: joint unless "
                "that fit fails or its saturation runs past the data (I_c0 > 20 x the largest I_c)");
    prm.declare("calibrate/fit", "true", Pattern::boolean(), "",
                "Fit the laws and write rheology.json; false: run (or read) the points and write "
                "only the table (points.csv, points.h5) and summary.json, e.g. to time cells "
                "that are not run to a steady state");
    prm.declare("calibrate/plots", "true", Pattern::boolean(), "",
                "Write the paper's figures for the swept material (PNG, needs matplotlib)");
    prm.declare("calibrate/plot_paper_laws", "false", Pattern::boolean(), "",
                "With calibrate/plots: also draw the paper's own curves at its published "
                "coefficients (Table 1, Eqs. 3.1a, 3.1b, 3.2, Fig. 11's f_c, f_v) beside the fitted "
                "laws, black dashed (docs/calibration.md, Plots)");
    prm.declare("calibrate/target_runs", "", Pattern::text(), "",
                "Comma-separated output folders of continuum collapses: up to target_budget new "
                "shear-cell targets are chosen where their flow went (results/rheology_range/"
                "joint_histogram) and run after sweep/targets; run into the folder of the earlier "
                "calibration to keep its finished points (docs/closed_loop.md)");
    prm.declare("calibrate/target_budget", "4", Pattern::integer(1, 100), "-",
                "With target_runs: the most new shear cells chosen");
    prm.declare("calibrate/target_cover_factor", "2", Pattern::real(1.01, 100), "-",
                "With target_runs: a shear cell covers the flow within this factor of its I_c and "
                "I_v");
    prm.declare("calibrate/target_correction_reach", "4", Pattern::real(0, 100), "-",
                "With target_runs: a new cell is run at the I_c, I_v it should measure times the "
                "target/measured ratio of the nearest finished cell within this factor in I_c and "
                "I_v (a cell's bulk I_c, I_v differ from its wall-speed target); 0: no correction; "
                "values in (0, 1] are refused");
    prm.declare("calibrate/target_Ic_min", "1e-3", Pattern::real(1e-5, 0.5), "-",
                "With target_runs: the smallest I_c of a new target (a cell's steps per strain "
                "grow as 1/I_c); flow below it is served by a cell at it");
    Material::declare(prm);
    declare_calibration_sweep(prm);
    prm.add_check([](const Parameters& p) {
      const std::string source = p.get("calibrate/source");
      if ((source == "file" || source == "both") && p.get("calibrate/points_file").empty())
        throw InputError("calibrate/points_file: empty, but calibrate/source = " + source +
                         " needs it; allowed: the path of a points CSV");
      if (source == "sweep" || source == "both" || p.get("calibrate/points_file").empty())
        check_calibration_sweep(p);
      held_parameters(p);
      const double reach = p.get_double("calibrate/target_correction_reach");
      if (reach > 0 && reach <= 1)
        throw InputError("calibrate/target_correction_reach: " + p.get("calibrate/target_correction_reach") +
                         "; allowed: 0 (no correction) or a factor above 1");
      if (!comma_list(p.get("calibrate/target_runs")).empty())
      {
        if (p.get("sweep/mode") != "targets")
          throw InputError("calibrate/target_runs: needs sweep/mode = targets (the chosen cells "
                           "join sweep/targets)");
        if (source == "file" || (source == "auto" && !p.get("calibrate/points_file").empty()))
          throw InputError("calibrate/target_runs: needs a sweep to run the chosen cells; "
                           "allowed: calibrate/source = sweep or both");
        // The chosen cells must make valid sweep points (e.g. a wet cell's lubrication range).
        const RunTargets t = targets_from_runs(p);
        (void)t;
      }
    });
  };
  c.run = [](RunContext& ctx) {
    using namespace calibration;
    const std::string file = ctx.prm.get("calibrate/points_file");
    std::string source_mode = ctx.prm.get("calibrate/source");
    if (source_mode == "auto")
      source_mode = file.empty() ? "sweep" : "file";
    std::vector<CalibrationPoint> points;
    std::string source;
    Json sweep_summary;
    if (source_mode == "file" || source_mode == "both")
    {
      points = read_csv(file);
      source = file;
    }
    Json from_runs;
    std::string extra_targets;
    if (!comma_list(ctx.prm.get("calibrate/target_runs")).empty())
    {
      const RunTargets t = targets_from_runs(ctx.prm, ctx.out.path("points"));
      extra_targets = t.text;
      from_runs = targets_record(t, ctx.prm);
      const std::string line = targets_line(t, from_runs);
      std::cout << line << "\n";
      ctx.out.log(line);
    }
    if (source_mode == "sweep" || source_mode == "both")
    {
      SweepOutcome sweep = run_calibration_sweep(ctx, extra_targets);
      if (!sweep.root)
        return;  // MPI ranks other than 0: rank 0 fits and writes
      points.insert(points.end(), sweep.points.begin(), sweep.points.end());
      source += std::string(source.empty() ? "" : " and ") + "its own DEM sweep of " +
                std::to_string(sweep.points.size()) + " shear cells";
      sweep_summary = sweep.summary;
    }
    source = "fitted by viscol calibrate to " + source;
    const auto say = [&](const std::string& line) {
      std::cout << line << "\n";
      ctx.out.log(line);
    };
    // The whole table is kept; unsteady points (when asked) and points whose walls do not
    // carry the imposed normal stress are left out of the fits.
    const FitSelection sel = select_fitted(points, ctx.prm, say);
    const std::vector<CalibrationPoint>& fitted = sel.fitted;
    const Json& not_fitted = sel.not_fitted;
    write_points_hdf5(ctx.out.path("points.h5"), points, source);
    const bool fit = ctx.prm.get_bool("calibrate/fit");
    std::cout << "calibrate: " << points.size() << " points, " << fitted.size()
              << (fit ? " fitted\n" : " fittable\n");
    ctx.out.write("points.csv", to_csv(points));
    Json results;
    results["n_points"] = points.size();
    results[fit ? "n_fitted" : "n_fittable"] = fitted.size();
    results[fit ? "not_fitted" : "not_fittable"] = not_fitted;
    results["points_table"] = {{"csv", ctx.out.path("points.csv")}, {"hdf5", ctx.out.path("points.h5")}};
    if (!sweep_summary.is_null())
      results["sweep"] = sweep_summary;
    if (!from_runs.is_null())
      results["targets_from_runs"] = from_runs;
    if (!fit)
    {
      say("calibrate: calibrate/fit = false: the table is written, no law fitted");
      write_summary(ctx.out, "calibrate", ctx.prm, results);
      return;
    }

    fit_and_write(ctx, fitted, source, results);
    write_summary(ctx.out, "calibrate", ctx.prm, results);
  };
  return c;
}
}  // namespace viscol::app
