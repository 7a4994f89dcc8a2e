#pragma once
// Checkpoints of the 2-D collapse (docs/checkpoints.md, docs/mu_i_2d.md). A checkpoint
// is a folder OUTPUT/checkpoint holding
//   mesh, mesh.info, mesh_fixed.data: the forest and the fields u, p, c (deal.II's own
//                                      serialization, TwoPhaseSolver::save/load),
//   state.json: time, step, the run loop's counters, the surface-profile history the metrics
//               need, the phase volumes, the summed calibrated-range tally, the .pvtu list, and
//               the parameter fingerprint checked on restart.
// A new checkpoint is written into checkpoint.tmp and then swapped in (checkpoint -> .old,
// .tmp -> checkpoint, .old removed), so a kill during the write leaves the previous one usable.

#include "continuum/mu_i_2d/collapse.h"

#include <mpi.h>

#include <string>

namespace viscol::mu_i_2d
{
class TwoPhaseSolver;

/// The run loop's own state between two steps (besides CollapseRun and the solver).
struct LoopState
{
  double t = 0, next_profile = 0, next_vtu = 0, peak_speed = 0;
  double V0 = 0;                 // m^2, int c of the initial column
  unsigned int vtu_index = 0;
  double wall_before = 0;        // s, wall time of the runs before this one (restarts)
  double time_assemble = 0, time_solve = 0, time_phase = 0, time_adapt = 0;  // s, before
  unsigned long flow_solves = 0, flow_iterations = 0, flow_max_iterations = 0;  // before
  unsigned long nonlinear_iterations = 0, nonlinear_max_iterations = 0;        // before
};

/// Sums the ranks' calibrated-range tallies (sums, minima, maxima, histograms): every rank gets
/// the same totals.
rheology::RangeTally reduce_tally(const rheology::RangeTally& local, MPI_Comm comm);

/// Writes the checkpoint of `run` (its `range` already reduced) and `loop` (collective).
/// Returns the bytes written (on every rank).
unsigned long write_checkpoint(const TwoPhaseSolver& solver, const CollapseRun& run,
                               const LoopState& loop, const CheckpointControl& control,
                               MPI_Comm comm);

/// The folder a restart reads: control.directory, or its .old twin when a write was killed
/// between the two renames. InputError when neither holds a checkpoint.
std::string checkpoint_to_read(const CheckpointControl& control);

/// Reads state.json of `folder` into `run` and `loop`; InputError (one line) for a damaged file,
/// another format or a fingerprint that differs from control.fingerprint (naming the first
/// differing parameter). The mesh and fields are read by TwoPhaseSolver::load(folder + "/mesh").
void read_checkpoint_state(const std::string& folder, const CheckpointControl& control,
                           CollapseRun& run, LoopState& loop);

}  // namespace viscol::mu_i_2d
