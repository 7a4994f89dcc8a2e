#include "dem/measure/rest.h"

#include <algorithm>
#include <cmath>

namespace viscol::dem
{
MotionSample measure_motion(const ParticleSet& p, const std::vector<int>& contacts, double time,
                            double v_rest, int min_contacts)
{
  MotionSample m;
  m.time = time;
  m.kinetic_energy = p.kinetic_energy();
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    if (p.group[i] != free_particle)
      continue;
    const double v = std::sqrt(p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
    const double w = std::sqrt(p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i]);
    m.max_speed_all = std::max(m.max_speed_all, v);
    if (contacts[i] < min_contacts)
      continue;
    ++m.n_network;
    m.max_spin_network = std::max(m.max_spin_network, w * p.radius[i]);
    if (v > m.max_speed_network)
    {
      m.max_speed_network = v;
      m.x_fastest = p.x[i];
      m.z_fastest = p.z[i];
    }
    if (v > v_rest)
      ++m.n_moving;
  }
  return m;
}

bool RestDetector::add(const MotionSample& s)
{
  if (s.max_speed_network >= v_rest)
  {
    quiet_start = -1;
    return false;
  }
  if (quiet_start < 0)
    quiet_start = s.time;
  return s.time >= t_min && s.time - quiet_start >= window - 1e-12;
}

}  // namespace viscol::dem
