#pragma once
// The benchmark bed of `viscol bench`: polydisperse grains in a box periodic in x and y between two flat
// walls normal to z, compacted under an enhanced gravity. Built by settling an FCC lattice of
// random sizes with softened grains, ramping the modulus up to its target, and relaxing.

#include "dem/simulation.h"

#include <functional>
#include <string>

namespace viscol::dem
{
struct BedSpec
{
  std::size_t n_particles = 6400;
  double d_min = 2e-3, d_max = 3e-3;  // m
  double rho = 2650;                  // kg/m^3
  double gravity = 50 * 9.81;         // m/s^2, towards -z
  double lateral_diameters = 16;      // lateral box size in mean diameters (rounded to the lattice)
  double wall_mu = 0.1;               // -, flat-wall friction
  double softening = 100;             // E / E_preparation while settling
  unsigned seed = 1;
  double lateral_size = 0;            // m, box size in x and y for CSV input (0: from extents)
};

struct Bed
{
  ParticleSet particles;
  Domain domain;
  double bottom = 0, top = 0;  // m, wall positions
  double solid_fraction = 0;   // bulk (centre 60 % of the height)
  double mean_contacts = 0;    // contacts per grain (grains and walls)
  long preparation_steps = 0;
};

/// Prepares the bed for the target contact model in `settings` (its domain is replaced).
Bed prepare_bed(const BedSpec& spec, const SimulationSettings& settings,
                const std::function<void(const std::string&)>& log = {});
/// Reads `x,y,z,radius` (SI, one header line) and sets the box around it.
Bed read_bed_csv(const std::string& path, const BedSpec& spec);
std::string bed_csv(const Bed& bed);
/// A simulation of the bed under `settings` (domain, walls, gravity set here), sorted spatially.
Simulation make_bed_simulation(const Bed& bed, const BedSpec& spec, SimulationSettings settings);
/// Bulk solid fraction and contacts per grain of a simulation's current state.
void measure_bed(const Simulation& sim, Bed& bed);

}  // namespace viscol::dem
