#pragma once
// The simulation box: bounds and periodicity per direction. Non-periodic directions only bound
// the cell grid (particles may leave them; walls keep them in).

#include "dem/vec3.h"

#include <array>

namespace viscol::dem
{
struct Domain
{
  Vec3 lo{0, 0, 0}, hi{1, 1, 1};          // m
  std::array<bool, 3> periodic{false, false, false};

  double length(int k) const { return hi[k] - lo[k]; }
  /// Wraps position component k into [lo, hi) when that direction is periodic.
  double wrap(int k, double v) const
  {
    if (!periodic[k])
      return v;
    const double L = length(k);
    while (v >= hi[k]) v -= L;
    while (v < lo[k]) v += L;
    return v;
  }
  /// Minimum-image separation a - b (for measurements and tests, not the hot loop).
  Vec3 separation(const Vec3& a, const Vec3& b) const
  {
    Vec3 d = a - b;
    for (int k = 0; k < 3; ++k)
      if (periodic[k])
        d[k] -= length(k) * std::round(d[k] / length(k));
    return d;
  }
};

}  // namespace viscol::dem
