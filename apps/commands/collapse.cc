#include "apps/commands/collapse_models.h"
#include "coupling/collapse/column.h"
#include "coupling/collapse/metrics.h"
#include "coupling/collapse/uncertainty.h"
#include "coupling/common/material.h"
#include "coupling/common/plots.h"
#include "coupling/rheology/range_monitor.h"
#include "coupling/rheology/rheology_json.h"

#include <filesystem>

namespace viscol::app
{
void write_flow_histogram_plot(RunContext& ctx)
{
  if (!ctx.prm.get_bool("collapse/flow_histogram_plot"))
    return;
  // rheology.json holds the box, not the points: viscol calibrate writes points.csv beside it.
  std::vector<std::string> arguments = {ctx.out.directory()};
  const std::string rheology = ctx.prm.get("collapse/rheology");
  if (!rheology.empty())
  {
    const auto points = std::filesystem::path(rheology).parent_path() / "points.csv";
    std::error_code ec;
    if (std::filesystem::is_regular_file(points, ec))
      arguments.push_back(points.string());
  }
  ctx.out.log(plot_log_line(run_plot_script("flow_histogram_plots.py", arguments)));
}

Command collapse_command()
{
  Command c;
  c.name = "collapse";
  c.summary = "Column collapse: depth-averaged, 2-D mu(I_c, I_v) continuum, or direct DEM";
  c.description = "Every model reports runout, final height, repose angle, front x_f(t) and the "
                  "deposit profile h(x) in the same summary.json form.";
  c.declare = [](Parameters& prm) {
    prm.declare("collapse/model", "depth-averaged",
                Pattern::choice({"depth-averaged", "mu-i-2d", "dem"}), "",
                "Collapse model: depth-averaged (fast), mu-i-2d (accurate), dem (reference)");
    prm.declare("collapse/rheology", "", Pattern::text(), "",
                "rheology.json from viscol calibrate (empty: the paper's Eq. 3.1a/3.2 fit)");
    prm.declare("collapse/rheology_law", "chosen",
                Pattern::choice({"chosen", "jop_mu", "boyer_mu", "trulsson_mu", "tapia_mu", "ge_mu",
                                 "eq3_1a_mu", "eq3_1b_mu"}),
                "", "Law taken from collapse/rheology: chosen (its own), or a friction law fitted beside "
                    "it (its other_laws), with its own solid-fraction law");
    // The rheology file and the law picked from it are read before the output folder exists, so
    // a bad file or an unfitted law ends with the one-line error and writes nothing.
    prm.add_check([](const Parameters& p) {
      const std::string file = p.get("collapse/rheology"), law = p.get("collapse/rheology_law");
      if (file.empty() && law != "chosen")
        throw InputError("collapse/rheology_law: picks a law from collapse/rheology, which is empty");
      if (!file.empty() && p.get("collapse/model") != "dem")
        rheology::read_rheology_file(file, law);
    });
    rheology::RangeSettings::declare(prm);  // collapse/out_of_range, collapse/out_of_range_fraction
    EnsembleSettings::declare(prm);         // collapse/ensemble_size, collapse/ensemble_seed
    prm.declare("collapse/flow_histogram_plot", "true", Pattern::boolean(), "",
                "Continuum models: write flow_histogram.png, where the flow went in (I_c, I_v) with "
                "the calibrated box and the points of collapse/rheology's folder (needs "
                "matplotlib; docs/closed_loop.md)");
    Material::declare(prm);
    ColumnGeometry::declare(prm);
    MetricsSettings::declare(prm);
    declare_collapse_depth_averaged(prm);
    declare_collapse_mu_i_2d(prm);
    declare_collapse_dem(prm);
  };
  c.run = [](RunContext& ctx) {
    const std::string model = ctx.prm.get("collapse/model");
    if (model == "depth-averaged")
      run_collapse_depth_averaged(ctx);
    else if (model == "mu-i-2d")
      run_collapse_mu_i_2d(ctx);
    else
      run_collapse_dem(ctx);
  };
  c.shortcuts = {{"--model", "collapse/model", "", "collapse model"}};
  return c;
}
}  // namespace viscol::app
