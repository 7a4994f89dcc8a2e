#pragma once
// Contact fabric of a sheared cell: coordination number Z_c, non-rattler solid fraction phi_NR
// (the summed volume of the grains with >= 2 contacts over the slab's volume, the paper's
// definition for its Fig. 12c,d), and the strong force network (contacts whose force
// magnitude is at least the mean contact force, Radjai et al. PRL 80 (1998)) as VTK PolyData.

#include "dem/domain.h"
#include "dem/particles.h"
#include "dem/simulation.h"

#include <string>
#include <vector>

namespace viscol::dem::measure
{
struct Coordination
{
  double Z_c = 0;     // -, mean contacts per grain
  double phi_NR = 0;  // -, volume of the grains with >= 2 contacts over the slab volume
  double x_NR = 0;    // -, number fraction of the grains with >= 2 contacts
  std::size_t n = 0;  // grains counted
};

/// Over free grains centred in [lo, hi) along x; `contacts[i]` from Simulation::contact_counts();
/// `area` (m^2) the slab's cross-section, so that its volume is (hi - lo) area.
Coordination coordination(const ParticleSet& p, const std::vector<int>& contacts, double lo,
                          double hi, double area);

struct ForceChain
{
  Vec3 a, b;      // m, centres (b = a - branch: the image of j next to i)
  double force;   // N, |contact force|
};

/// Contacts (overlap > 0) with |F_c| >= mean |F_c| over all contacts; `mean_force` returned.
std::vector<ForceChain> strong_network(const ParticleSet& p, const std::vector<PairRecord>& pairs,
                                       double& mean_force);

/// The strong network as numbers (paper Fig. 10): over the contacts (overlap > 0) that touch a
/// free grain centred in [lo, hi) along x, those with |F_c| >= the mean |F_c| of that set.
struct StrongNetwork
{
  double contact_share = 0;  // -, strong contacts over all contacts
  double force_share = 0;    // -, summed |F_c| of the strong contacts over that of all
  double largest_cluster = 0;  // -, grains of the largest connected strong cluster over the
                               //    grains with a strong contact (1: one connected network)
  double strong_degree = 0;  // -, mean strong contacts per grain with one (2 N_strong / N_grains)
  std::size_t contacts = 0, strong = 0;
};
/// Clusters connect grains through strong contacts (a wall grain joins the cluster it touches).
StrongNetwork strong_network_measures(const ParticleSet& p, const std::vector<PairRecord>& pairs,
                                      double lo, double hi);

/// ASCII VTK PolyData (.vtp): one line per chain with cell data "force" (N).
std::string force_network_vtp(const std::vector<ForceChain>& chains);
/// ASCII VTK PolyData (.vtp): one vertex per grain with point data radius, velocity, group.
std::string particles_vtp(const ParticleSet& p);

}  // namespace viscol::dem::measure
