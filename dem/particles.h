#pragma once
// ParticleSet: spheres in structure-of-arrays storage (one contiguous array per component), so
// that the pair loop and the integrator stream through memory. All quantities SI.

#include "dem/vec3.h"

#include <cstdint>
#include <vector>

namespace viscol::dem
{
/// Value used in `group` for a particle that is integrated freely (not glued to a rigid group).
inline constexpr int free_particle = -1;

struct ParticleSet
{
  std::vector<double> x, y, z;        // m, position
  std::vector<double> vx, vy, vz;     // m/s, velocity
  std::vector<double> wx, wy, wz;     // rad/s, angular velocity
  std::vector<double> fx, fy, fz;     // N, total force of the last force evaluation
  std::vector<double> tx, ty, tz;     // N m, total torque of the last force evaluation
  std::vector<double> radius;         // m
  std::vector<double> mass;           // kg
  std::vector<double> inv_mass;       // 1/kg
  std::vector<double> inv_inertia;    // 1/(kg m^2), solid sphere I = 2/5 m R^2
  std::vector<int> group;             // rigid group index or free_particle
  std::vector<std::int64_t> id;       // stable identity (kept when particles are reordered)

  std::size_t size() const { return x.size(); }

  /// Appends a solid sphere of density `rho`. Returns its index.
  std::size_t add(const Vec3& position, double r, double rho, const Vec3& velocity = {},
                  const Vec3& omega = {});

  Vec3 position(std::size_t i) const { return {x[i], y[i], z[i]}; }
  Vec3 velocity(std::size_t i) const { return {vx[i], vy[i], vz[i]}; }
  Vec3 omega(std::size_t i) const { return {wx[i], wy[i], wz[i]}; }
  Vec3 force(std::size_t i) const { return {fx[i], fy[i], fz[i]}; }
  Vec3 torque(std::size_t i) const { return {tx[i], ty[i], tz[i]}; }
  void set_position(std::size_t i, const Vec3& p) { x[i] = p.x; y[i] = p.y; z[i] = p.z; }
  void set_velocity(std::size_t i, const Vec3& v) { vx[i] = v.x; vy[i] = v.y; vz[i] = v.z; }
  void set_omega(std::size_t i, const Vec3& w) { wx[i] = w.x; wy[i] = w.y; wz[i] = w.z; }

  /// Reorders every array by `order` (new index k holds old particle order[k]).
  void permute(const std::vector<std::size_t>& order);

  double kinetic_energy() const;  // J, translational + rotational, free particles only
  Vec3 momentum() const;          // kg m/s, free particles only
};

}  // namespace viscol::dem
