#pragma once
// ParaView output: one .vtp per frame (grains as points with radius, velocity, angular velocity,
// force, contact count, id, group) and a .pvd series; optionally the contact/force network as
// lines between grain centres (normal and tangential contact force, lubrication force).

#include "dem/simulation.h"

#include <string>
#include <utility>
#include <vector>

namespace viscol::dem
{
void write_particles_vtp(const Simulation& sim, const std::string& path);
/// Lines between centres of every pair in contact (or within gap_max with lubrication); for a
/// pair across a periodic face the line goes to j's image next to i.
void write_contacts_vtp(const Simulation& sim, const std::string& path);

/// A .pvd time series in `directory` named `<name>.pvd` with frames `<name>_NNNNN.vtp`.
class VtkSeries
{
public:
  VtkSeries(std::string directory, std::string name, bool contacts = false);
  /// Writes the frame of the current state and rewrites the .pvd (atomically).
  void write(const Simulation& sim);
  /// Restart: lists the next frame as already written (by the interrupted run) at `time`.
  void adopt(double time);
  std::size_t n_frames() const { return frames.size(); }

private:
  std::string dir, base;
  bool with_contacts;
  std::vector<std::pair<double, std::string>> frames, contact_frames;
};

}  // namespace viscol::dem
