#pragma once
// Rest test of a granular deposit (docs/dem_collapse.md, "Rest"): the contact network has
// stopped when the fastest grain that holds at least `min_contacts` contacts (grains and walls)
// moves slower than v_rest, at every sample over a time window. Grains with fewer contacts
// (rattlers in the pores, single grains rolling or bouncing ahead of the front) are left out:
// they carry no load and do not change the measured surface (a lone grain is removed by the
// profile's median filter and lies below the 1 d front threshold).
// Speeds are translational |v|: spin moves no mass, and a grain held by exactly two contacts
// spins freely about the axis through them (the contact law has no rolling or twisting
// resistance), so |omega| r does not decay and is reported apart (max_spin_network).

#include "dem/particles.h"

#include <cstddef>
#include <vector>

namespace viscol::dem
{
/// Grains with fewer contacts than this are rattlers or lone grains for the rest test.
inline constexpr int network_min_contacts = 2;

struct MotionSample
{
  double time = 0;                // s
  double kinetic_energy = 0;      // J, free grains, translation + rotation
  double max_speed_network = 0;   // m/s, fastest grain with >= min_contacts contacts
  double max_spin_network = 0;    // m/s, largest |omega| r of those
  double x_fastest = 0, z_fastest = 0;  // m, where the fastest network grain is
  double max_speed_all = 0;       // m/s, fastest free grain
  std::size_t n_network = 0;      // free grains with >= min_contacts contacts
  std::size_t n_moving = 0;       // of those, faster than v_rest
};

/// Motion of the free grains; `contacts[i]` from Simulation::contact_counts().
MotionSample measure_motion(const ParticleSet& p, const std::vector<int>& contacts,
                            double time, double v_rest, int min_contacts = network_min_contacts);

/// At rest once max_speed_network < v_rest at every sample for at least `window` seconds
/// (the first quiet sample starts the window) and time >= t_min.
class RestDetector
{
public:
  RestDetector(double v_rest, double window, double t_min)
      : v_rest(v_rest), window(window), t_min(t_min)
  {
  }
  /// Feeds one sample; true once the deposit counts as at rest.
  bool add(const MotionSample& s);
  /// Start of the current quiet stretch (< 0: none).
  double quiet_since() const { return quiet_start; }
  /// Continues a detector saved with quiet_since() (checkpoint restart).
  void restore(double quiet_since) { quiet_start = quiet_since; }

private:
  double v_rest, window, t_min;
  double quiet_start = -1;
};

}  // namespace viscol::dem
