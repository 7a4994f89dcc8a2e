#pragma once
// The depth-averaged column collapse: parameters (section `depth_averaged`), the run from the
// released column to the deposit at rest, its metrics, VTU/PVD fields, and a resolution benchmark.

#include "continuum/depth_averaged/solver.h"
#include "coupling/collapse/column.h"
#include "coupling/collapse/metrics.h"
#include "coupling/common/material.h"
#include "coupling/common/output.h"
#include "coupling/common/parameters.h"
#include "coupling/rheology/range_monitor.h"
#include "coupling/rheology/rheology_law.h"

#include <nlohmann/json.hpp>

namespace viscol::depth_averaged
{
struct DepthAveragedSettings
{
  int n_cells = 400;
  std::string mesh_file;
  SchemeSettings scheme;
  Friction friction = Friction::full;
  double earth_pressure = 1;
  double gravity = 9.81;
  Boundary right = Boundary::wall;
  double end_time = 5;           // s, cap
  double stop_velocity = 1e-3;   // m/s
  double stop_duration = 0.1;    // s
  double output_interval = 0.01; // s, profiles for x_f(t)
  bool vtu = true;
  double vtu_interval = 0.05;    // s
  bool benchmark = false;

  static void declare(Parameters& prm, const std::string& section = "depth_averaged");
  static DepthAveragedSettings parse(const Parameters& prm, const std::string& section = "depth_averaged");
};

struct CollapseRun
{
  CollapseMetrics metrics;
  std::vector<SurfaceProfile> history;
  int n_cells = 0;        // at the end (adaptive meshes change)
  long n_steps = 0;
  long retries = 0;       // steps halved by the positivity guard (SchemeSettings)
  double stop_time = 0;   // s, when the run ended
  bool stopped = false;   // true: the flow stopped; false: the end-time cap ended it
  double mass_error = 0;  // relative, |V_end + V_out - V_0| / V_0 of the cell averages
  bool reached_channel_end = false;
  double wall_time = 0;   // s
  /// The flow's basal (I_c, I_v) against the law's calibrated range, summed over every step.
  rheology::RangeTally range;
  double range_wall_time = 0;  // s spent in the range monitor (part of wall_time)

  /// results block of summary.json: {"model", "metrics", "solver"}.
  nlohmann::ordered_json to_json(const DepthAveragedSettings& s, const rheology::RheologyLaw& law) const;
};

/// Wall-clock and on-signal checkpoints of a run (docs/checkpoints.md): the same checkpoint/*
/// parameters as the DEM and 2-D runs; one file, OUTPUT/checkpoint.json (checkpoint.h).
struct CheckpointControl
{
  std::string path;         // the checkpoint file; empty: none (a signal then stops at once)
  double interval = 300;    // s of wall-clock time between checkpoints (0: only on signals)
  bool restart = false;     // continue from `path`
  long stop_at_step = -1;   // testing: checkpoint and stop (exit 143) at this step (-1: never)
  std::string fingerprint;  // "path=value" lines that must match on restart
  std::string hint;         // how to continue, appended to the interruption message
};

/// The problem of a released column of `column` made of `material` with the friction of `law`.
ShallowProblem collapse_problem(const DepthAveragedSettings& s, const ColumnGeometry& column,
                                const Material& material, const rheology::RheologyLaw& law);

/// Runs the collapse until it stops (max |u| < stop_velocity for stop_duration) or end_time.
/// Writes VTU/PVD into `out` when it is not null and s.vtu is set. With checkpoint.path set:
/// a checkpoint every `interval` s of wall time and, on SIGINT/SIGTERM or at `stop_at_step`, a
/// checkpoint and then Interrupted (after the step the signal arrived in); with `restart` it
/// continues from the checkpoint (the same summary as the uninterrupted run, bit for bit). The
/// caller removes the checkpoint once the run's outputs are written.
CollapseRun run_collapse(const DepthAveragedSettings& s, const ColumnGeometry& column,
                         const Material& material, const rheology::RheologyLaw& law,
                         const MetricsSettings& metrics, RunOutput* out,
                         const CheckpointControl& checkpoint = {});

/// The calibrated-range report of a run: weighting h dx dt over cells flowing faster than
/// s.stop_velocity (the stop rule's speed); not checked for Coulomb or no friction.
rheology::RangeReport range_report(const CollapseRun& run, const DepthAveragedSettings& s,
                                   const rheology::RangeSettings& policy);

/// Run time against runout and profile error over uniform resolutions (errors against the
/// finest); writes benchmark.csv and returns the table with the cheapest resolution within 1 %.
nlohmann::ordered_json benchmark_collapse(const DepthAveragedSettings& s, const ColumnGeometry& column,
                                          const Material& material, const rheology::RheologyLaw& law,
                                          const MetricsSettings& metrics, RunOutput& out,
                                          const std::vector<int>& resolutions);

}  // namespace viscol::depth_averaged
