#include "dem/particles.h"

#include <cmath>

namespace viscol::dem
{
namespace
{
constexpr double pi = 3.14159265358979323846;

template <typename T>
void apply_order(std::vector<T>& a, const std::vector<std::size_t>& order)
{
  std::vector<T> b(a.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    b[k] = a[order[k]];
  a.swap(b);
}
}  // namespace

std::size_t ParticleSet::add(const Vec3& p, double r, double rho, const Vec3& v, const Vec3& w)
{
  const double m = rho * 4.0 / 3.0 * pi * r * r * r;
  x.push_back(p.x); y.push_back(p.y); z.push_back(p.z);
  vx.push_back(v.x); vy.push_back(v.y); vz.push_back(v.z);
  wx.push_back(w.x); wy.push_back(w.y); wz.push_back(w.z);
  fx.push_back(0); fy.push_back(0); fz.push_back(0);
  tx.push_back(0); ty.push_back(0); tz.push_back(0);
  radius.push_back(r);
  mass.push_back(m);
  inv_mass.push_back(1.0 / m);
  inv_inertia.push_back(1.0 / (0.4 * m * r * r));
  group.push_back(free_particle);
  id.push_back(static_cast<std::int64_t>(x.size()) - 1);
  return x.size() - 1;
}

void ParticleSet::permute(const std::vector<std::size_t>& order)
{
  for (auto* a : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz,
                  &radius, &mass, &inv_mass, &inv_inertia})
    apply_order(*a, order);
  apply_order(group, order);
  apply_order(id, order);
}

double ParticleSet::kinetic_energy() const
{
  double e = 0;
  for (std::size_t i = 0; i < size(); ++i)
    if (group[i] == free_particle)
      e += 0.5 * mass[i] * (vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i]) +
           0.5 / inv_inertia[i] * (wx[i] * wx[i] + wy[i] * wy[i] + wz[i] * wz[i]);
  return e;
}

Vec3 ParticleSet::momentum() const
{
  Vec3 p;
  for (std::size_t i = 0; i < size(); ++i)
    if (group[i] == free_particle)
      p += mass[i] * velocity(i);
  return p;
}

}  // namespace viscol::dem
