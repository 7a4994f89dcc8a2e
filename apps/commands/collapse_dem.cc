// viscol collapse --model dem: the direct DEM column collapse (dem/scenes/column_collapse.h).
// Wiring only: parameters -> scene -> run -> files and summary.json.

#include "apps/commands/collapse_models.h"
#include "coupling/collapse/column.h"
#include "coupling/collapse/metrics.h"
#include "coupling/common/material.h"
#include "coupling/common/plots.h"
#include "coupling/common/progress.h"
#include "coupling/common/summary.h"
#include "coupling/common/interrupt.h"
#include "dem/dem_parameters.h"
#include "dem/io/checkpoint.h"
#include "dem/scenes/collapse_checkpoint.h"
#include "dem/io/vtk.h"
#include "dem/scenes/collapse_output.h"
#include "dem/scenes/column_collapse.h"

#include <chrono>
#include <filesystem>
#include <iostream>
#include <omp.h>
#include <sstream>

namespace viscol::app
{
void declare_collapse_dem(Parameters& prm)
{
  dem::DemParameters::declare(prm);
  // The collapse's own default for the core's step safety: 0.5, a twentieth of the Hertz contact
  // time at dem/impact_speed (the shear cells keep 0.2; docs/dem_collapse.md).
  prm.set_default("dem/time_step_safety", "0.5");
  dem::ColumnCollapseSpec::declare(prm);
  dem::CheckpointSettings::declare(prm);  // used by the dem and mu-i-2d models
  prm.declare("dem_collapse/plots", "true", Pattern::boolean(), "",
              "Write settling.png at the end: front, H_inf and repose angle over time, the fastest "
              "network grain against the rest speed, the grains above it and the kinetic energy "
              "(scripts/plots/settling_plots.py; needs /usr/bin/python3 with matplotlib)");
}

void run_collapse_dem(RunContext& ctx)
{
  const auto start = std::chrono::steady_clock::now();
  const Material material = Material::parse(ctx.prm);
  const ColumnGeometry column = ColumnGeometry::parse(ctx.prm);
  const MetricsSettings metrics = MetricsSettings::parse(ctx.prm, material.d_mean());
  const dem::ColumnCollapseSpec spec = dem::ColumnCollapseSpec::parse(ctx.prm);
  const dem::SimulationSettings model =
      dem::make_settings(material, dem::DemParameters::parse(ctx.prm));

  Progress progress("dem collapse");
  dem::CollapseHooks hooks;
  hooks.log = [&](const std::string& line) { ctx.out.log(line); };
  const dem::CheckpointSettings cks = dem::CheckpointSettings::parse(ctx.prm);
  const std::string hint = "continue with the same command and --set checkpoint/restart=true";
  // dem_collapse/max_time and min_time only decide when the run may stop (give up before rest,
  // or test for rest at all), not its trajectory: a restart may change them (a run that will
  // not be at rest by max_time goes on with more time).
  dem::Checkpointer checkpoint(cks, ctx.out.path("checkpoint.h5"),
                               dem::parameter_fingerprint(ctx.prm, collapse_fingerprint_excluded),
                               hint, true,
                               {"dem_collapse/max_time", "dem_collapse/min_time"});
  checkpoint.log = hooks.log;
  hooks.checkpoint = &checkpoint;
  hooks.checkpoint_on_limit = true;  // stopped by max_time before rest: kept to go on from
  hooks.progress = [&](const std::string& stage, double t, double fraction,
                       const std::string& detail) {
    // Deposition counts for the first third of the bar; settling has no fraction.
    if (fraction < 0)
      progress.update(-1, t, -1, "", stage + ": " + detail);
    else
      progress.update(stage == "deposition" ? fraction / 3 : 1.0 / 3 + 2.0 / 3 * fraction, t, -1,
                      "");
  };
  dem::CollapseScene scene;
  if (checkpoint.restarting() && checkpoint.restored().text("stage") != "depositing")
  {
    scene = dem::load_collapse_scene(checkpoint.restored());
    ctx.out.log("restart: the deposited column comes from " + checkpoint.path());
  }
  else
  {
    scene = dem::prepare_column(column, spec, model, material.d_min, material.d_max,
                                material.rho_p, metrics, hooks);
    if (cks.interval > 0 || interrupt_signal())
    {
      dem::SceneData d;
      dem::save_collapse_scene(scene, d);
      d.texts["stage"] = "deposited";
      checkpoint.write(nullptr, d);
    }
    if (interrupt_signal())
      throw Interrupted("interrupted by " + signal_name(interrupt_signal()) +
                            " after the deposition: checkpoint written to " + checkpoint.path() +
                            "; " + hint,
                        interrupt_signal());
  }
  dem::CollapseWriter writer(ctx.out, scene.base_level, 0.5 * scene.width);
  dem::VtkSeries particles(ctx.out.directory(), "particles");
  hooks.output = [&](const dem::Simulation& sim, const SurfaceProfile& s, int k) {
    writer.surface(s);
    if (k == 0 || (spec.vtk_every > 0 && k % spec.vtk_every == 0))
      particles.write(sim);
  };
  hooks.resumed = [&](const std::vector<SurfaceProfile>& restored) {
    for (std::size_t k = 0; k < restored.size(); ++k)
    {
      writer.surface(restored[k]);  // rewrites the same surface_NNNN.vtp and surface.pvd
      if (k == 0 || (spec.vtk_every > 0 && k % spec.vtk_every == 0))
        particles.adopt(restored[k].time);
    }
  };
  const dem::CollapseResult r = dem::run_collapse(scene, column, spec, model, metrics, hooks);
  progress.finish();
  writer.finish(r.profiles);
  if (spec.vtk_every == 0)
    ctx.out.log("particles: initial state only (dem_collapse/vtk_every = 0)");
  // Wall time of the whole run: the processes before a restart count too.
  const double wall = checkpoint.earlier_wall_time() +
                      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  Json results;
  results["metrics"] = r.metrics.to_json();
  results["wall_time"] = wall;
  results["at_rest"] = r.at_rest;
  results["continuable"] = r.continuable;
  results["collapse_time_s"] = r.collapse_time;
  results["collapse_steps"] = r.collapse_steps;
  results["deposition_time_s"] = scene.deposition_time;
  results["deposition_steps"] = scene.deposition_steps;
  results["time_step_s"] = r.time_step;
  results["time_step_limited_by"] = r.time_step_limited_by;
  results["lubrication_integration"] = r.lubrication_integration;
  results["far_lubrication_interval_steps"] = r.far_lubrication_interval;
  results["far_geometry_interval_steps"] = r.far_geometry_interval;
  results["youngs_modulus_pa"] = spec.youngs_modulus > 0 ? spec.youngs_modulus : material.youngs_modulus;
  results["kappa"] = r.kappa;
  results["n_particles"] = r.n_free;
  results["n_base_particles"] = r.n_base;
  results["n_gate_particles"] = r.n_gate;
  results["slice_width_m"] = scene.width;
  results["base_level_m"] = scene.base_level;
  results["solid_fraction"] = r.solid_fraction_bulk;
  results["solid_fraction_envelope"] = r.solid_fraction_envelope;
  results["initial_solid_fraction"] = scene.initial_solid_fraction;
  results["max_front_speed_m_s"] = r.max_speed_front;
  results["kinetic_energy_j"] = r.kinetic_energy;
  results["rest_speed_m_s"] = r.rest_speed;
  std::vector<double> v_network, v_all, spin, x_fast, z_fast;
  std::vector<std::size_t> n_moving;
  for (const dem::MotionSample& m : r.motion)
  {
    v_network.push_back(m.max_speed_network);
    v_all.push_back(m.max_speed_all);
    spin.push_back(m.max_spin_network);
    x_fast.push_back(m.x_fastest);
    z_fast.push_back(m.z_fastest - scene.base_level);
    n_moving.push_back(m.n_moving);
  }
  results["max_network_speed_m_s"] = v_network;
  results["max_grain_speed_m_s"] = v_all;
  results["max_network_spin_speed_m_s"] = spin;
  results["fastest_network_grain_x_m"] = x_fast;
  results["fastest_network_grain_z_m"] = z_fast;  // above the datum
  results["n_network_moving"] = n_moving;
  results["threads"] = omp_get_max_threads();
  write_summary(ctx.out, "collapse", ctx.prm, results);
  if (!r.continuable)
  {
    std::error_code ec;
    std::filesystem::remove(checkpoint.path(), ec);  // the run is complete: nothing to continue
  }

  if (ctx.prm.get_bool("dem_collapse/plots"))
  {
    ctx.out.log(plot_log_line(run_plot_script("settling_plots.py", {ctx.out.directory()})));
  }

  std::ostringstream line;
  line << "dem collapse: runout " << r.metrics.runout << " m ((L-L0)/L0 = "
       << r.metrics.relative_runout << "), H_inf " << r.metrics.final_height << " m, repose "
       << r.metrics.repose_angle_deg << " deg, " << (r.at_rest ? "at rest" : "NOT at rest")
       << " after " << r.collapse_time << " s, wall time " << wall << " s";
  if (r.continuable)
    line << " (checkpoint kept: rerun with --set checkpoint/restart=true and a larger "
            "dem_collapse/max_time to go on)";
  ctx.out.log(line.str());
  std::cout << line.str() << "\n";
}
}  // namespace viscol::app
