// collapse --model mu-i-2d: wires the 2-D two-phase mu(I) solver (continuum/mu_i_2d) to the
// shared sections, the collapse metrics and the outputs. Runs under mpirun as well: every rank
// solves its part, rank 0 writes summary.json, the PVD record and the log.
#include "apps/commands/collapse_models.h"
#include "continuum/mu_i_2d/collapse.h"
#include "coupling/collapse/metrics.h"
#include "coupling/common/material.h"
#include "coupling/common/progress.h"
#include "coupling/common/summary.h"
#include "coupling/common/parameters.h"
#include "coupling/rheology/rheology_json.h"
#include "dem/io/checkpoint.h"  // the checkpoint/* parameters, shared with the DEM runs

#include <algorithm>
#include <iostream>
#include <sstream>

namespace viscol::app
{
void declare_collapse_mu_i_2d(Parameters& prm) { mu_i_2d::Settings::declare(prm); }

void run_collapse_mu_i_2d(RunContext& ctx)
{
  mu_i_2d::MpiSession mpi;
  const bool root = mpi.rank() == 0;
  const Material material = Material::parse(ctx.prm);
  const ColumnGeometry column = ColumnGeometry::parse(ctx.prm);
  const MetricsSettings metrics_settings = MetricsSettings::parse(ctx.prm, material.d_mean());
  const mu_i_2d::Settings settings = mu_i_2d::Settings::parse(ctx.prm);
  const std::string rheology_file = ctx.prm.get("collapse/rheology");
  const rheology::RheologyLaw law = rheology_file.empty()
                                        ? rheology::RheologyLaw::paper_default()
                                        : rheology::read_rheology_file(rheology_file, ctx.prm.get("collapse/rheology_law")).law;
  mu_i_2d::validate(settings, column, material);
  const auto range_settings = rheology::RangeSettings::parse(ctx.prm);

  Progress progress("collapse mu-i-2d", false);
  mu_i_2d::CollapseIO io;
  if (settings.vtu_interval > 0)
    io.vtu_directory = ctx.out.directory();
  // Checkpoints (docs/checkpoints.md): the same checkpoint/* parameters and behaviour as the DEM
  // runs; the folder OUTPUT/checkpoint instead of checkpoint.h5 (deal.II's own mesh files).
  const dem::CheckpointSettings cks = dem::CheckpointSettings::parse(ctx.prm);
  io.checkpoint.directory = ctx.out.path("checkpoint");
  io.checkpoint.interval = cks.interval;
  io.checkpoint.restart = cks.restart;
  io.checkpoint.stop_at_step = cks.stop_at_step;
  io.checkpoint.fingerprint = dem::parameter_fingerprint(ctx.prm, collapse_fingerprint_excluded);
  io.checkpoint.hint = "continue with the same command and --set checkpoint/restart=true";
  if (root)
  {
    const std::string cap = mu_i_2d::viscosity_cap_warning(settings, material, column, law);
    if (!cap.empty())
    {
      ctx.out.log(cap);
      std::cerr << "viscol collapse: " << cap << "\n";
    }
    io.log = [&ctx](const std::string& line) { ctx.out.log(line); };
    io.progress = [&progress](double t, double t_end) { progress.update(t / t_end, t); };
  }
  const mu_i_2d::CollapseRun run =
      mu_i_2d::run_collapse(settings, material, column, law, MPI_COMM_WORLD, io);
  if (root)
    progress.finish();
  const CollapseMetrics metrics = measure_collapse(column, run.history, metrics_settings);
  // Every rank holds the same summed tally, so every rank refuses alike (no rank left waiting).
  const rheology::RangeReport range = mu_i_2d::range_report(run, settings, range_settings);
  if (root)
    ctx.out.log(range.line());
  const std::string warning = range.enforce();  // throws under collapse/out_of_range = refuse
  if (!root)
    return;
  if (!warning.empty())
  {
    ctx.out.log(warning);
    std::cerr << "viscol collapse: " << warning << "\n";
  }

  if (!run.vtu_files.empty())
  {
    std::ostringstream pvd;
    pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n"
        << "  <Collection>\n";
    for (const auto& [t, file] : run.vtu_files)
      pvd << "    <DataSet timestep=\"" << t << "\" group=\"\" part=\"0\" file=\"" << file
          << "\"/>\n";
    pvd << "  </Collection>\n</VTKFile>\n";
    ctx.out.write("mu_i_2d.pvd", pvd.str());
  }

  Json solver;
  solver["ranks"] = run.ranks;
  solver["steps"] = run.steps;
  solver["final_time_s"] = run.final_time;
  solver["reached_rest"] = run.reached_rest;
  solver["wall_seconds"] = run.wall_seconds;
  solver["wall_seconds_split"] = {{"flow_assembly", run.time_assemble},
                                  {"flow_solve", run.time_solve},
                                  {"phase", run.time_phase},
                                  {"mesh_adaptation", run.time_adapt}};
  solver["linear_solver"] = settings.linear_solver;
  if (run.flow_solves > 0)
    solver["flow_iterations"] = {
        {"solves", run.flow_solves},
        {"mean", double(run.flow_iterations) / double(run.flow_solves)},
        {"max", run.flow_max_iterations}};
  solver["nonlinear"] = {{"method", "picard"},
                         {"iterations", run.nonlinear_iterations},
                         {"mean_per_step", run.steps > 0 ? double(run.nonlinear_iterations) /
                                                               double(run.steps) : 0.0},
                         {"max_per_step", run.nonlinear_max_iterations}};
  solver["finest_cell_m"] = run.h_fine;
  solver["interface_eps_m"] = run.interface_eps;
  solver["bulk_density_kg_m3"] = run.bulk_density;
  solver["max_cells"] = run.max_cells;
  solver["final_cells"] = run.final_cells;
  solver["max_flow_dofs"] = run.max_flow_dofs;
  solver["phase_volume_error"] = run.max_phase_volume_error;
  solver["rheology"] = law.name();
  solver["surface_profile"] = settings.surface_profile;
  {
    // The final deposit read every way (mu_i_2d/surface_profile), same front threshold;
    // volume error against the column L0 H0.
    const double V0 = column.length * column.height;
    Json by_method;
    for (const auto& [name, p] : run.final_profiles)
      by_method[name] = {{"runout_m", front_position(p, metrics_settings.front_threshold)},
                         {"final_height_m", *std::max_element(p.h.begin(), p.h.end())},
                         {"volume_error_vs_column", std::abs(profile_volume(p) - V0) / V0}};
    solver["final_profile_by_method"] = by_method;
  }
  Json results;
  results["model"] = "mu-i-2d";
  results["metrics"] = metrics.to_json();
  results["solver"] = solver;
  results["rheology_range"] = range.to_json();
  if (!run.vtu_files.empty())
    results["fields"] = "mu_i_2d.pvd";
  write_summary(ctx.out, "collapse", ctx.prm, results);
  write_flow_histogram_plot(ctx);  // rank 0 only (the others returned above)
  std::ostringstream m;
  m << "mu-i-2d: runout " << metrics.runout << " m, (L-L0)/L0 " << metrics.relative_runout
    << ", H_inf " << metrics.final_height << " m, repose " << metrics.repose_angle_deg
    << " deg, t " << run.final_time << " s" << (run.reached_rest ? " (at rest)" : " (end_time)")
    << ", " << run.wall_seconds << " s wall on " << run.ranks << " rank(s)";
  ctx.out.log(m.str());
  std::cout << m.str() << "\n";
}
}  // namespace viscol::app
