#pragma once
// Stresses on the two rough walls of a plane shear cell (walls normal to x, shear along z; the
// bottom wall moves in +z at U_w, the top wall is the servo). From the forces the free grains
// exert on each rigid group (RigidGroup::contact_force, lubrication_force), per unit wall area:
//   sigma = (F_x,top - F_x,bottom) / (2 A),   tau = (F_z,top - F_z,bottom) / (2 A)
// (the grains push the top wall up and drag it along +z, and push the bottom wall down and hold
// it back), split exactly into contact (_c) and lubrication (_v) parts: tau = tau_c + tau_v.

#include "dem/walls.h"

namespace viscol::dem::measure
{
struct WallStress
{
  double sigma = 0, sigma_c = 0, sigma_v = 0;      // Pa, mean of both walls
  double tau = 0, tau_c = 0, tau_v = 0;            // Pa, mean of both walls
  double sigma_top = 0, tau_top = 0, tau_bottom = 0;  // Pa, single walls (total)
};

inline WallStress wall_stress(const RigidGroup& bottom, const RigidGroup& top, double area)
{
  WallStress w;
  const double h = 0.5 / area;
  w.sigma_c = h * (top.contact_force.x - bottom.contact_force.x);
  w.sigma_v = h * (top.lubrication_force.x - bottom.lubrication_force.x);
  w.tau_c = h * (top.contact_force.z - bottom.contact_force.z);
  w.tau_v = h * (top.lubrication_force.z - bottom.lubrication_force.z);
  w.sigma = w.sigma_c + w.sigma_v;
  w.tau = w.tau_c + w.tau_v;
  w.sigma_top = top.total_force().x / area;
  w.tau_top = top.total_force().z / area;
  w.tau_bottom = -bottom.total_force().z / area;
  return w;
}

}  // namespace viscol::dem::measure
