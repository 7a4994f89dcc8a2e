#pragma once
// The sweep of shear cells behind `viscol calibrate`: a list of (I_c, I_v) targets at one normal
// stress, or a grid over (sigma, U_w, eta_f), one shear cell each (dem/scenes/shear_cell.h).
// Points run in parallel: `sweep/parallel_points` threads on one machine, and, under
// `mpirun -np N`, round robin over the ranks. Each finished point leaves
// OUTPUT/points/<label>/result.json (the cell's full result and the key of its settings), so
// an interrupted sweep run again into the same folder keeps every finished point with the same
// settings and runs only the others. See docs/calibration.md, "The sweep".

#include "apps/command.h"
#include "coupling/calibration/points.h"
#include "coupling/calibration/targets.h"

#include <string>
#include <vector>

namespace viscol::app
{
/// Declares `sweep/*` and the shear-cell section `shear_cell/*` with calibrate's defaults
/// (small, soft cells: see docs/calibration.md for what they cost and buy).
void declare_calibration_sweep(Parameters& prm);

/// Parses the target list or grid without running anything (InputError when malformed).
void check_calibration_sweep(const Parameters& prm);

struct SweepOutcome
{
  bool root = true;  // false on MPI ranks other than 0: they write nothing and return
  std::vector<std::string> labels;                      // sweep order
  std::vector<calibration::CalibrationPoint> points;    // sweep order (rank 0)
  nlohmann::ordered_json summary;                       // per point: label, status, wall time
};

/// The points of sweep/targets (empty in grid mode): where `points_folder` (OUTPUT/points) holds
/// a finished cell of a target with the same settings, its measured I_c, I_v with the target
/// beside them; else the target itself.
std::vector<calibration::ShearPoint> sweep_target_points(const Parameters& prm,
                                                         const std::string& points_folder = "");

/// Runs (or resumes) the sweep: sweep/targets, then `extra_targets` (the same "I_c:I_v, ..."
/// form; calibrate's targets chosen from flow histograms). Throws InputError for a malformed
/// target list or grid.
SweepOutcome run_calibration_sweep(RunContext& ctx, const std::string& extra_targets = "");

/// The CalibrationPoint of one shear-cell result (the JSON of ShearCellResult::to_json()).
calibration::CalibrationPoint point_from_shear_cell_json(const nlohmann::ordered_json& result);
}  // namespace viscol::app
