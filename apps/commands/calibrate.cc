// viscol calibrate: a table of steady shear-cell points (from a sweep of shear cells, or from a
// CSV of points measured elsewhere) -> every law of the paper's Table 1 and Eqs. 3.1-3.5 fitted
// -> rheology.json (the chosen law) + fit_report.json + plots.

#include "apps/command.h"
#include "apps/commands/calibration_sweep.h"
#include "coupling/calibration/plots.h"
#include "coupling/calibration/points.h"
#include "coupling/calibration/rheology_record.h"
#include "coupling/common/material.h"
#include "coupling/common/summary.h"

#include <iostream>

namespace viscol::app
{
Command calibrate_command()
{
  Command c;
  c.name = "calibrate";
  c.summary = "Sweep of shear cells and fitted rheology laws -> rheology.json";
  c.description = "Runs a sweep of (I_c, I_v) points (or reads calibrate/points_file) and fits the "
                  "laws of the paper's Table 1 and Eqs. 3.1-3.5; writes rheology.json.";
  c.declare = [](Parameters& prm) {
    prm.declare("calibrate/points_file", "", Pattern::text(), "",
                "CSV of measured points (columns as written by a sweep, see docs/calibration.md); "
                "empty: run the sweep");
    prm.declare("calibrate/law", "eq3_1a", Pattern::choice({"eq3_1a", "eq3_1b"}), "",
                "mu_eff law written to rheology.json (phi_s is always Eq. 3.2)");
    prm.declare("calibrate/plots", "true", Pattern::boolean(), "",
                "Write the paper's figures for the swept material (PNG, needs matplotlib)");
    Material::declare(prm);
    declare_calibration_sweep(prm);
  };
  c.run = [](RunContext& ctx) {
    using namespace calibration;
    const std::string file = ctx.prm.get("calibrate/points_file");
    std::vector<CalibrationPoint> points;
    std::string source;
    if (!file.empty())
    {
      points = read_csv(file);
      source = "fitted by viscol calibrate to " + file;
    }
    else
    {
      points = run_calibration_sweep(ctx);
      source = "fitted by viscol calibrate to its own DEM sweep";
    }
    std::cout << "calibrate: " << points.size() << " points\n";
    ctx.out.write("points.csv", to_csv(points));

    FitAllOptions options;
    options.chosen_mu = ctx.prm.get("calibrate/law") == "eq3_1b" ? LawId::eq3_1b_mu : LawId::eq3_1a_mu;
    const FitReport report = fit_all(points, options);
    ctx.out.write("fit_report.json", report.json.dump(2) + "\n");
    const auto rheology = rheology_json_from_report(report, source + " (viscol " + git_revision() + ")");
    ctx.out.write("rheology.json", rheology.dump(2) + "\n");

    Json results;
    results["n_points"] = points.size();
    results["rheology"] = rheology;
    results["rheology_file"] = ctx.out.path("rheology.json");
    Json laws = Json::object();
    for (const auto& [name, law] : report.json["laws"].items())
      laws[name] = Json{{"status", law.value("status", "")}, {"rmse", law.value("rmse", 0.0)}};
    results["laws"] = laws;
    if (ctx.prm.get_bool("calibrate/plots"))
    {
      const auto plots = make_calibration_plots(ctx.out.path("points.csv"),
                                                ctx.out.path("fit_report.json"), ctx.out.directory());
      results["plots"] = Json{{"ok", plots.ok}, {"files", plots.files}, {"message", plots.message}};
    }
    const auto& p = rheology["parameters"];
    std::cout << "rheology.json: " << rheology["law"].get<std::string>() << "  mu_1c=" << p["mu_1c"]
              << " mu_2c=" << p["mu_2c"] << " I_c0=" << p["I_c0"] << " phi_m=" << p["phi_m"] << "\n";
    write_summary(ctx.out, "calibrate", ctx.prm, results);
  };
  return c;
}
}  // namespace viscol::app
