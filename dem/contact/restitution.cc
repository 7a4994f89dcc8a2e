#include "dem/contact/restitution.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace viscol::dem
{
namespace
{
constexpr double step = 1e-4;      // dimensionless time step of the RK4 integration
constexpr long max_steps = 200000;  // 20 time units, about 6 undamped contact times

struct State
{
  double x, v;
};

double acceleration(double x, double v, double alpha, bool clip)
{
  const double xp = std::max(x, 0.0);
  const double f = xp * std::sqrt(xp) + alpha * std::sqrt(std::sqrt(xp)) * v;
  return -(clip ? std::max(f, 0.0) : f);
}

/// Integrates one collision; returns {separation speed, contact duration}.
State collide(double alpha, bool clip)
{
  State s{0, 1};
  double t = 0;
  for (long n = 0; n < max_steps; ++n)
  {
    auto a = [&](double x, double v) { return acceleration(x, v, alpha, clip); };
    const double k1x = s.v, k1v = a(s.x, s.v);
    const double k2x = s.v + 0.5 * step * k1v, k2v = a(s.x + 0.5 * step * k1x, k2x);
    const double k3x = s.v + 0.5 * step * k2v, k3v = a(s.x + 0.5 * step * k2x, k3x);
    const double k4x = s.v + step * k3v, k4v = a(s.x + step * k3x, k4x);
    State next{s.x + step / 6 * (k1x + 2 * k2x + 2 * k3x + k4x),
               s.v + step / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)};
    if (n > 0 && next.x <= 0)
    {
      // Linear interpolation to x = 0 for the time and the exit velocity.
      const double theta = s.x / (s.x - next.x);
      return {-(s.v + theta * (next.v - s.v)), t + theta * step};
    }
    s = next;
    t += step;
  }
  return {0, t};  // over-damped: the overlap decays without the grains separating, e = 0
}
}  // namespace

double restitution_from_alpha(double alpha, bool clip)
{
  if (!(alpha >= 0))
    throw std::invalid_argument("alpha must be >= 0");
  return collide(alpha, clip).x;
}

double hertz_dimensionless_contact_time() { return collide(0, false).v; }

double alpha_from_restitution(double e, bool clip)
{
  if (!(e > 0 && e <= 1))
    throw std::invalid_argument("restitution must be in (0, 1]");
  if (e == 1)
    return 0;
  double lo = 0, hi = 1;
  while (restitution_from_alpha(hi, clip) > e)
  {
    lo = hi;
    hi *= 2;
    if (hi > 1e3)
      throw std::invalid_argument("restitution " + std::to_string(e) +
                                  " is not reachable by Tsuji damping under this end rule");
  }
  for (int it = 0; it < 40; ++it)
  {
    const double mid = 0.5 * (lo + hi);
    (restitution_from_alpha(mid, clip) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace viscol::dem
