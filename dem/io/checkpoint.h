#pragma once
// Wall-clock and on-signal checkpoints of a long DEM run, and restart (design in
// docs/checkpoints.md). A scene owns one Checkpointer and calls poll() at the points of its run
// loop where its state is consistent (between samples). poll() writes OUTPUT/checkpoint.h5 (the
// simulation plus the scene's SceneData, atomically, dem/io/hdf5.h) when the wall-clock interval
// has passed, when SIGINT/SIGTERM arrived (coupling/common/interrupt.h) or at the step asked by
// checkpoint/stop_at_step, and in the last two cases throws Interrupted after writing.
//
// Restart: with checkpoint/restart = true the constructor reads the checkpoint's scene data and
// compares its parameter fingerprint with the current one ("path=value" lines of every
// parameter that changes the result): a difference is an InputError naming the first differing
// parameter; so is a missing or damaged file (unless missing files are allowed: sweep points).

#include "coupling/common/parameters.h"
#include "dem/io/hdf5.h"

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace viscol::dem
{
struct CheckpointSettings
{
  double interval = 300;   // s of wall-clock time between checkpoints (0: only on signals)
  bool restart = false;    // continue from OUTPUT/checkpoint.h5
  long stop_at_step = -1;  // testing: checkpoint and stop at the first poll at/after this step

  static void declare(Parameters& prm, const std::string& section = "checkpoint");
  static CheckpointSettings parse(const Parameters& prm, const std::string& section = "checkpoint");
};

using ::viscol::parameter_fingerprint;  // coupling/common/parameters.h

class Checkpointer
{
public:
  /// `path`: the checkpoint file; `fingerprint`: what must match on restart; `restart_hint`:
  /// how to continue; `may_differ`: fingerprint keys (prefixes) a restart may change, keys that
  /// only decide when the run stops (fingerprint_difference).
  Checkpointer(const CheckpointSettings& settings, std::string path, std::string fingerprint,
               std::string restart_hint, bool missing_is_error = true,
               std::vector<std::string> may_differ = {});

  /// True when this run continues from the checkpoint (restart asked and the file found).
  bool restarting() const { return resuming; }
  /// The scene data of the checkpoint (restarting() only).
  const SceneData& restored() const { return data; }
  const std::string& path() const { return file; }
  /// Wall seconds the earlier processes of this run spent (restarting(): what the checkpoint
  /// recorded; 0 otherwise). Every write records earlier + this process's time so far.
  double earlier_wall_time() const { return earlier_wall; }

  /// Writes when due (interval, signal, stop step); throws Interrupted after writing on a
  /// signal or at the stop step. `fill` adds the scene's state to the SceneData.
  void poll(Simulation* sim, long step, const std::function<void(SceneData&)>& fill);
  /// Writes now (scene stage boundaries). `step`: the run's step count for the log line
  /// (-1: the simulation's own).
  void write(Simulation* sim, SceneData scene, long step = -1);

  std::function<void(const std::string&)> log;
  double last_write_seconds = 0;  // s, wall time of the last write
  std::uintmax_t last_size = 0;   // bytes of the last file written
  int writes = 0;

private:
  CheckpointSettings s;
  std::string file, fingerprint, hint;
  bool resuming = false;
  SceneData data;
  std::chrono::steady_clock::time_point last, born;
  double earlier_wall = 0;
};

}  // namespace viscol::dem
