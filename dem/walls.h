#pragma once
// Walls: (1) rigid groups of glued grains (rough walls, the shear cell's moving and servo walls),
// (2) flat frictional planes. Both report, after every step, the force the grains exert on them.

#include "dem/vec3.h"

#include <array>
#include <cstddef>
#include <vector>

namespace viscol::dem
{
/// Grains glued to one rigid body that translates (no rotation). Per axis the body either moves
/// with the imposed `velocity` component or, when `force_controlled[k]`, is a servo: it obeys
///   M dV_k/dt = F_grains,k + external_force_k - damping V_k
/// (e.g. external_force = -sigma A n holds a normal stress sigma on a wall of area A).
struct RigidGroup
{
  Vec3 velocity;                                    // m/s
  std::array<bool, 3> force_controlled{false, false, false};
  Vec3 external_force;                              // N, on force-controlled axes only
  double mass = 0;                                  // kg, servo inertia (0: sum of the members)
  double damping = 0;                               // N s/m, servo damping

  // Filled by the simulation.
  std::vector<std::size_t> members;
  Vec3 displacement;                                // m, travelled since the group was added
  Vec3 contact_force;                               // N, contact forces of free grains on it
  Vec3 lubrication_force;                           // N, lubrication forces on it
  Vec3 total_force() const { return contact_force + lubrication_force; }
};

/// The plane (x - point) . normal = 0; grains stay on the +normal side. The plane translates
/// with `velocity`. Hertz-Mindlin-Tsuji contact with R_eff = R, m_eff = m (same material as the
/// grains, the Coulomb coefficient `mu` of the wall). No lubrication with flat walls.
struct FlatWall
{
  Vec3 point;                                       // m
  Vec3 normal{0, 0, 1};                             // unit, into the grains
  Vec3 velocity;                                    // m/s
  double mu = 0.1;                                  // -, wall friction

  // Filled by the simulation.
  Vec3 force;                                       // N, exerted by the grains on the wall
};

}  // namespace viscol::dem
