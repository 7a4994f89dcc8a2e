#pragma once
// Small scenes for the DEM tests.

#include "dem/simulation.h"

namespace viscol::dem::test
{
inline constexpr double E_grain = 29e9, nu_grain = 0.2, rho_grain = 2650;

inline SimulationSettings two_sphere_settings(double alpha, double dt)
{
  SimulationSettings s;
  s.domain.lo = {-0.02, -0.02, -0.02};
  s.domain.hi = {0.02, 0.02, 0.02};
  s.contact.youngs_modulus = E_grain;
  s.contact.poisson_ratio = nu_grain;
  s.contact.mu_p = 0.1;
  s.contact.alpha = alpha;
  s.dt = dt;
  return s;
}

/// Overlap of grains 0 and 1 (negative: gap).
inline double overlap01(const Simulation& sim)
{
  const auto& p = sim.particles();
  return p.radius[0] + p.radius[1] - norm(p.position(0) - p.position(1));
}

}  // namespace viscol::dem::test
