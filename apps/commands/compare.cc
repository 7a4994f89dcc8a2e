#include "apps/command.h"
#include "coupling/collapse/compare.h"
#include "coupling/common/plots.h"
#include "coupling/common/summary.h"

#include <iostream>
#include <sstream>

namespace viscol::app
{
Command compare_command()
{
  Command c;
  c.name = "compare";
  c.summary = "Compare collapse runs (DEM and continuum) side by side";
  c.description = "viscol compare RUN_DIR... : reads each folder's summary.json, writes "
                  "compare.json, compare.md and plots (profiles, front, cost vs error).";
  c.declare = [](Parameters& prm) {
    prm.declare("compare/runs", "", Pattern::text(), "",
                "Comma-separated collapse output folders (positional folders are appended)");
    prm.declare("compare/reference", "dem", Pattern::text(), "",
                "Reference run: a folder name from compare/runs, or a model name (first run of "
                "that model); falls back to the first run");
    prm.declare("compare/experiment", "true", Pattern::boolean(), "",
                "Also compare the repose angle with the paper's FAM experiment (24.1 deg)");
    prm.declare("compare/uncertainty_2d", "linearised", Pattern::choice({"linearised", "none"}), "",
                "The 2-D runs' calibration band: linearised = the depth-averaged ensemble of the same "
                "law and column among the runs carried over (runout, H_inf by relative offsets, the "
                "angle in degrees; no 2-D member is run); none = not estimated (docs/closed_loop.md)");
    prm.declare("compare/plots", "true", Pattern::boolean(), "",
                "Write PNG plots (needs /usr/bin/python3 with matplotlib)");
    prm.add_check([](const Parameters& p) {
      if (p.get("compare/runs").empty())
        throw InputError("compare/runs: give at least one collapse output folder");
    });
  };
  c.folder_arguments_path = "compare/runs";
  c.run = [](RunContext& ctx) {
    std::vector<CollapseRun> runs;
    std::istringstream list(ctx.prm.get("compare/runs"));
    std::string dir;
    while (std::getline(list, dir, ','))
      if (!dir.empty())
        runs.push_back(read_collapse_run(dir));
    ComparisonSettings settings;
    settings.reference = ctx.prm.get("compare/reference");
    settings.compare_with_experiment = ctx.prm.get_bool("compare/experiment");
    settings.linearised_2d_uncertainty = ctx.prm.get("compare/uncertainty_2d") == "linearised";
    auto comparison = compare_runs(runs, settings);
    const std::string table = comparison_markdown(comparison);
    std::cout << table;
    Json inputs = Json::object();
    for (const auto& r : runs)
      inputs[r.label] = r.summary;
    for (const auto& row : comparison["runs"])  // the bands, for the deposit plot
      if (inputs.contains(row["label"].get<std::string>()))
        inputs[row["label"].get<std::string>()]["compare_uncertainty"] = row["uncertainty"];
    ctx.out.write("compare_inputs.json", inputs.dump(1) + "\n");
    if (ctx.prm.get_bool("compare/plots"))
      comparison["plots"] = run_plot_script("compare_plots.py", {ctx.out.path("compare_inputs.json"),
                                                                  ctx.out.directory()});
    ctx.out.write("compare.json", comparison.dump(2) + "\n");
    ctx.out.write("compare.md", "# Collapse comparison\n\n" + table);
    write_summary(ctx.out, "compare", ctx.prm, comparison);
  };
  return c;
}
}  // namespace viscol::app
