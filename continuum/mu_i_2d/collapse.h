#pragma once
// The 2-D mu(I) column collapse: builds the channel and the two-phase solver from the shared
// sections (material, column) and the model's own (mu_i_2d), runs to rest, and returns the
// surface profiles h(x, t) for CollapseMetrics. Free of deal.II (apps/ include it).

#include "continuum/mu_i_2d/settings.h"
#include "coupling/collapse/column.h"
#include "coupling/collapse/metrics.h"
#include "coupling/common/material.h"
#include "coupling/rheology/range_monitor.h"
#include "coupling/rheology/rheology_law.h"

#include <mpi.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace viscol::mu_i_2d
{
struct CollapseRun
{
  std::vector<SurfaceProfile> history;  // first: the initial column, last: the final deposit
  std::vector<double> phase_volume;     // m^2, int c over the domain at each profile
  /// The final state read with every Settings::surface_profile method (for comparison):
  /// (method name, profile), the run's own method first.
  std::vector<std::pair<std::string, SurfaceProfile>> final_profiles;
  double max_phase_volume_error = 0;    // relative, max |V(t) - V(0)|/V(0)
  double final_time = 0, wall_seconds = 0;
  unsigned long steps = 0, max_cells = 0, final_cells = 0, max_flow_dofs = 0;
  bool reached_rest = false;
  double h_fine = 0, interface_eps = 0, bulk_density = 0;
  unsigned int ranks = 1;
  double time_assemble = 0, time_solve = 0, time_phase = 0, time_adapt = 0;  // s, rank 0
  /// Iterative flow solver (0 with the direct one): solves, total and largest FGMRES iterations.
  unsigned long flow_solves = 0, flow_iterations = 0, flow_max_iterations = 0;
  /// Nonlinear (Picard or Newton) iterates over all steps, and the most in one step.
  unsigned long nonlinear_iterations = 0, nonlinear_max_iterations = 0;
  std::vector<std::pair<double, std::string>> vtu_files;  // (time, .pvtu name)
  /// The granular phase's flowing (I_c, I_v) against the law's calibrated range over every step,
  /// summed over the ranks (identical on every rank).
  rheology::RangeTally range;
};

/// Checkpoints and restart (docs/checkpoints.md): the user-facing checkpoint/* parameters of the
/// DEM runs, handed in by apps/ (this library does not include dem/).
struct CheckpointControl
{
  std::string directory;    // the checkpoint folder (OUTPUT/checkpoint); empty: no checkpoints
  double interval = 300;    // s of wall-clock time between checkpoints (0: only on signals)
  bool restart = false;     // continue from `directory`
  long stop_at_step = -1;   // testing: checkpoint and stop (exit 143) at this step (-1: never)
  std::string fingerprint;  // "path=value" lines that must match on restart
  std::string hint;         // how to continue, appended to the interruption message
};

/// Where a collapse writes its fields and what it tells the user while it runs.
struct CollapseIO
{
  CheckpointControl checkpoint;
  std::string vtu_directory;                      // empty: no VTU output
  std::function<void(const std::string&)> log;    // rank 0 only; may be empty
  std::function<void(double t, double t_end)> progress;  // may be empty
  bool monitor_range = true;  // false: no calibrated-range tally (cost measurements)
};

/// Checks settings that cannot work together (InputError "mu_i_2d/key: why").
void validate(const Settings& s, const ColumnGeometry& column, const Material& material);

/// Empty, or one line when the viscosity cap lets the deposit creep faster than rest_speed
/// (bound mu_s rho_g g H0^2 / (2 eta_max)): the run may then never come to rest.
std::string viscosity_cap_warning(const Settings& s, const Material& material,
                                  const ColumnGeometry& column, const rheology::RheologyLaw& law);

/// Runs the collapse on `comm` (every rank calls it; results are identical on every rank).
/// With io.checkpoint.directory set: checkpoints every `interval` s of wall time, and on
/// SIGINT/SIGTERM (any rank's) or at `stop_at_step` a checkpoint and then Interrupted on every
/// rank; with `restart` it continues from the checkpoint instead of the initial column. A
/// finished run removes its checkpoint.
CollapseRun run_collapse(const Settings& s, const Material& material, const ColumnGeometry& column,
                         const rheology::RheologyLaw& law, MPI_Comm comm, const CollapseIO& io);

/// The calibrated-range report of a run: weighting c dA dt of the granular phase where
/// |gamma_dot| > s.flowing_shear_rate.
rheology::RangeReport range_report(const CollapseRun& run, const Settings& s,
                                   const rheology::RangeSettings& policy);

/// MPI for the solver: initialises MPI (and deal.II's MPI state) if nobody has, and keeps it for
/// the rest of the process (finalised at exit): MPI can be initialised only once per process, and
/// a chain (viscol demo) runs the solver more than once. The viscol main is MPI-agnostic; tests
/// own MPI.
class MpiSession
{
public:
  MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  unsigned int rank() const;
  unsigned int size() const;
};

}  // namespace viscol::mu_i_2d
