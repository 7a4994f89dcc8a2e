#include "apps/command.h"
#include "coupling/common/material.h"
#include "coupling/common/progress.h"
#include "coupling/common/summary.h"
#include "dem/io/checkpoint.h"
#include "dem/scenes/shear_cell.h"

#include <filesystem>
#include <iostream>

namespace viscol::app
{
Command shear_cell_command()
{
  Command c;
  c.name = "shear-cell";
  c.summary = "Stress-controlled DEM shear cell: mu_eff, phi_s, I_c, I_v in steady state";
  c.description =
      "Runs the paper's plane shear cell (section 2.3) to a detected steady state; writes "
      "summary.json (every measured quantity with its standard error), time_series.h5 (and .csv), "
      "profiles.csv and, on request, VTK frames of grains and the strong force network.";
  c.declare = [](Parameters& prm) {
    Material::declare(prm);
    dem::ShearCellSettings::declare(prm);
    dem::CheckpointSettings::declare(prm);
    prm.add_check([](const Parameters& p) {
      const auto cs = dem::ShearCellSettings::parse(p);
      const auto m = Material::parse(p);
      cs.validate_box(m, cs.control == dem::ShearCellSettings::Control::dimensionless
                             ? cs.viscous_number > 0
                             : m.eta_f > 0);
    });
  };
  c.run = [](RunContext& ctx) {
    const Material material = Material::parse(ctx.prm);
    const dem::ShearCellSettings settings = dem::ShearCellSettings::parse(ctx.prm);
    Progress progress("shear-cell");
    dem::ShearCellHooks hooks;
    hooks.output = &ctx.out;
    hooks.log = [&](const std::string& line) {
      ctx.out.log(line);
      if (!progress.enabled())
        std::cout << line << std::endl;
    };
    hooks.progress = [&](double fraction, double strain) {
      progress.update(fraction, -1, strain, "strain");
    };
    // The keys that only decide when the run stops may change on restart (a run stopped by
    // its wall-time limit or strain budget goes on with larger ones); the trajectory does not
    // depend on them.
    const std::vector<std::string> stopping_keys = {
        "checkpoint/",           "shear_cell/max_wall_time", "shear_cell/strain_budget",
        "shear_cell/tolerance_mu", "shear_cell/tolerance_phi", "shear_cell/min_steady_strain",
        "shear_cell/check_strain"};
    dem::Checkpointer checkpoint(dem::CheckpointSettings::parse(ctx.prm),
                                 ctx.out.path("checkpoint.h5"),
                                 dem::parameter_fingerprint(ctx.prm, stopping_keys),
                                 "continue with the same command and --set checkpoint/restart=true");
    checkpoint.log = hooks.log;
    hooks.checkpoint = &checkpoint;
    hooks.checkpoint_on_limit = true;
    const dem::ShearCellResult r = dem::run_shear_cell(settings, material, hooks);
    progress.finish();
    write_summary(ctx.out, "shear-cell", ctx.prm, r.to_json());
    if (!r.continuable)
    {
      std::error_code ec;
      std::filesystem::remove(checkpoint.path(), ec);  // the run is complete: nothing to continue
    }
  };
  return c;
}
}  // namespace viscol::app
