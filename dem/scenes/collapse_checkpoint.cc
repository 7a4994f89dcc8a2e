#include "dem/scenes/collapse_checkpoint.h"

#include "coupling/common/parameters.h"

namespace viscol::dem
{
void save_collapse_scene(const CollapseScene& sc, SceneData& d)
{
  d.reals["scene_x"] = sc.particles.x;
  d.reals["scene_y"] = sc.particles.y;
  d.reals["scene_z"] = sc.particles.z;
  d.reals["scene_radius"] = sc.particles.radius;
  d.integers["scene_counts"] = {static_cast<std::int64_t>(sc.n_free),
                                static_cast<std::int64_t>(sc.n_base),
                                static_cast<std::int64_t>(sc.n_gate)};
  d.reals["scene_domain"] = {sc.domain.lo.x, sc.domain.lo.y, sc.domain.lo.z,
                             sc.domain.hi.x, sc.domain.hi.y, sc.domain.hi.z};
  d.integers["scene_periodic"] = {sc.domain.periodic[0], sc.domain.periodic[1],
                                  sc.domain.periodic[2]};
  d.reals["scene_scalars"] = {sc.width,  sc.base_level, sc.d_mean, sc.d_min, sc.d_max, sc.rho,
                              sc.deposition_time, sc.initial_solid_fraction};
  d.set_integer("scene_deposition_steps", sc.deposition_steps);
  // Side-wall grains (rough side walls) follow the base grains; absent: none.
  d.set_integer("scene_side_count", static_cast<std::int64_t>(sc.n_side));
}

CollapseScene load_collapse_scene(const SceneData& d)
{
  CollapseScene sc;
  const auto& c = d.integer_array("scene_counts");
  if (c.size() != 3 || c[0] < 0 || c[1] < 0 || c[2] < 0 || c[0] + c[1] + c[2] > (1LL << 31))
    throw InputError("checkpoint: bad scene_counts");
  std::int64_t n_side = 0;
  if (d.integers.count("scene_side_count"))
    n_side = d.integer("scene_side_count");
  if (n_side < 0 || n_side > (1LL << 31))
    throw InputError("checkpoint: bad scene_side_count");
  const std::size_t n = static_cast<std::size_t>(c[0] + c[1] + c[2] + n_side);
  const auto& x = d.real_array("scene_x", n);
  const auto& y = d.real_array("scene_y", n);
  const auto& z = d.real_array("scene_z", n);
  const auto& r = d.real_array("scene_radius", n);
  const auto& s = d.real_array("scene_scalars", 8);
  const auto& dom = d.real_array("scene_domain", 6);
  const auto& per = d.integer_array("scene_periodic");
  if (per.size() != 3)
    throw InputError("checkpoint: bad scene_periodic");
  sc.width = s[0];
  sc.base_level = s[1];
  sc.d_mean = s[2];
  sc.d_min = s[3];
  sc.d_max = s[4];
  sc.rho = s[5];
  sc.deposition_time = s[6];
  sc.initial_solid_fraction = s[7];
  if (!(sc.rho > 0) || !(sc.d_min > 0) || !(sc.d_max >= sc.d_min))
    throw InputError("checkpoint: bad scene density or diameters");
  for (std::size_t i = 0; i < n; ++i)
    if (!(r[i] > 0))
      throw InputError("checkpoint: bad scene_radius");
  for (std::size_t i = 0; i < n; ++i)
    sc.particles.add({x[i], y[i], z[i]}, r[i], sc.rho);
  sc.n_free = static_cast<std::size_t>(c[0]);
  sc.n_base = static_cast<std::size_t>(c[1]);
  sc.n_side = static_cast<std::size_t>(n_side);
  sc.n_gate = static_cast<std::size_t>(c[2]);
  sc.domain.lo = {dom[0], dom[1], dom[2]};
  sc.domain.hi = {dom[3], dom[4], dom[5]};
  for (int k = 0; k < 3; ++k)
  {
    sc.domain.periodic[k] = per[k] != 0;
    if (!(sc.domain.hi[k] > sc.domain.lo[k]))
      throw InputError("checkpoint: bad scene_domain");
  }
  sc.deposition_steps = static_cast<long>(d.integer("scene_deposition_steps"));
  return sc;
}

void save_profiles(const std::vector<SurfaceProfile>& profiles, SceneData& d)
{
  std::vector<double> t, x, h;
  std::vector<std::int64_t> size;
  for (const auto& p : profiles)
  {
    t.push_back(p.time);
    size.push_back(static_cast<std::int64_t>(p.x.size()));
    x.insert(x.end(), p.x.begin(), p.x.end());
    h.insert(h.end(), p.h.begin(), p.h.end());
  }
  d.reals["surface_time"] = t;
  d.reals["surface_x"] = x;
  d.reals["surface_h"] = h;
  d.integers["surface_size"] = size;
}

std::vector<SurfaceProfile> load_profiles(const SceneData& d)
{
  const auto& size = d.integer_array("surface_size");
  const auto& t = d.real_array("surface_time", size.size());
  std::size_t total = 0;
  for (std::int64_t k : size)
  {
    if (k < 0 || k > (1LL << 24))
      throw InputError("checkpoint: bad surface_size");
    total += static_cast<std::size_t>(k);
  }
  const auto& x = d.real_array("surface_x", total);
  const auto& h = d.real_array("surface_h", total);
  std::vector<SurfaceProfile> out;
  std::size_t at = 0;
  for (std::size_t k = 0; k < size.size(); ++k)
  {
    SurfaceProfile p;
    p.time = t[k];
    const std::size_t m = static_cast<std::size_t>(size[k]);
    p.x.assign(x.begin() + at, x.begin() + at + m);
    p.h.assign(h.begin() + at, h.begin() + at + m);
    at += m;
    out.push_back(std::move(p));
  }
  return out;
}

void save_motion(const std::vector<MotionSample>& motion, SceneData& d)
{
  std::vector<double> r;
  std::vector<std::int64_t> n;
  for (const auto& m : motion)
  {
    r.insert(r.end(), {m.time, m.kinetic_energy, m.max_speed_network, m.max_spin_network,
                       m.x_fastest, m.z_fastest, m.max_speed_all});
    n.insert(n.end(), {static_cast<std::int64_t>(m.n_network), static_cast<std::int64_t>(m.n_moving)});
  }
  d.reals["motion_reals"] = r;
  d.integers["motion_counts"] = n;
}

std::vector<MotionSample> load_motion(const SceneData& d)
{
  const auto& n = d.integer_array("motion_counts");
  if (n.size() % 2 != 0)
    throw InputError("checkpoint: bad motion_counts");
  const std::size_t k = n.size() / 2;
  const auto& r = d.real_array("motion_reals", 7 * k);
  std::vector<MotionSample> out(k);
  for (std::size_t i = 0; i < k; ++i)
  {
    MotionSample& m = out[i];
    const double* v = &r[7 * i];
    m.time = v[0];
    m.kinetic_energy = v[1];
    m.max_speed_network = v[2];
    m.max_spin_network = v[3];
    m.x_fastest = v[4];
    m.z_fastest = v[5];
    m.max_speed_all = v[6];
    if (n[2 * i] < 0 || n[2 * i + 1] < 0)
      throw InputError("checkpoint: bad motion_counts");
    m.n_network = static_cast<std::size_t>(n[2 * i]);
    m.n_moving = static_cast<std::size_t>(n[2 * i + 1]);
  }
  return out;
}

}  // namespace viscol::dem
