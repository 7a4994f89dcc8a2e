#pragma once
// The free surface h(x) of a granular deposit from its grains, for CollapseMetrics.
//
// Binning (docs/dem_collapse.md): the channel [x_min, x_max] is cut into bins of width w (about
// one mean diameter); a grain belongs to the bin of its centre. The pile is scanned upwards from
// the base datum through the grains of the bin and its two neighbours, sorted by their bottoms
// z - r: a grain is part of the pile when its bottom lies within `connect_gap` of the highest top
// reached so far; the first larger gap ends the pile (saltating or bouncing grains above it do
// not count). h of the bin = highest top z + r of its own connected grains minus the datum,
// 0 for an empty bin. A 3-point running median then removes single-grain spikes and dips.
// Only free grains (group == free_particle) are used: glued base and gate grains are ignored.

#include "coupling/collapse/metrics.h"
#include "dem/particles.h"

namespace viscol::dem
{
struct SurfaceBinning
{
  double x_min = 0, x_max = 0.2;  // m, sampled range
  double bin_width = 1e-3;        // m
  double base_level = 0;          // m, datum: h = top - base_level
  double connect_gap = 0.5e-3;    // m
  bool median_filter = true;
};

/// h at the bin centres (x strictly ascending), h >= 0.
SurfaceProfile surface_profile(const ParticleSet& p, const SurfaceBinning& b, double time);

/// 3-point running median (the two end points are kept).
std::vector<double> running_median3(const std::vector<double>& v);

struct DepositSolidFraction
{
  double bulk = 0;      // grain volume / volume of the deposit interior (>= 1 d from surfaces)
  double envelope = 0;  // grain volume / (width * integral h dx)
  double interior_volume = 0;  // m^3, where `bulk` was measured (0: deposit too thin)
};

/// Solid fraction of the deposit under `profile` in a slice of `width` (periodic or walled).
/// bulk: sphere volumes counted by centre in the region base + d < z < base + h(x) - 1.5 d over
/// bins where that region is at least 2 d thick (centre counting is unbiased in the bulk).
DepositSolidFraction deposit_solid_fraction(const ParticleSet& p, const SurfaceProfile& profile,
                                            const SurfaceBinning& b, double width, double d_mean);

}  // namespace viscol::dem
