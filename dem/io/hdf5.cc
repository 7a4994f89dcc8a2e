#include "dem/io/hdf5.h"

#include "coupling/common/output.h"

#include <hdf5.h>

#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <vector>

namespace viscol::dem
{
namespace
{
template <typename T>
hid_t h5_type();
template <>
hid_t h5_type<double>() { return H5T_NATIVE_DOUBLE; }
template <>
hid_t h5_type<std::int64_t>() { return H5T_NATIVE_INT64; }
template <>
hid_t h5_type<int>() { return H5T_NATIVE_INT; }
template <>
hid_t h5_type<std::uint32_t>() { return H5T_NATIVE_UINT32; }
template <>
hid_t h5_type<std::uint8_t>() { return H5T_NATIVE_UINT8; }

void check(herr_t e, const std::string& what)
{
  if (e < 0)
    throw std::runtime_error("HDF5 checkpoint: " + what);
}

template <typename T>
void write(hid_t file, const std::string& name, const std::vector<T>& v, const std::string& unit)
{
  const hsize_t n = v.size();
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  const hid_t set = H5Dcreate2(file, name.c_str(), h5_type<T>(), space, lcpl, H5P_DEFAULT,
                               H5P_DEFAULT);
  if (set < 0)
    throw std::runtime_error("HDF5 checkpoint: cannot create " + name);
  if (n > 0)
    check(H5Dwrite(set, h5_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "write " + name);
  const hid_t aspace = H5Screate(H5S_SCALAR);
  const hid_t str = H5Tcopy(H5T_C_S1);
  H5Tset_size(str, unit.size() + 1);
  const hid_t attr = H5Acreate2(set, "unit", str, aspace, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(attr, str, unit.c_str());
  H5Aclose(attr);
  H5Tclose(str);
  H5Sclose(aspace);
  H5Dclose(set);
  H5Pclose(lcpl);
  H5Sclose(space);
}

template <typename T>
void read(hid_t file, const std::string& name, std::vector<T>& v)
{
  const hid_t set = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  if (set < 0)
    throw std::runtime_error("HDF5 checkpoint: missing dataset " + name);
  const hid_t space = H5Dget_space(set);
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space, &n, nullptr);
  v.resize(n);
  if (n > 0)
    check(H5Dread(set, h5_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "read " + name);
  H5Sclose(space);
  H5Dclose(set);
}

std::vector<double> pack(const std::vector<Vec3>& a)
{
  std::vector<double> v;
  for (const auto& x : a)
    v.insert(v.end(), {x.x, x.y, x.z});
  return v;
}
Vec3 at(const std::vector<double>& v, std::size_t k) { return {v[3 * k], v[3 * k + 1], v[3 * k + 2]}; }

/// Visits every particle array with its name and unit (write and read share the list).
template <typename F>
void particle_arrays(ParticleSet& p, F&& f)
{
  f("x", p.x, "m"); f("y", p.y, "m"); f("z", p.z, "m");
  f("vx", p.vx, "m/s"); f("vy", p.vy, "m/s"); f("vz", p.vz, "m/s");
  f("wx", p.wx, "rad/s"); f("wy", p.wy, "rad/s"); f("wz", p.wz, "rad/s");
  f("fx", p.fx, "N"); f("fy", p.fy, "N"); f("fz", p.fz, "N");
  f("tx", p.tx, "N m"); f("ty", p.ty, "N m"); f("tz", p.tz, "N m");
  f("radius", p.radius, "m"); f("mass", p.mass, "kg"); f("inv_mass", p.inv_mass, "1/kg");
  f("inv_inertia", p.inv_inertia, "1/(kg m^2)");
}
}  // namespace

void write_checkpoint(Simulation& sim, const std::string& path)
{
  if (!sim.initialised())
    sim.initialise();
  const std::string tmp = path + ".tmp";
  const hid_t file = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0)
    throw std::runtime_error("HDF5 checkpoint: cannot create " + tmp);
  ParticleSet& p = sim.particles();
  particle_arrays(p, [&](const char* n, std::vector<double>& v, const char* unit) {
    write(file, std::string("/particles/") + n, v, unit);
  });
  write(file, "/particles/group", p.group, "-");
  write(file, "/particles/id", p.id, "-");
  auto st = sim.state();
  write(file, "/state/time", std::vector<double>{st.time}, "s");
  write(file, "/state/step", std::vector<std::int64_t>{st.steps}, "-");
  write(file, "/state/dt", std::vector<double>{sim.settings().dt}, "s");
  write(file, "/state/youngs_modulus", std::vector<double>{sim.settings().contact.youngs_modulus}, "Pa");
  write(file, "/state/reference_positions", st.reference_x, "m");
  write(file, "/list/offset", st.list.offset, "-");
  write(file, "/list/neighbour", st.list.neighbour, "-");
  write(file, "/list/image", st.list.image, "-");
  write(file, "/list/hx", st.list.hx, "m");
  write(file, "/list/hy", st.list.hy, "m");
  write(file, "/list/hz", st.list.hz, "m");
  write(file, "/list/shift", pack(std::vector<Vec3>(st.list.shift.begin(), st.list.shift.end())), "m");
  std::vector<Vec3> wp, wv, wf;
  for (std::size_t w = 0; w < sim.n_flat_walls(); ++w)
  {
    wp.push_back(sim.flat_wall(w).point);
    wv.push_back(sim.flat_wall(w).velocity);
    wf.push_back(sim.flat_wall(w).force);
    write(file, "/walls/history_" + std::to_string(w), st.wall_history[w], "m");
  }
  write(file, "/walls/point", pack(wp), "m");
  write(file, "/walls/velocity", pack(wv), "m/s");
  write(file, "/walls/force", pack(wf), "N");
  write(file, "/walls/reference", pack(st.wall_reference), "m");
  std::vector<Vec3> gv, gd, gc, gl;
  for (std::size_t g = 0; g < sim.n_rigid_groups(); ++g)
  {
    const RigidGroup& G = sim.rigid_group(g);
    gv.push_back(G.velocity);
    gd.push_back(G.displacement);
    gc.push_back(G.contact_force);
    gl.push_back(G.lubrication_force);
    std::vector<std::int64_t> m(G.members.begin(), G.members.end());
    write(file, "/groups/members_" + std::to_string(g), m, "-");
  }
  write(file, "/groups/velocity", pack(gv), "m/s");
  write(file, "/groups/displacement", pack(gd), "m");
  write(file, "/groups/contact_force", pack(gc), "N");
  write(file, "/groups/lubrication_force", pack(gl), "N");
  H5Fclose(file);
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("HDF5 checkpoint: cannot rename " + tmp + " to " + path);
}

void read_checkpoint(Simulation& sim, const std::string& path)
{
  if (sim.initialised())
    throw std::logic_error("read_checkpoint needs a scene that is not initialised yet");
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0)
    throw std::runtime_error("HDF5 checkpoint: cannot open " + path);
  try
  {
    ParticleSet& p = sim.particles();
    const std::size_t n = p.size();
    particle_arrays(p, [&](const char* name, std::vector<double>& v, const char*) {
      read(file, std::string("/particles/") + name, v);
      if (v.size() != n)
        throw std::runtime_error("HDF5 checkpoint: " + path + " holds " +
                                 std::to_string(v.size()) + " particles, the scene " +
                                 std::to_string(n));
    });
    read(file, "/particles/group", p.group);
    read(file, "/particles/id", p.id);
    auto st = sim.state();
    std::vector<double> d;
    std::vector<std::int64_t> k;
    read(file, "/state/time", d);
    st.time = d.at(0);
    read(file, "/state/step", k);
    st.steps = k.at(0);
    read(file, "/state/dt", d);
    sim.mutable_settings().dt = d.at(0);
    read(file, "/state/youngs_modulus", d);
    sim.mutable_settings().contact.youngs_modulus = d.at(0);
    read(file, "/state/reference_positions", st.reference_x);
    read(file, "/list/offset", st.list.offset);
    read(file, "/list/neighbour", st.list.neighbour);
    read(file, "/list/image", st.list.image);
    read(file, "/list/hx", st.list.hx);
    read(file, "/list/hy", st.list.hy);
    read(file, "/list/hz", st.list.hz);
    read(file, "/list/shift", d);
    for (std::size_t c = 0; c < 27; ++c)
      st.list.shift[c] = at(d, c);
    read(file, "/walls/point", d);
    if (d.size() != 3 * sim.n_flat_walls())
      throw std::runtime_error("HDF5 checkpoint: flat wall count differs from the scene");
    std::vector<double> v, f, r;
    read(file, "/walls/velocity", v);
    read(file, "/walls/force", f);
    read(file, "/walls/reference", r);
    st.wall_history.resize(sim.n_flat_walls());
    st.wall_reference.resize(sim.n_flat_walls());
    for (std::size_t w = 0; w < sim.n_flat_walls(); ++w)
    {
      sim.flat_wall(w).point = at(d, w);
      sim.flat_wall(w).velocity = at(v, w);
      sim.flat_wall(w).force = at(f, w);
      st.wall_reference[w] = at(r, w);
      read(file, "/walls/history_" + std::to_string(w), st.wall_history[w]);
    }
    read(file, "/groups/velocity", d);
    if (d.size() != 3 * sim.n_rigid_groups())
      throw std::runtime_error("HDF5 checkpoint: rigid group count differs from the scene");
    std::vector<double> gd, gc, gl;
    read(file, "/groups/displacement", gd);
    read(file, "/groups/contact_force", gc);
    read(file, "/groups/lubrication_force", gl);
    for (std::size_t g = 0; g < sim.n_rigid_groups(); ++g)
    {
      RigidGroup& G = sim.rigid_group(g);
      G.velocity = at(d, g);
      G.displacement = at(gd, g);
      G.contact_force = at(gc, g);
      G.lubrication_force = at(gl, g);
      read(file, "/groups/members_" + std::to_string(g), k);
      G.members.assign(k.begin(), k.end());
    }
  }
  catch (...)
  {
    H5Fclose(file);
    throw;
  }
  H5Fclose(file);
  sim.resume();
}

}  // namespace viscol::dem
