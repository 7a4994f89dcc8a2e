#pragma once
// Checkpoint and restart in HDF5 (OpenMPI build, serial use). The file holds the full dynamic
// state: particles (positions, velocities, forces of the last evaluation, masses, groups, ids),
// the neighbour list with its contact history and periodic images, flat-wall histories and
// positions, rigid-group velocities and forces, time, step and time step. Every dataset carries a
// "unit" attribute. A scene adds its own state (stage, counters, measurement series) as
// `SceneData` under /scene. The file ends with a 16-byte trailer (magic "VCKSUM01" and the
// FNV-1a 64 hash of every byte before it): a truncated or altered file is refused before HDF5
// parses it (HDF5 ignores bytes past its end-of-file address).
//
// Restart: build the same scene (settings, particles in the same order, groups, walls) without
// initialising it, then read_checkpoint(): the run continues bit for bit as the uninterrupted one
// with the same thread count (the forces are restored, not recomputed, so no history is advanced).

#include "dem/simulation.h"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace viscol::dem
{
/// A scene's own state: named arrays of reals, integers and texts (names: [A-Za-z0-9_]).
/// The getters throw InputError naming the checkpoint entry when it is missing or of wrong size.
struct SceneData
{
  std::map<std::string, std::vector<double>> reals;
  std::map<std::string, std::vector<std::int64_t>> integers;
  std::map<std::string, std::string> texts;

  void set(const std::string& name, double v) { reals[name] = {v}; }
  void set_integer(const std::string& name, std::int64_t v) { integers[name] = {v}; }
  double real(const std::string& name) const;
  std::int64_t integer(const std::string& name) const;
  const std::vector<double>& real_array(const std::string& name) const;
  /// The array `name`, which must hold exactly `size` values.
  const std::vector<double>& real_array(const std::string& name, std::size_t size) const;
  const std::vector<std::int64_t>& integer_array(const std::string& name) const;
  const std::string& text(const std::string& name) const;
  bool has_text(const std::string& name) const { return texts.count(name) > 0; }
};

void write_checkpoint(Simulation& sim, const std::string& path);
/// Writes `path` atomically (temporary file, checksum trailer, rename). `sim` may be null (a
/// scene stage without a simulation, e.g. a deposited column); otherwise it is initialised first.
void write_checkpoint(Simulation* sim, const std::string& path, const SceneData& scene);
/// Throws InputError (one line) when the file does not match the scene (counts of grains,
/// groups, walls, sizes of arrays), fails its checksum or cannot be read.
void read_checkpoint(Simulation& sim, const std::string& path);
/// The /scene part of a checkpoint (checksum verified). InputError as above.
SceneData read_scene_data(const std::string& path);
/// Whether the checkpoint holds a simulation state (InputError when unreadable).
bool checkpoint_has_simulation(const std::string& path);

}  // namespace viscol::dem
