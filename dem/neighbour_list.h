#pragma once
// Verlet half list built from a cell grid: the pair (i, j), i < j, is listed when the surfaces are
// closer than `range + skin` (range: 0 for dry grains, gap_max with lubrication), so the list is
// size-aware per pair: a large grain does not enlarge the list of two small ones. The cell edge is
// the largest pair cut-off (2 R_max + range + skin); the stencil is the 27 surrounding cells.
//
// Periodic images: positions are wrapped into the box only at a rebuild; each entry stores which
// image of j it sees (a code into `shift`), so the pair loop adds a constant vector instead of a
// minimum-image search. Each entry carries the tangential contact history (hx, hy, hz: the Mindlin
// spring of i relative to j), which is carried over to the new list at every rebuild.
// A periodic direction needs at least 3 cells (box length >= 3 cut-offs). Pairs of two glued
// grains (members of rigid groups) are never listed: rigid bodies do not interact.

#include "dem/domain.h"
#include "dem/particles.h"

#include <array>
#include <cstdint>
#include <vector>

namespace viscol::dem
{
class NeighbourList
{
public:
  /// Rebuilds for the current positions (already wrapped into periodic directions); carries
  /// the history of pairs present before and after. `range`: surface distance of interaction.
  void build(const ParticleSet& p, const Domain& d, double range, double skin);

  std::size_t n_entries() const { return neighbour.size(); }
  std::size_t n_builds() const { return builds; }
  double cutoff_range() const { return range_plus_skin; }

  // CSR rows: entries of particle i are [offset[i], offset[i+1]), sorted by neighbour index.
  std::vector<std::uint32_t> offset;
  std::vector<std::uint32_t> neighbour;
  std::vector<std::uint8_t> image;        // index into shift
  std::vector<double> hx, hy, hz;         // m, tangential history per entry
  std::array<Vec3, 27> shift{};           // add to x_i - x_j to get the separation of the image

  /// Every pair (i < j, image code) with surface distance < range + skin, by exhaustive search
  /// over the 27 images (for tests).
  static std::vector<std::array<std::uint32_t, 3>> brute_force(const ParticleSet& p,
                                                               const Domain& d, double range,
                                                               double skin);

private:
  std::vector<std::uint32_t> cell_start, cell_particles, cell_of, cell_fill;
  std::vector<std::uint32_t> old_offset, old_neighbour;
  std::vector<double> old_hx, old_hy, old_hz;
  std::vector<std::pair<std::uint32_t, std::uint8_t>> row;
  std::size_t builds = 0;
  double range_plus_skin = 0;
};

/// Image code of integer image offsets m_k in {-1, 0, 1}.
inline std::uint8_t image_code(int mx, int my, int mz)
{
  return static_cast<std::uint8_t>((mx + 1) + 3 * (my + 1) + 9 * (mz + 1));
}

}  // namespace viscol::dem
