#pragma once
// The tiny dry FAM column of the collapse tests: grains d U[0.6, 1.2] mm of granite (E 29 GPa
// before the scene softens it, nu 0.2, mu_p 0.3, e 0.2) in a 5 x 5 mm column, 12 mm channel.

#include "dem/contact/restitution.h"
#include "dem/scenes/column_collapse.h"

namespace viscol::dem::test::tiny
{
inline constexpr double d_min = 0.6e-3, d_max = 1.2e-3, rho = 2650;

inline SimulationSettings dry_model()
{
  SimulationSettings s;
  s.contact.youngs_modulus = 29e9;  // replaced by the spec's softened modulus
  s.contact.poisson_ratio = 0.2;
  s.contact.mu_p = 0.3;
  s.contact.alpha = alpha_from_restitution(0.2, false);
  s.impact_speed = 0.5;
  return s;
}

inline ColumnGeometry column()
{
  ColumnGeometry c;
  c.length = 0.005;
  c.height = 0.005;
  c.channel_length = 0.012;
  return c;
}
}  // namespace viscol::dem::test::tiny
