#pragma once
// Checkpoints of the depth-averaged collapse (docs/checkpoints.md,
// docs/depth_averaged.md). One file, OUTPUT/checkpoint.json:
//   {"checksum":"<FNV-1a 64 of the state text, 16 hex digits>","state":{...}}
// where the state holds a format tag, the parameter fingerprint checked on restart, the solver's
// State (cells, h, q, time, counters), the run loop's counters, the surface-profile history the
// metrics need, the VTU list of the .pvd series, the calibrated-range tally and the wall time so
// far. Doubles are written in nlohmann's shortest round-trip form: the restart reads the same
// bits. A write goes to OUTPUT/checkpoint.json.tmp.<host>.<pid>.<n> (temporary_file.h) and is renamed over the previous file,
// so a kill during the write leaves the previous checkpoint intact.

#include "continuum/depth_averaged/collapse.h"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace viscol::depth_averaged
{
/// The run loop's own state between two steps (besides CollapseRun and the solver).
struct LoopState
{
  double next_profile = 0, next_vtu = 0;  // s, next profile / VTU time
  double slow_since = -1;                 // s, since when max |u| < stop_velocity (-1: not slow)
  double m0 = 0;                          // m^2, initial volume sum h dx
  double wall_before = 0;                 // s, wall time of the processes before this one
  std::vector<std::pair<double, std::string>> vtu_records;  // (time, file) of the .pvd series
};

/// Writes the checkpoint atomically; returns its size in bytes. std::runtime_error when the
/// file cannot be written.
std::uintmax_t write_checkpoint(const CheckpointControl& control, const Solver::State& solver,
                                const CollapseRun& run, const LoopState& loop);

/// Reads control.path into the three parts (run: history, range tally, range_wall_time).
/// InputError (one line) when the file is missing, damaged (checksum, not JSON, missing or
/// inconsistent entries), of another format, or written with other parameters (naming the first
/// differing one). Checks only what the file itself holds; Solver::restore checks its cells
/// against the problem.
void read_checkpoint(const CheckpointControl& control, Solver::State& solver, CollapseRun& run,
                     LoopState& loop);

}  // namespace viscol::depth_averaged
