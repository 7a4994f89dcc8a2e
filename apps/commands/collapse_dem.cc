// viscol collapse --model dem: the direct DEM column collapse (dem/scenes/column_collapse.h).
// Wiring only: parameters -> scene -> run -> files and summary.json.

#include "apps/commands/collapse_models.h"
#include "coupling/collapse/column.h"
#include "coupling/collapse/ensemble.h"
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
#include <cmath>
#include <filesystem>
#include <fstream>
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

namespace
{
/// One packing of the collapse (spec.seed), its files in `out`, its summary.json written there;
/// returns that summary's results. `fingerprint`: the checkpoint's; `missing_checkpoint_is_error`:
/// false for an ensemble's packings, which restart from their checkpoint where they have one.
Json run_packing(const Parameters& prm, RunOutput& out, const dem::ColumnCollapseSpec& spec,
                 const std::string& fingerprint, bool missing_checkpoint_is_error,
                 const std::string& label)
{
  const auto start = std::chrono::steady_clock::now();
  const Material material = Material::parse(prm);
  const ColumnGeometry column = ColumnGeometry::parse(prm);
  const MetricsSettings metrics = MetricsSettings::parse(prm, material.d_mean());
  const dem::SimulationSettings model =
      dem::make_settings(material, dem::DemParameters::parse(prm));

  Progress progress(label);
  dem::CollapseHooks hooks;
  hooks.log = [&](const std::string& line) { out.log(line); };
  const dem::CheckpointSettings cks = dem::CheckpointSettings::parse(prm);
  const std::string hint = "continue with the same command and --set checkpoint/restart=true";
  // dem_collapse/max_time, min_time and strict_rest_speed only decide when the run may stop
  // (give up before rest, test for rest at all, or go on after the end of the flow), not its
  // trajectory: a restart may change them (a run that will not be at rest by max_time goes on
  // with more time).
  dem::Checkpointer checkpoint(cks, out.path("checkpoint.h5"), fingerprint, hint,
                               missing_checkpoint_is_error,
                               {"dem_collapse/max_time", "dem_collapse/min_time",
                                "dem_collapse/strict_rest_speed"});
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
    out.log("restart: the deposited column comes from " + checkpoint.path());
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
  dem::CollapseWriter writer(out, scene.base_level, 0.5 * scene.width);
  dem::VtkSeries particles(out.directory(), "particles");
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
    out.log("particles: initial state only (dem_collapse/vtk_every = 0)");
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
  results["strict_rest_speed_m_s"] = r.strict_rest_speed;
  // The verdict: metrics (above) at the strict rest; at the end of the flow (the first rest
  // test), the same measures beside them; neither: the last state at max_time.
  results["rest_verdict"] = r.at_rest ? "at rest" : (r.end_of_flow ? "end of flow, not at rest"
                                                                   : "not at rest");
  Json eof;
  eof["reached"] = r.end_of_flow;
  if (r.end_of_flow)
  {
    eof["time_s"] = r.end_of_flow_time;
    eof["runout_m"] = r.end_of_flow_metrics.runout;
    eof["relative_runout"] = r.end_of_flow_metrics.relative_runout;
    eof["final_height_m"] = r.end_of_flow_metrics.final_height;
    eof["repose_angle_deg"] = r.end_of_flow_metrics.repose_angle_deg;
  }
  results["end_of_flow"] = eof;
  results["seed"] = spec.seed;
  if (spec.sides == dem::ColumnCollapseSpec::Sides::rough_walls)
  {
    results["n_side_wall_particles"] = r.n_side;
    results["clear_width_m"] = dem::clear_width(scene);
  }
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
  write_summary(out, "collapse", prm, results);
  if (!r.continuable)
  {
    std::error_code ec;
    std::filesystem::remove(checkpoint.path(), ec);  // the run is complete: nothing to continue
  }

  if (prm.get_bool("dem_collapse/plots"))
  {
    out.log(plot_log_line(run_plot_script("settling_plots.py", {out.directory()})));
  }

  std::ostringstream line;
  line << label << ": runout " << r.metrics.runout << " m ((L-L0)/L0 = "
       << r.metrics.relative_runout << "), H_inf " << r.metrics.final_height << " m, repose "
       << r.metrics.repose_angle_deg << " deg, " << (r.at_rest ? "at rest" : "NOT at rest")
       << " after " << r.collapse_time << " s, wall time " << wall << " s";
  if (r.end_of_flow && r.end_of_flow_time < r.collapse_time)
    line << " (end of flow at " << r.end_of_flow_time << " s: runout "
         << r.end_of_flow_metrics.runout << " m, H_inf " << r.end_of_flow_metrics.final_height
         << " m, repose "
         << r.end_of_flow_metrics.repose_angle_deg << " deg)";
  if (r.continuable)
    line << " (checkpoint kept: rerun with --set checkpoint/restart=true and a larger "
            "dem_collapse/max_time to go on)";
  out.log(line.str());
  std::cout << line.str() << "\n";
  return results;
}

/// results of a finished packing's summary.json (InputError when it cannot be read).
Json packing_results(const std::string& file)
{
  std::ifstream in(file);
  Json j;
  try
  {
    in >> j;
  }
  catch (const std::exception&)
  {
    throw InputError(file + ": not valid JSON (a finished packing's summary)");
  }
  if (!j.contains("results") || !j["results"].contains("metrics"))
    throw InputError(file + ": not a collapse summary (no results/metrics)");
  return j["results"];
}

/// The statistic over the packings of results[group][key] (group empty: results[key]) where
/// present and a number (NaN where not).
EnsembleStatistic statistic(const std::vector<Json>& runs, const std::string& group,
                            const std::string& key)
{
  std::vector<double> v;
  for (const Json& r : runs)
  {
    const Json& g = r[group];
    v.push_back(g.contains(key) && g[key].is_number() ? g[key].get<double>() : NAN);
  }
  return EnsembleStatistic::of(v);
}
}  // namespace

void run_collapse_dem(RunContext& ctx)
{
  const auto start = std::chrono::steady_clock::now();
  const dem::ColumnCollapseSpec spec = dem::ColumnCollapseSpec::parse(ctx.prm);
  const std::string fingerprint =
      dem::parameter_fingerprint(ctx.prm, collapse_fingerprint_excluded);
  if (spec.seeds == 1)
  {
    run_packing(ctx.prm, ctx.out, spec, fingerprint, true, "dem collapse");
    return;
  }
  // An ensemble: the packings in turn, each in seed-<s>/ with its own files, summary.json and
  // checkpoint (its fingerprint names its own seed). On restart a packing whose folder holds a
  // summary and no checkpoint is finished and read back; the others go on from their checkpoint
  // or start.
  const bool restart = dem::CheckpointSettings::parse(ctx.prm).restart;
  const std::string seed_line = "dem_collapse/seed=" + std::to_string(spec.seed) + "\n";
  const std::size_t at = fingerprint.find(seed_line);
  if (at == std::string::npos)
    throw std::logic_error("collapse --model dem: dem_collapse/seed missing from the fingerprint");
  std::vector<Json> runs;
  Json seeds = Json::array(), folders = Json::array(), at_rest = Json::array();
  double packing_wall = 0;
  for (int k = 0; k < spec.seeds; ++k)
  {
    dem::ColumnCollapseSpec one = spec;
    one.seed = spec.seed + static_cast<unsigned>(k);
    const std::string folder = "seed-" + std::to_string(one.seed);
    const std::string dir = ctx.out.path(folder);
    const std::string label = "dem collapse " + folder + " (" + std::to_string(k + 1) + "/" +
                              std::to_string(spec.seeds) + ")";
    Json r;
    if (restart && std::filesystem::exists(dir + "/summary.json") &&
        !std::filesystem::exists(dir + "/checkpoint.h5"))
    {
      r = packing_results(dir + "/summary.json");
      ctx.out.log(label + ": finished before the restart, read from " + dir + "/summary.json");
    }
    else
    {
      ctx.out.log(label + ": files in " + dir);
      RunOutput out(dir, ctx.out.command_line());
      std::string fp = fingerprint;
      fp.replace(at, seed_line.size(), "dem_collapse/seed=" + std::to_string(one.seed) + "\n");
      r = run_packing(ctx.prm, out, one, fp, false, label);
    }
    packing_wall += r.value("wall_time", 0.0);
    seeds.push_back(one.seed);
    folders.push_back(folder);
    at_rest.push_back(r.value("at_rest", false));
    runs.push_back(std::move(r));
  }

  Json ens;
  ens["n_packings"] = spec.seeds;
  ens["seeds"] = seeds;
  ens["folders"] = folders;
  ens["at_rest"] = at_rest;
  ens["runout_m"] = statistic(runs, "metrics", "runout_m").to_json();
  ens["relative_runout"] = statistic(runs, "metrics", "relative_runout").to_json();
  ens["final_height_m"] = statistic(runs, "metrics", "final_height_m").to_json();
  ens["repose_angle_deg"] = statistic(runs, "metrics", "repose_angle_deg").to_json();
  Json eof;
  for (const char* key : {"runout_m", "relative_runout", "final_height_m", "repose_angle_deg"})
    eof[key] = statistic(runs, "end_of_flow", key).to_json();
  ens["end_of_flow"] = eof;

  Json results;
  // The first packing's full metrics (profiles, front, fit) stand for the ensemble where a
  // reader needs one run's (compare, the demo); the statistics are in `ensemble`.
  results["metrics"] = runs.front()["metrics"];
  results["metrics_seed"] = spec.seed;
  results["ensemble"] = ens;
  results["wall_time"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  results["packings_wall_time"] = packing_wall;
  bool all_at_rest = true;
  for (const auto& a : at_rest)
    all_at_rest = all_at_rest && a.get<bool>();
  results["at_rest"] = all_at_rest;
  results["threads"] = omp_get_max_threads();
  write_summary(ctx.out, "collapse", ctx.prm, results);

  const auto pm = [](const Json& stat) {
    std::ostringstream o;
    const auto v = [](const Json& x) { return x.is_number() ? x.get<double>() : NAN; };
    o << v(stat["mean"]) << " +- " << v(stat["standard_deviation"]) << " (se "
      << v(stat["standard_error"]) << ")";
    return o.str();
  };
  std::ostringstream line;
  line << "dem collapse, " << spec.seeds << " packings: runout " << pm(ens["runout_m"])
       << " m, H_inf " << pm(ens["final_height_m"]) << " m, repose " << pm(ens["repose_angle_deg"])
       << " deg (mean +- sd), " << (all_at_rest ? "all at rest" : "NOT all at rest");
  ctx.out.log(line.str());
  std::cout << line.str() << "\n";
}
}  // namespace viscol::app
