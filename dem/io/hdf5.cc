#include "dem/io/hdf5.h"

#include "coupling/common/checksum.h"
#include "coupling/common/hdf5_table.h"
#include "coupling/common/parameters.h"
#include "coupling/common/temporary_file.h"

#include <hdf5.h>
#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <vector>

namespace viscol::dem
{
namespace
{
constexpr char trailer_magic[9] = "VCKSUM01";
constexpr std::size_t trailer_size = 16;
constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();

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

/// HDF5 prints its error stack to stderr by default; the errors are reported as one line here.
void silence_hdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

[[noreturn]] void bad(const std::string& path, const std::string& why)
{
  throw InputError(path + ": not a usable checkpoint: " + why);
}

std::string read_bytes(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError(path + ": cannot open the checkpoint");
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void append_trailer(const std::string& path)
{
  const std::string bytes = read_bytes(path);
  const std::uint64_t h = fnv1a(bytes.data(), bytes.size());
  std::ofstream out(path, std::ios::binary | std::ios::app);
  out.write(trailer_magic, 8);
  unsigned char b[8];
  for (int k = 0; k < 8; ++k)
    b[k] = static_cast<unsigned char>(h >> (8 * k));
  out.write(reinterpret_cast<const char*>(b), 8);
  out.close();
  if (!out)
    throw std::runtime_error("HDF5 checkpoint: cannot write the trailer of " + path);
}

/// Refuses a file whose trailer is missing or whose hash differs (truncated, altered).
void verify(const std::string& path)
{
  const std::string bytes = read_bytes(path);
  if (bytes.size() < trailer_size + 8 ||
      std::memcmp(bytes.data() + bytes.size() - trailer_size, trailer_magic, 8) != 0)
    bad(path, "truncated or not written by viscol (no checksum trailer)");
  std::uint64_t stored = 0;
  for (int k = 0; k < 8; ++k)
    stored |= static_cast<std::uint64_t>(
                  static_cast<unsigned char>(bytes[bytes.size() - 8 + k]))
              << (8 * k);
  if (fnv1a(bytes.data(), bytes.size() - trailer_size) != stored)
    bad(path, "checksum mismatch (the file is damaged)");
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
  if (n > 0 && H5Dwrite(set, h5_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    throw std::runtime_error("HDF5 checkpoint: cannot write " + name);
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

/// Reads a 1-D dataset; `expected` (npos: any) is the size it must have.
template <typename T>
void read(hid_t file, const std::string& path, const std::string& name, std::vector<T>& v,
          std::size_t expected = npos)
{
  if (H5Lexists(file, name.c_str(), H5P_DEFAULT) <= 0)
    bad(path, "missing dataset " + name);
  const hid_t set = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  if (set < 0)
    bad(path, "cannot open dataset " + name);
  const hid_t space = H5Dget_space(set);
  hsize_t n = 0;
  const int rank = space < 0 ? -1 : H5Sget_simple_extent_ndims(space);
  if (rank != 1 || H5Sget_simple_extent_dims(space, &n, nullptr) != 1 ||
      n > (std::size_t{1} << 34) || (expected != npos && n != expected))
  {
    if (space >= 0)
      H5Sclose(space);
    H5Dclose(set);
    bad(path, name + " has " + std::to_string(n) + " values" +
                  (expected != npos ? ", the scene needs " + std::to_string(expected) : ""));
  }
  v.resize(n);
  const herr_t e = n > 0 ? H5Dread(set, h5_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) : 0;
  H5Sclose(space);
  H5Dclose(set);
  if (e < 0)
    bad(path, "cannot read " + name);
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

std::vector<std::uint8_t> bytes_of(const std::string& s) { return {s.begin(), s.end()}; }

std::string joined(const std::vector<std::string>& names)
{
  std::string s;
  for (const auto& n : names)
    s += n + "\n";
  return s;
}

bool valid_name(const std::string& n)
{
  if (n.empty() || n.size() > 64)
    return false;
  for (char c : n)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
      return false;
  return true;
}

void write_scene(hid_t file, const SceneData& d)
{
  std::vector<std::string> rn, in, tn;
  for (const auto& [k, v] : d.reals)
  {
    rn.push_back(k);
    write(file, "/scene/real/" + k, v, "-");
  }
  for (const auto& [k, v] : d.integers)
  {
    in.push_back(k);
    write(file, "/scene/integer/" + k, v, "-");
  }
  for (const auto& [k, v] : d.texts)
  {
    tn.push_back(k);
    write(file, "/scene/text/" + k, bytes_of(v), "-");
  }
  write(file, "/scene/index/real", bytes_of(joined(rn)), "-");
  write(file, "/scene/index/integer", bytes_of(joined(in)), "-");
  write(file, "/scene/index/text", bytes_of(joined(tn)), "-");
}

std::vector<std::string> index(hid_t file, const std::string& path, const std::string& kind)
{
  std::vector<std::uint8_t> b;
  read(file, path, "/scene/index/" + kind, b);
  std::vector<std::string> names;
  std::string cur;
  for (std::uint8_t c : b)
    if (c == '\n')
    {
      if (!valid_name(cur))
        bad(path, "bad entry name in /scene/index/" + kind);
      names.push_back(cur);
      cur.clear();
    }
    else
      cur += static_cast<char>(c);
  if (!cur.empty())
    bad(path, "bad /scene/index/" + kind);
  return names;
}

SceneData read_scene(hid_t file, const std::string& path)
{
  SceneData d;
  for (const auto& n : index(file, path, "real"))
    read(file, path, "/scene/real/" + n, d.reals[n]);
  for (const auto& n : index(file, path, "integer"))
    read(file, path, "/scene/integer/" + n, d.integers[n]);
  for (const auto& n : index(file, path, "text"))
  {
    std::vector<std::uint8_t> b;
    read(file, path, "/scene/text/" + n, b);
    d.texts[n] = std::string(b.begin(), b.end());
  }
  return d;
}

/// Opens a verified checkpoint read-only.
hid_t open(const std::string& path)
{
  silence_hdf5();
  verify(path);
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0)
    bad(path, "HDF5 cannot open it");
  return file;
}

void write_simulation(hid_t file, Simulation& sim)
{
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
  write(file, "/state/far_lubrication", st.far_held, "N (3 n), N m (3 n)");
  write(file, "/state/far_wait", std::vector<std::int64_t>{st.far_wait}, "steps");
  write(file, "/state/sweep_entry", st.sweep_entry, "-");
  write(file, "/state/sweep_count", st.sweep_count, "-");
  write(file, "/state/sweep_factor", st.sweep_factor, "kg");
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
}

/// Reads into temporaries, checks every size and index, then assigns (a bad file leaves the
/// simulation as it was).
void read_simulation(hid_t file, const std::string& path, Simulation& sim)
{
  sim.resolve_lubrication_integration();  // `automatic` picks its scheme as initialise() would
  const std::size_t n = sim.particles().size();
  const std::size_t n_walls = sim.n_flat_walls(), n_groups = sim.n_rigid_groups();
  ParticleSet p = sim.particles();
  particle_arrays(p, [&](const char* name, std::vector<double>& v, const char*) {
    read(file, path, std::string("/particles/") + name, v, n);
  });
  for (const auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz, &p.fx, &p.fy,
                        &p.fz, &p.tx, &p.ty, &p.tz, &p.radius, &p.mass, &p.inv_mass,
                        &p.inv_inertia})
    for (double x : *v)
      if (!std::isfinite(x))
        bad(path, "a particle value is not finite");
  for (std::size_t i = 0; i < n; ++i)
    if (!(p.radius[i] > 0) || !(p.mass[i] > 0))
      bad(path, "particle " + std::to_string(i) + " has no positive radius or mass");
  read(file, path, "/particles/group", p.group, n);
  read(file, path, "/particles/id", p.id, n);
  for (int g : p.group)
    if (g < free_particle || g >= static_cast<int>(n_groups))
      bad(path, "/particles/group holds a group the scene does not have");
  std::vector<double> time, dt, E, ref;
  std::vector<std::int64_t> steps;
  read(file, path, "/state/time", time, 1);
  read(file, path, "/state/step", steps, 1);
  read(file, path, "/state/dt", dt, 1);
  read(file, path, "/state/youngs_modulus", E, 1);
  if (!(dt[0] > 0) || !(E[0] > 0) || steps[0] < 0 || !std::isfinite(time[0]))
    bad(path, "bad time, step, time step or modulus");
  read(file, path, "/state/reference_positions", ref, 3 * n);
  const Lubrication& lub = sim.settings().lubrication;
  const bool explicit_lub =
      lub.active() && lub.integration == LubricationIntegration::explicit_forces;
  std::vector<double> far;
  std::vector<std::int64_t> far_wait;
  read(file, path, "/state/far_lubrication", far, explicit_lub ? 6 * n : 0);
  read(file, path, "/state/far_wait", far_wait, 1);
  for (double x : far)
    if (!std::isfinite(x))
      bad(path, "a held far-pair lubrication force is not finite");
  if (far_wait[0] < 0 || far_wait[0] > lub.far_interval)
    bad(path, "/state/far_wait is outside 0 .. dem/lubrication_far_interval");
  NeighbourList list;
  read(file, path, "/list/offset", list.offset, n + 1);
  if (list.offset.front() != 0)
    bad(path, "/list/offset does not start at 0");
  for (std::size_t i = 0; i < n; ++i)
    if (list.offset[i + 1] < list.offset[i])
      bad(path, "/list/offset is not ascending");
  const std::size_t n_entries = list.offset.back();
  read(file, path, "/list/neighbour", list.neighbour, n_entries);
  read(file, path, "/list/image", list.image, n_entries);
  read(file, path, "/list/hx", list.hx, n_entries);
  read(file, path, "/list/hy", list.hy, n_entries);
  read(file, path, "/list/hz", list.hz, n_entries);
  for (std::size_t e = 0; e < n_entries; ++e)
    if (list.neighbour[e] >= n || list.image[e] >= 27)
      bad(path, "/list holds a neighbour or image index out of range");
  // Exact lubrication: the sweep's held pairs and factors (absent in checkpoints written before
  // they were held: the sweep then refreshes them at the first step).
  const bool exact_lub = lub.active() && lub.integration == LubricationIntegration::exact;
  std::vector<std::uint32_t> sweep_entry, sweep_count;
  std::vector<double> sweep_factor;
  const bool has_sweep = H5Lexists(file, "/state/sweep_count", H5P_DEFAULT) > 0;
  if (has_sweep)
  {
    read(file, path, "/state/sweep_entry", sweep_entry, exact_lub ? n_entries : 0);
    read(file, path, "/state/sweep_count", sweep_count, exact_lub ? n : 0);
    read(file, path, "/state/sweep_factor", sweep_factor, exact_lub ? 4 * n_entries : 0);
    for (std::size_t i = 0; i < sweep_count.size(); ++i)
    {
      const std::uint32_t a = list.offset[i], b = list.offset[i + 1];
      if (sweep_count[i] > b - a)
        bad(path, "/state/sweep_count exceeds a row of the neighbour list");
      for (std::uint32_t k = a; k < a + sweep_count[i]; ++k)
        if (sweep_entry[k] < a || sweep_entry[k] >= b)
          bad(path, "/state/sweep_entry points outside its row of the neighbour list");
    }
    for (double f : sweep_factor)
      if (!std::isfinite(f))
        bad(path, "a held lubrication factor is not finite");
  }
  std::vector<double> d;
  read(file, path, "/list/shift", d, 81);
  for (std::size_t c = 0; c < 27; ++c)
    list.shift[c] = at(d, c);
  std::vector<double> wp, wv, wf, wr;
  read(file, path, "/walls/point", wp, 3 * n_walls);
  read(file, path, "/walls/velocity", wv, 3 * n_walls);
  read(file, path, "/walls/force", wf, 3 * n_walls);
  read(file, path, "/walls/reference", wr, 3 * n_walls);
  std::vector<std::vector<double>> wh(n_walls);
  for (std::size_t w = 0; w < n_walls; ++w)
    read(file, path, "/walls/history_" + std::to_string(w), wh[w], 3 * n);
  std::vector<double> gv, gd, gc, gl;
  read(file, path, "/groups/velocity", gv, 3 * n_groups);
  read(file, path, "/groups/displacement", gd, 3 * n_groups);
  read(file, path, "/groups/contact_force", gc, 3 * n_groups);
  read(file, path, "/groups/lubrication_force", gl, 3 * n_groups);
  std::vector<std::vector<std::int64_t>> members(n_groups);
  for (std::size_t g = 0; g < n_groups; ++g)
  {
    read(file, path, "/groups/members_" + std::to_string(g), members[g]);
    for (std::int64_t i : members[g])
      if (i < 0 || static_cast<std::size_t>(i) >= n || p.group[i] != static_cast<int>(g))
        bad(path, "/groups/members_" + std::to_string(g) + " does not match /particles/group");
  }
  // Everything checked: assign.
  sim.particles() = std::move(p);
  auto st = sim.state();
  st.time = time[0];
  st.steps = steps[0];
  sim.mutable_settings().dt = dt[0];
  sim.mutable_settings().contact.youngs_modulus = E[0];
  st.reference_x = std::move(ref);
  st.far_held = std::move(far);
  st.far_wait = far_wait[0];
  if (has_sweep)
  {
    st.sweep_entry = std::move(sweep_entry);
    st.sweep_count = std::move(sweep_count);
    st.sweep_factor = std::move(sweep_factor);
  }
  else if (exact_lub)
    st.far_wait = 0;  // refresh the sweep's factors at the next step
  st.list.offset = std::move(list.offset);
  st.list.neighbour = std::move(list.neighbour);
  st.list.image = std::move(list.image);
  st.list.hx = std::move(list.hx);
  st.list.hy = std::move(list.hy);
  st.list.hz = std::move(list.hz);
  st.list.shift = list.shift;
  st.wall_history = std::move(wh);
  st.wall_reference.resize(n_walls);
  for (std::size_t w = 0; w < n_walls; ++w)
  {
    sim.flat_wall(w).point = at(wp, w);
    sim.flat_wall(w).velocity = at(wv, w);
    sim.flat_wall(w).force = at(wf, w);
    st.wall_reference[w] = at(wr, w);
  }
  for (std::size_t g = 0; g < n_groups; ++g)
  {
    RigidGroup& G = sim.rigid_group(g);
    G.velocity = at(gv, g);
    G.displacement = at(gd, g);
    G.contact_force = at(gc, g);
    G.lubrication_force = at(gl, g);
    G.members.assign(members[g].begin(), members[g].end());
  }
}
}  // namespace

double SceneData::real(const std::string& name) const { return real_array(name, 1)[0]; }

std::int64_t SceneData::integer(const std::string& name) const
{
  const auto& v = integer_array(name);
  if (v.size() != 1)
    throw InputError("checkpoint: /scene/integer/" + name + " is not one value");
  return v[0];
}

const std::vector<double>& SceneData::real_array(const std::string& name) const
{
  const auto it = reals.find(name);
  if (it == reals.end())
    throw InputError("checkpoint: missing /scene/real/" + name);
  return it->second;
}

const std::vector<double>& SceneData::real_array(const std::string& name, std::size_t size) const
{
  const auto& v = real_array(name);
  if (v.size() != size)
    throw InputError("checkpoint: /scene/real/" + name + " holds " + std::to_string(v.size()) +
                     " values, expected " + std::to_string(size));
  return v;
}

const std::vector<std::int64_t>& SceneData::integer_array(const std::string& name) const
{
  const auto it = integers.find(name);
  if (it == integers.end())
    throw InputError("checkpoint: missing /scene/integer/" + name);
  return it->second;
}

const std::string& SceneData::text(const std::string& name) const
{
  const auto it = texts.find(name);
  if (it == texts.end())
    throw InputError("checkpoint: missing /scene/text/" + name);
  return it->second;
}

void write_checkpoint(Simulation& sim, const std::string& path) { write_checkpoint(&sim, path, {}); }

void write_checkpoint(Simulation* sim, const std::string& path, const SceneData& scene)
{
  const std::lock_guard<std::recursive_mutex> lock(hdf5_mutex());  // hdf5_table.h
  auto check_name = [](const std::string& k) {
    if (!valid_name(k))
      throw std::logic_error("checkpoint: bad scene entry name " + k);
  };
  for (const auto& kv : scene.reals)
    check_name(kv.first);
  for (const auto& kv : scene.integers)
    check_name(kv.first);
  for (const auto& kv : scene.texts)
    check_name(kv.first);
  if (sim && !sim->initialised())
    sim->initialise();
  silence_hdf5();
  const std::string tmp = temporary_name_beside(path);
  const hid_t file = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0)
    throw std::runtime_error("HDF5 checkpoint: cannot create " + tmp);
  try
  {
    write(file, "/format/version", std::vector<std::int64_t>{1}, "-");
    write(file, "/format/has_simulation", std::vector<std::int64_t>{sim ? 1 : 0}, "-");
    if (sim)
      write_simulation(file, *sim);
    write_scene(file, scene);
  }
  catch (...)
  {
    H5Fclose(file);
    std::remove(tmp.c_str());
    throw;
  }
  if (H5Fclose(file) < 0)
  {
    std::remove(tmp.c_str());
    throw std::runtime_error("HDF5 checkpoint: cannot close " + tmp);
  }
  append_trailer(tmp);
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
  {
    std::remove(tmp.c_str());
    throw std::runtime_error("HDF5 checkpoint: cannot rename " + tmp + " to " + path);
  }
}

bool checkpoint_has_simulation(const std::string& path)
{
  const std::lock_guard<std::recursive_mutex> lock(hdf5_mutex());  // hdf5_table.h
  const hid_t file = open(path);
  std::vector<std::int64_t> v;
  try
  {
    read(file, path, "/format/has_simulation", v, 1);
  }
  catch (...)
  {
    H5Fclose(file);
    throw;
  }
  H5Fclose(file);
  return v[0] == 1;
}

SceneData read_scene_data(const std::string& path)
{
  const std::lock_guard<std::recursive_mutex> lock(hdf5_mutex());  // hdf5_table.h
  const hid_t file = open(path);
  try
  {
    SceneData d = read_scene(file, path);
    H5Fclose(file);
    return d;
  }
  catch (...)
  {
    H5Fclose(file);
    throw;
  }
}

void read_checkpoint(Simulation& sim, const std::string& path)
{
  const std::lock_guard<std::recursive_mutex> lock(hdf5_mutex());  // hdf5_table.h
  if (sim.initialised())
    throw std::logic_error("read_checkpoint needs a scene that is not initialised yet");
  const hid_t file = open(path);
  try
  {
    read_simulation(file, path, sim);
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
