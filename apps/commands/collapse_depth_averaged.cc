// viscol collapse --model depth-averaged: the fast continuum tier (continuum/depth_averaged).
#include "apps/commands/collapse_models.h"
#include "continuum/depth_averaged/checkpoint.h"
#include "continuum/depth_averaged/collapse.h"
#include "coupling/collapse/uncertainty.h"
#include "coupling/common/summary.h"
#include "coupling/common/parameters.h"
#include "coupling/rheology/rheology_json.h"
#include "dem/io/checkpoint.h"  // the checkpoint/* parameters, shared with the DEM runs

#include <filesystem>
#include <iostream>

namespace viscol::app
{
void declare_collapse_depth_averaged(Parameters& prm) { depth_averaged::DepthAveragedSettings::declare(prm); }

void run_collapse_depth_averaged(RunContext& ctx)
{
  const Parameters& prm = ctx.prm;
  const Material material = Material::parse(prm);
  const ColumnGeometry column = ColumnGeometry::parse(prm);
  const MetricsSettings metrics = MetricsSettings::parse(prm, material.d_mean());
  const auto settings = depth_averaged::DepthAveragedSettings::parse(prm);
  // Checkpoints (docs/checkpoints.md): the checkpoint/* parameters of the DEM and 2-D runs; the
  // file OUTPUT/checkpoint.json. A restart's file is checked before anything is written.
  const dem::CheckpointSettings cks = dem::CheckpointSettings::parse(prm);
  depth_averaged::CheckpointControl checkpoint;
  checkpoint.path = ctx.out.path("checkpoint.json");
  checkpoint.interval = cks.interval;
  checkpoint.restart = cks.restart;
  checkpoint.stop_at_step = cks.stop_at_step;
  checkpoint.fingerprint = dem::parameter_fingerprint(prm, collapse_fingerprint_excluded);
  checkpoint.hint = "continue with the same command and --set checkpoint/restart=true";
  if (checkpoint.restart)
  {
    depth_averaged::Solver::State state;
    depth_averaged::CollapseRun part;
    depth_averaged::LoopState loop;
    depth_averaged::read_checkpoint(checkpoint, state, part, loop);
  }
  const std::string rheology_file = prm.get("collapse/rheology");
  const rheology::RheologyRecord record =
      rheology_file.empty() ? rheology::RheologyRecord{}
                            : rheology::read_rheology_file(rheology_file, prm.get("collapse/rheology_law"));
  ctx.out.write("rheology.json", rheology::to_json(record).dump(2) + "\n");  // the law used

  const auto range_settings = rheology::RangeSettings::parse(prm);
  const auto run =
      depth_averaged::run_collapse(settings, column, material, record.law, metrics, &ctx.out,
                                   checkpoint);
  const rheology::RangeReport range = depth_averaged::range_report(run, settings, range_settings);
  ctx.out.log(range.line());
  const std::string warning = range.enforce();  // throws under collapse/out_of_range = refuse
  if (!warning.empty())
  {
    ctx.out.log(warning);
    std::cerr << "viscol collapse: " << warning << "\n";
  }
  Json results = run.to_json(settings, record.law);
  results["rheology_range"] = range.to_json();
  // Calibration uncertainty: the same collapse with laws drawn from the fit's covariance.
  auto member_settings = settings;
  member_settings.vtu = false;
  member_settings.benchmark = false;
  std::string ensemble_line;
  results["uncertainty"] = calibration_ensemble(
      record, run.metrics, EnsembleSettings::parse(prm),
      [&](const rheology::RheologyLaw& law) {
        const auto member = depth_averaged::run_collapse(member_settings, column, material, law, metrics, nullptr);
        return MemberResult{member.metrics, member.stopped};
      },
      &ensemble_line);
  ctx.out.log(ensemble_line);
  std::cout << ensemble_line << "\n";
  if (settings.benchmark)
    results["benchmark"] = depth_averaged::benchmark_collapse(
        settings, column, material, record.law, metrics, ctx.out,
        {25, 50, 100, 200, 400, 800, 1600, 3200});
  write_summary(ctx.out, "collapse", prm, results);
  write_flow_histogram_plot(ctx);
  std::error_code ec;
  std::filesystem::remove(checkpoint.path, ec);  // the run is complete: nothing to continue
  std::cout << "depth-averaged collapse: runout " << run.metrics.runout << " m ((L-L0)/L0 = "
            << run.metrics.relative_runout << "), H_inf " << run.metrics.final_height
            << " m, repose " << run.metrics.repose_angle_deg << " deg, "
            << (run.stopped ? "stopped" : "end-time cap") << " at " << run.stop_time << " s, "
            << run.wall_time << " s wall -> " << ctx.out.directory() << "/summary.json\n";
}
}  // namespace viscol::app
