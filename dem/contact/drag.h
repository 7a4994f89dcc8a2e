#pragma once
// Stokes drag of one grain in an imposed linear fluid velocity field (paper section 4.2):
//   F_d = 3 pi d eta_f (u_f(x) - v_p),   u_f(x) = u_0 + G x   (G: velocity gradient, 1/s).

#include "dem/contact/lubrication.h"
#include "dem/vec3.h"

namespace viscol::dem
{
struct StokesDrag
{
  double eta_f = 0;  // Pa s; 0 or `enabled = false` switches drag off
  bool enabled = false;
  Vec3 u0;                      // m/s, fluid velocity at the origin
  Vec3 grad_row[3] = {{}, {}, {}};  // 1/s, rows of G: u_f,k = u0_k + grad_row[k] . x

  bool active() const { return enabled && eta_f > 0; }
  Vec3 fluid_velocity(const Vec3& x) const
  {
    return {u0.x + dot(grad_row[0], x), u0.y + dot(grad_row[1], x), u0.z + dot(grad_row[2], x)};
  }
};

/// The simple-shear fluid profile of a shear cell (paper section 4.2): u_f,z(x) = U (1 - x / h),
/// U at the moving wall's plane x = 0, at rest at the other wall's plane x = h.
inline void set_shear_profile(StokesDrag& s, double U, double h)
{
  s.u0 = {0, 0, U};
  s.grad_row[0] = s.grad_row[1] = {0, 0, 0};
  s.grad_row[2] = {-U / h, 0, 0};
}

/// Drag force on a sphere of radius r at x moving with v.
inline Vec3 stokes_drag(const StokesDrag& s, double r, const Vec3& x, const Vec3& v)
{
  return (6.0 * pi * r * s.eta_f) * (s.fluid_velocity(x) - v);
}

}  // namespace viscol::dem
