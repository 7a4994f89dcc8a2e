#pragma once
// Initial grain arrangements of the column collapse: random sequential addition (RSA) of
// non-overlapping spheres with diameters uniform in [d_min, d_max], on a hashed grid.
// * base_layer: one layer resting on the floor z = 0 (centres at z = r), RSA until the layer
//   is saturated (a fixed number of failed tries in a row); glued later, it is the rough bed.
// * loose_fill: a loose random fill of a box (RSA), to be settled under gravity.
// * side_layer: one layer against a vertical plane y = y_plane (centres at r from it), saturated
//   as the base layer; glued later, it is a rough side wall.
// * gate_plate: a square lattice of touching grains of d_min in the plane x = x0 + r (the lifted
//   gate): its holes (0.41 d_min) let no grain through.
// Across the channel (y in [0, width)) positions are periodic or kept one radius off the walls.

#include "dem/particles.h"

#include <random>

namespace viscol::dem
{
class RandomPacker
{
public:
  RandomPacker(unsigned seed, double d_min, double d_max, double width, bool periodic_y);

  ParticleSet base_layer(double length, double rho);
  /// Grains of total volume >= `volume` in x in [0, length], z in [z_lo, ...]: the box is
  /// z_hi - z_lo high and grows by d_max whenever a grain finds no room.
  ParticleSet loose_fill(double length, double z_lo, double z_hi, double volume, double rho);
  /// Grains touching the plane y = y_plane from the side `inward` (+1: y > y_plane, -1: below),
  /// in x in [0, length], z in [0, z_low]; beyond x_high only up to z_low, below x_high up to
  /// z_high (z_high >= z_low: a taller wall behind the gate, where the fill is deposited).
  ParticleSet side_layer(double length, double x_high, double z_low, double z_high,
                         double y_plane, int inward, double rho);

private:
  double draw_radius();
  std::mt19937_64 rng;
  double r_min, r_max, width;
  bool periodic;
};

ParticleSet gate_plate(double x0, double width, double z_lo, double z_hi, double d, double rho,
                       bool periodic_y);

}  // namespace viscol::dem
