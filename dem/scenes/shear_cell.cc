// The shear cell: packing and walls, the sampled run with steady-state detection, and results.

#include "dem/scenes/shear_cell.h"

#include "coupling/common/hdf5_table.h"
#include "coupling/common/output.h"
#include "dem/io/checkpoint.h"
#include "dem/io/hdf5.h"
#include "dem/contact/restitution.h"
#include "dem/measure/fabric.h"
#include "dem/measure/profiles.h"
#include "dem/measure/steady_state.h"
#include "dem/measure/wall_stress.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <cmath>
#include <iomanip>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

namespace viscol::dem
{
namespace
{
constexpr double lattice_clearance = 1.01;  // spacing / (sum of radii) when placing grains
constexpr double wall_jitter = 0.25;        // wall grain offsets along x, in smallest diameters
constexpr double expected_phi = 0.6;        // for the expected gap (dimensionless control)
// Deposit column lattice. A denser lattice (0.85 d_max, jittered) was tried: the round-robin
// deposit then stair-cases on its neighbours and reaches only phi 0.27; columns that never touch
// laterally (spacing >= 1.01 d_max) stack to phi ~0.37.
constexpr double column_jitter = 0.0;       // lateral jitter of a grain, in column spacings

/// Mean volume of a sphere with diameter uniform in [a, b]: pi/6 <d^3>, <d^3> = (b^4-a^4)/(4(b-a)).
double mean_sphere_volume(double a, double b)
{
  const double d3 = b > a ? (b * b * b * b - a * a * a * a) / (4 * (b - a)) : a * a * a;
  return pi / 6.0 * d3;
}

struct Cell
{
  double L = 0, area = 0;      // m, periodic size in y and z; m^2
  double x_top0 = 0;           // m, initial top wall plane (the bottom plane is x = 0)
  std::size_t bottom = 0, top = 0;  // rigid group indices
  std::size_t n_wall = 0;
  double top_mass = 0;         // kg, mass of the top wall's grains
  double phi_deposit = 0, phi_initial = 0;
  double max_overlap = -1e300;  // -, largest overlap / smaller radius in the built packing  // -, bed solid fraction of the deposit, as started
};

/// Grains in columns on a square lattice (offset by half a spacing from the wall grains),
/// stacked along x with a small clearance: no overlap at all. Walls: one square layer of grains
/// each, jittered along x by up to wall_jitter d_min. Returns the particle set and geometry.
Cell build_cell(const ShearCellSettings& cs, const Material& m, double U_w, ParticleSet& p,
                std::vector<std::size_t>& bottom_ids, std::vector<std::size_t>& top_ids)
{
  std::mt19937_64 rng(cs.seed);
  std::uniform_real_distribution<double> diam(m.d_min, m.d_max), unit(-1.0, 1.0);
  const double s = lattice_clearance * m.d_max;
  const int n_w = std::max(3, static_cast<int>(std::lround(cs.lateral_size * m.d_mean() / s)));
  Cell c;
  c.L = n_w * s;
  c.area = c.L * c.L;
  const double x0 = wall_jitter * m.d_min + 0.5 * m.d_max + 0.5 * s;
  // Deposit: columns on a square lattice (offset by half a spacing from the wall grains),
  // filled round-robin in random order; each grain sits at the lowest x that clears every grain
  // already placed in its own and the 8 neighbouring columns (periodic) by lattice_clearance.
  const int n_c = std::max(1, static_cast<int>(std::floor(c.L / s + 1e-9)));
  const double sc = c.L / n_c;
  const std::size_t n_col = static_cast<std::size_t>(n_c) * n_c;
  struct Grain { double x, y, z, r; };
  std::vector<Grain> free;
  free.reserve(cs.n_particles);
  std::vector<std::vector<std::size_t>> column(n_col);
  std::vector<std::size_t> order(n_col);
  for (std::size_t k = 0; k < n_col; ++k)
    order[k] = k;
  auto periodic = [&](double dl) { return dl - c.L * std::round(dl / c.L); };
  for (std::size_t k = 0; k < cs.n_particles; ++k)
  {
    if (k % n_col == 0)
      std::shuffle(order.begin(), order.end(), rng);
    const std::size_t col = order[k % n_col];
    const int ci = static_cast<int>(col % n_c), ck = static_cast<int>(col / n_c);
    const double r = 0.5 * diam(rng);
    const double y = (ci + 0.5 + column_jitter * unit(rng)) * sc;
    const double z = (ck + 0.5 + column_jitter * unit(rng)) * sc;
    double x = x0;
    for (int di = -1; di <= 1; ++di)
      for (int dk = -1; dk <= 1; ++dk)
      {
        const std::size_t nb = static_cast<std::size_t>((ci + di + n_c) % n_c) +
                               static_cast<std::size_t>((ck + dk + n_c) % n_c) * n_c;
        for (std::size_t j : column[nb])
        {
          const Grain& g = free[j];
          const double dy = periodic(y - g.y), dz = periodic(z - g.z);
          const double need = lattice_clearance * (r + g.r);
          const double rho2 = dy * dy + dz * dz;
          if (rho2 < need * need)
            x = std::max(x, g.x + std::sqrt(need * need - rho2));
        }
      }
    column[col].push_back(free.size());
    free.push_back({x, y, z, r});
  }
  // Stretch along x (creates no overlap) towards the target initial solid fraction.
  double lo = free.front().x - free.front().r, hi = lo, x_min = free.front().x, x_max = x_min;
  double volume = 0;
  for (const auto& g : free)
  {
    lo = std::min(lo, g.x - g.r);
    hi = std::max(hi, g.x + g.r);
    x_min = std::min(x_min, g.x);
    x_max = std::max(x_max, g.x);
    volume += 4.0 / 3.0 * pi * g.r * g.r * g.r;
  }
  const double span = x_max - x_min;
  const double phi_deposit = volume / (c.area * (hi - lo));
  if (cs.initial_solid_fraction < phi_deposit && span > 0)
  {
    const double f = (volume / (c.area * cs.initial_solid_fraction) - (hi - lo - span)) / span;
    for (auto& g : free)
      g.x = x_min + f * (g.x - x_min);
    hi = lo + (hi - lo - span) + f * span;
  }
  c.phi_initial = volume / (c.area * (hi - lo));
  c.phi_deposit = phi_deposit;
  c.x_top0 = hi + wall_jitter * m.d_min + (0.5 + 0.01) * m.d_max;
  const double rho = m.rho_p;
  // Wall grains first (ids 0 .. n_wall-1: bottom then top), free grains after.
  for (int w = 0; w < 2; ++w)
    for (int i = 0; i < n_w; ++i)
      for (int k = 0; k < n_w; ++k)
      {
        const double r = 0.5 * diam(rng);
        const double xw = (w == 0 ? 0.0 : c.x_top0) + wall_jitter * m.d_min * unit(rng);
        const Vec3 v = w == 0 ? Vec3{0, 0, U_w} : Vec3{};
        const std::size_t idx = p.add({xw, i * s, k * s}, r, rho, v);
        (w == 0 ? bottom_ids : top_ids).push_back(static_cast<std::size_t>(p.id[idx]));
        if (w == 1)
          c.top_mass += p.mass[idx];
      }
  c.n_wall = p.size();
  // Largest overlap of the built packing (free grains among themselves and with wall grains),
  // relative to the smaller radius: brute force, periodic in y and z.
  std::vector<Grain> all(free);
  for (std::size_t i = 0; i < p.size(); ++i)
    all.push_back({p.x[i], p.y[i], p.z[i], p.radius[i]});
  for (std::size_t i = 0; i < free.size(); ++i)
    for (std::size_t j = i + 1; j < all.size(); ++j)
    {
      const double dx = all[i].x - all[j].x;
      const double rs = all[i].r + all[j].r;
      if (std::abs(dx) >= rs)
        continue;
      const double dy = periodic(all[i].y - all[j].y), dz = periodic(all[i].z - all[j].z);
      const double dist = std::sqrt(dx * dx + dy * dy + dz * dz);
      c.max_overlap = std::max(c.max_overlap, (rs - dist) / std::min(all[i].r, all[j].r));
    }
  // Linear profile with the wall already moving (the shear cell of the paper's section 2.3).
  for (const auto& g : free)
    p.add({g.x, g.y, g.z}, g.r, rho, {0, 0, U_w * std::max(0.0, 1.0 - g.x / c.x_top0)});
  return c;
}

SimulationSettings make_cell_settings(const ShearCellSettings& cs, const Material& m, double E,
                                      double eta_f, double U_w, double h, double L, double x_top)
{
  SimulationSettings s;
  s.contact.youngs_modulus = E;
  s.contact.poisson_ratio = m.poisson_ratio;
  s.contact.mu_p = m.mu_p;
  s.contact.clip_attractive = false;
  s.contact.alpha = alpha_from_restitution(m.restitution, false);
  if (eta_f > 0)
  {
    s.lubrication = cs.lubrication_scheme;  // theta_c, tangential, integration, far_interval
    s.lubrication.eta_f = eta_f;
    s.lubrication.gap_min = cs.gap_min * m.d_mean();
    s.lubrication.gap_max = cs.gap_max * m.d_mean();
    s.lubrication.use_G_f = cs.use_G_f;
  }
  if (cs.drag && eta_f > 0)
  {
    // u_f,z(x) = U_w (1 - x / h): U_w at the bottom wall plane x = 0, 0 at the top plane.
    s.drag.enabled = true;
    s.drag.eta_f = eta_f;
    set_shear_profile(s.drag, U_w, h);
  }
  s.domain.lo = {-2 * m.d_max, 0, 0};
  s.domain.hi = {x_top + 2 * m.d_max, L, L};
  s.domain.periodic = {false, true, true};
  s.time_step_safety = cs.time_step_safety;
  return s;
}

/// The two walls as rigid groups of the sorted simulation (wall grains carry the ids
/// 0 .. n_wall-1, bottom first): the bottom one moving at (0, 0, U_bottom), the top one a servo
/// in x under sigma. Returns {bottom group, top group}.
std::pair<std::size_t, std::size_t> add_walls(Simulation& sim, const ShearCellSettings& cs,
                                              const Cell& cell, std::size_t n_bottom,
                                              double U_bottom, double t_inertial)
{
  std::vector<std::size_t> bottom, top;
  const ParticleSet& ps = sim.particles();
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.id[i] < static_cast<std::int64_t>(n_bottom))
      bottom.push_back(i);
    else if (ps.id[i] < static_cast<std::int64_t>(cell.n_wall))
      top.push_back(i);
  RigidGroup gb;
  gb.velocity = {0, 0, U_bottom};
  RigidGroup gt;
  gt.force_controlled = {true, false, false};
  gt.external_force = {-cs.sigma * cell.area, 0, 0};
  gt.mass = cs.servo_mass * cell.top_mass;
  gt.damping = gt.mass / (cs.servo_response_time * t_inertial);
  const std::size_t ib = sim.add_rigid_group(bottom, gb);
  return {ib, sim.add_rigid_group(top, gt)};
}

/// Dry pre-compaction: the built packing (phi ~0.25-0.35 for wide size ranges) is pressed by the
/// servo wall at sigma with the walls at rest, the grains frictional and dry (no lubrication, no
/// drag), until the gap changes by less than 1e-4 h per inertial time d / sqrt(sigma / rho_p)
/// (at most `max_inertial_times`). The grains' positions are updated in `p` (matched by id)
/// and the new top-wall plane is returned. Without it a lubricated cell compacts against the
/// fluid for several strains before its steady state can start.
struct Compaction
{
  double x_top = 0, inertial_times = 0;
  long steps = 0;
  bool settled = false, sheared = false;
};

/// Checkpoints of the pre-compaction (scene stage "precompacting", docs/checkpoints.md): the
/// Checkpointer is polled once per inertial time with the step count of the pre-compaction;
/// `stamp` adds the run's own entries (wall time used so far) to the scene data.
struct CompactionCheckpoint
{
  Checkpointer* ck = nullptr;
  std::function<void(SceneData&)> stamp;
  std::function<void(const std::string&)> log;
};

Compaction precompact(const ShearCellSettings& cs, const Material& m, double E, const Cell& cell,
                      double h_expected, ParticleSet& p, std::size_t n_bottom, double t_inertial,
                      double U_w, double dry_shear_strain, const CompactionCheckpoint& io)
{
  constexpr double max_inertial_times = 400;
  constexpr double settle_tolerance = 1e-4;  // relative change of h per inertial time
  const double sigma = cs.sigma;
  Simulation sim(make_cell_settings(cs, m, E, 0.0, 0.0, h_expected, cell.L, cell.x_top0));
  sim.particles() = p;
  ParticleSet& q = sim.particles();
  for (std::size_t i = 0; i < q.size(); ++i)
    q.vx[i] = q.vy[i] = q.vz[i] = q.wx[i] = q.wy[i] = q.wz[i] = 0;
  sim.sort_spatially();
  const auto [ib, it] = add_walls(sim, cs, cell, n_bottom, 0.0, t_inertial);
  sim.mutable_settings().impact_speed =
      std::max(2 * std::sqrt(sigma / m.rho_p), 2 * U_w / h_expected * m.d_max);
  const TimeStepEstimate est = sim.time_step_estimate();
  sim.mutable_settings().dt = est.stable;
  const long per = std::max(1L, static_cast<long>(std::lround(t_inertial / est.stable)));
  const RigidGroup& tp = sim.rigid_group(it);
  // The loop's state (with the simulation's, all a "precompacting" checkpoint holds).
  Compaction c;
  int k_done = 0;                  // inertial times of pressing done
  double h_prev = cell.x_top0;     // m, gap one inertial time earlier
  bool pressed = false;            // the pressing has ended (settled or at max_inertial_times)
  long shear_done = 0;             // steps of the dry shear done
  double h0 = 0;                   // m, gap at the start of the dry shear
  Checkpointer* ck = io.ck;
  const bool restart =
      ck && ck->restarting() && ck->restored().text("stage") == "precompacting";
  if (restart)
  {
    const SceneData& R = ck->restored();
    k_done = static_cast<int>(R.integer("precompact_k"));
    h_prev = R.real("precompact_h_prev");
    c.steps = static_cast<long>(R.integer("precompact_steps"));
    c.inertial_times = k_done;
    c.settled = R.integer("precompact_settled") != 0;
    pressed = R.integer("precompact_pressed") != 0;
    shear_done = static_cast<long>(R.integer("precompact_shear_steps"));
    h0 = R.real("precompact_h0");
    if (k_done < 0 || k_done > max_inertial_times || c.steps < 0 || shear_done < 0 ||
        (shear_done > 0 && !pressed))
      throw InputError("checkpoint/restart: " + ck->path() +
                       " is not a usable checkpoint (pre-compaction state out of range)");
    read_checkpoint(sim, ck->path());
    if (sim.step_count() != c.steps)
      throw InputError("checkpoint/restart: " + ck->path() +
                       " is not a usable checkpoint (pre-compaction step count)");
    if (io.log)
      io.log("restart from " + ck->path() + " in the pre-compaction at step " +
             std::to_string(c.steps) +
             (pressed ? " (dry shear, " + std::to_string(shear_done) + " steps done)"
                      : " (pressing, " + std::to_string(k_done) + " inertial times done)"));
  }
  else
    sim.initialise();
  const auto poll = [&] {
    if (!ck)
      return;
    ck->poll(&sim, c.steps, [&](SceneData& d) {
      if (io.stamp)
        io.stamp(d);
      d.texts["stage"] = "precompacting";
      d.set_integer("precompact_k", k_done);
      d.set("precompact_h_prev", h_prev);
      d.set_integer("precompact_steps", c.steps);
      d.set_integer("precompact_settled", c.settled ? 1 : 0);
      d.set_integer("precompact_pressed", pressed ? 1 : 0);
      d.set_integer("precompact_shear_steps", shear_done);
      d.set("precompact_h0", h0);
    });
  };
  for (int k = k_done + 1; !pressed && k <= max_inertial_times; ++k)
  {
    for (long j = 0; j < per; ++j)
      sim.step();
    c.steps += per;
    c.inertial_times = k;
    k_done = k;
    const double h = cell.x_top0 + tp.displacement.x;
    if (k >= 5 && std::abs(h - h_prev) < settle_tolerance * h)
    {
      c.settled = true;
      break;
    }
    h_prev = h;
    poll();  // once per inertial time, between two of them
  }
  pressed = true;
  // Then, for a lubricated cell, a dry shear at U_w for `dry_shear_strain`: the packing dilates
  // to (near) the dry steady state at the target rate, so that the fluid has only the last part
  // of the dilation to resist.
  if (dry_shear_strain > 0)
  {
    if (!restart || shear_done == 0)  // a restart inside the dry shear has this state already
    {
      h0 = cell.x_top0 + tp.displacement.x;
      for (std::size_t i = 0; i < q.size(); ++i)
        if (q.id[i] >= static_cast<std::int64_t>(cell.n_wall))
          q.vz[i] = U_w * std::max(0.0, 1.0 - q.x[i] / h0);
    }
    sim.rigid_group(ib).velocity = {0, 0, U_w};
    const long n = static_cast<long>(std::ceil(dry_shear_strain * h0 / (U_w * est.stable)));
    while (shear_done < n)
    {
      const long chunk = std::min(per, n - shear_done);
      for (long j = 0; j < chunk; ++j)
        sim.step();
      shear_done += chunk;
      c.steps += chunk;
      if (shear_done < n)
        poll();  // once per inertial time inside the dry shear (none at its end)
    }
    c.sheared = true;
  }
  c.x_top = cell.x_top0 + tp.displacement.x;
  std::vector<std::size_t> at(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    at[static_cast<std::size_t>(p.id[i])] = i;
  for (std::size_t i = 0; i < q.size(); ++i)
  {
    const std::size_t j = at[static_cast<std::size_t>(q.id[i])];
    p.x[j] = q.x[i];
    p.y[j] = q.y[i];
    p.z[j] = q.z[i];
    p.vx[j] = q.vx[i];
    p.vy[j] = q.vy[i];
    p.vz[j] = q.vz[i];
    p.wx[j] = q.wx[i];
    p.wy[j] = q.wy[i];
    p.wz[j] = q.wz[i];
  }
  return c;
}

/// One sample of the cell (wall stresses averaged over the steps since the previous sample).
struct Series
{
  std::vector<double> t, strain, h, sigma, tau, tau_c, tau_v, sigma_v, sigma_top, tau_top, tau_bottom, mu,
      phi, shear_rate, Z_c, phi_NR, T_g;
  // the strong network (measure::strong_network_measures): shares of contacts and force, the
  // largest cluster's share of its grains
  std::vector<double> strong_contacts, strong_force, strong_cluster;
  std::vector<measure::Profile> profiles;
};

/// The sampled series with their units: written to time_series.h5 (group /time_series) and to
/// time_series.csv (same numbers, units in the first line).
std::vector<TableColumn> series_columns(const Series& s)
{
  return {{"t", "s", s.t},                 {"strain", "-", s.strain},
          {"h", "m", s.h},                 {"sigma", "Pa", s.sigma},
          {"tau", "Pa", s.tau},            {"tau_c", "Pa", s.tau_c},
          {"tau_v", "Pa", s.tau_v},        {"sigma_v", "Pa", s.sigma_v},
          {"sigma_top", "Pa", s.sigma_top}, {"tau_top", "Pa", s.tau_top},
          {"tau_bottom", "Pa", s.tau_bottom}, {"mu", "-", s.mu},
          {"phi", "-", s.phi},             {"shear_rate", "1/s", s.shear_rate},
          {"Z_c", "-", s.Z_c},             {"phi_NR", "-", s.phi_NR},
          {"T_g", "Pa", s.T_g},            {"strong_contacts", "-", s.strong_contacts},
          {"strong_force", "-", s.strong_force}, {"strong_cluster", "-", s.strong_cluster}};
}

std::string columns_csv(const std::vector<TableColumn>& columns)
{
  std::ostringstream o;
  o << std::setprecision(10) << "# units:";
  for (std::size_t c = 0; c < columns.size(); ++c)
    o << (c ? ", " : " ") << columns[c].name << ' ' << columns[c].unit;
  o << '\n';
  for (std::size_t c = 0; c < columns.size(); ++c)
    o << (c ? "," : "") << columns[c].name;
  o << '\n';
  const std::size_t rows = columns.empty() ? 0 : columns.front().values.size();
  for (std::size_t k = 0; k < rows; ++k)
  {
    for (std::size_t c = 0; c < columns.size(); ++c)
      o << (c ? "," : "") << columns[c].values[k];
    o << '\n';
  }
  return o.str();
}

/// Visits every scalar series with its checkpoint name (save and restore share the list).
template <typename S, typename F>
void series_arrays(S& s, F&& f)
{
  f("t", s.t); f("strain", s.strain); f("h", s.h); f("sigma", s.sigma); f("tau", s.tau);
  f("tau_c", s.tau_c); f("tau_v", s.tau_v); f("sigma_v", s.sigma_v); f("sigma_top", s.sigma_top);
  f("tau_top", s.tau_top); f("tau_bottom", s.tau_bottom); f("mu", s.mu); f("phi", s.phi);
  f("shear_rate", s.shear_rate); f("Z_c", s.Z_c); f("phi_NR", s.phi_NR); f("T_g", s.T_g);
}

/// The series and the per-sample profiles into checkpoint scene data (names "series_*").
void save_series(const Series& S, SceneData& d)
{
  series_arrays(S, [&](const char* n, const std::vector<double>& v) {
    d.reals[std::string("series_") + n] = v;
  });
  d.reals["series_strong_contacts"] = S.strong_contacts;
  d.reals["series_strong_force"] = S.strong_force;
  d.reals["series_strong_cluster"] = S.strong_cluster;
  std::vector<double> lo, width, phi, ux, uy, uz, count;
  std::vector<std::int64_t> size;
  for (const auto& p : S.profiles)
  {
    lo.push_back(p.lo);
    width.push_back(p.width);
    size.push_back(static_cast<std::int64_t>(p.size()));
    phi.insert(phi.end(), p.phi.begin(), p.phi.end());
    ux.insert(ux.end(), p.ux.begin(), p.ux.end());
    uy.insert(uy.end(), p.uy.begin(), p.uy.end());
    uz.insert(uz.end(), p.uz.begin(), p.uz.end());
    count.insert(count.end(), p.count.begin(), p.count.end());
  }
  d.reals["profile_lo"] = lo;
  d.reals["profile_width"] = width;
  d.integers["profile_size"] = size;
  d.reals["profile_phi"] = phi;
  d.reals["profile_ux"] = ux;
  d.reals["profile_uy"] = uy;
  d.reals["profile_uz"] = uz;
  d.reals["profile_count"] = count;
}

Series load_series(const SceneData& d)
{
  Series S;
  const std::size_t n = d.real_array("series_t").size();
  series_arrays(S, [&](const char* name, std::vector<double>& v) {
    v = d.real_array(std::string("series_") + name, n);
  });
  // Series added later: a checkpoint written before them restarts with them unknown (NaN)
  // for its earlier samples.
  for (auto [name, v] : {std::pair{"strong_contacts", &S.strong_contacts},
                         std::pair{"strong_force", &S.strong_force},
                         std::pair{"strong_cluster", &S.strong_cluster}})
  {
    const std::string key = std::string("series_") + name;
    *v = d.reals.count(key) ? d.real_array(key, n) : std::vector<double>(n, NAN);
  }
  const auto& size = d.integer_array("profile_size");
  if (size.size() != n)
    throw InputError("checkpoint: profile_size does not match the series");
  std::size_t total = 0;
  for (std::int64_t k : size)
  {
    if (k < 0 || k > (std::int64_t{1} << 24))
      throw InputError("checkpoint: bad profile_size");
    total += static_cast<std::size_t>(k);
  }
  const auto& lo = d.real_array("profile_lo", n);
  const auto& width = d.real_array("profile_width", n);
  const auto& phi = d.real_array("profile_phi", total);
  const auto& ux = d.real_array("profile_ux", total);
  const auto& uy = d.real_array("profile_uy", total);
  const auto& uz = d.real_array("profile_uz", total);
  const auto& count = d.real_array("profile_count", total);
  std::size_t at = 0;
  for (std::size_t k = 0; k < n; ++k)
  {
    measure::Profile p;
    p.lo = lo[k];
    p.width = width[k];
    const std::size_t m = static_cast<std::size_t>(size[k]);
    auto part = [&](const std::vector<double>& v) {
      return std::vector<double>(v.begin() + at, v.begin() + at + m);
    };
    p.phi = part(phi);
    p.ux = part(ux);
    p.uy = part(uy);
    p.uz = part(uz);
    p.count = part(count);
    at += m;
    S.profiles.push_back(std::move(p));
  }
  return S;
}

/// One step of the start-up ramp: the moving wall (group `wall`) goes to speed `u` and every free
/// grain's u_z gains the same rise of the linear profile, (u - U) (1 - x/h) (U: the wall's speed
/// before, h: the current gap). The bed's mean profile is raised with the wall: it cannot take
/// the momentum of a profile rho h U_w / 2 per area from the wall's shear stress alone (that
/// would take ~rho U_w^2 / (2 mu sigma) strain, ~10^3 at I_c 1), and a bed left behind shears in
/// a thin layer at the moving wall.
void raise_linear_profile(Simulation& sim, std::size_t wall, double u, double h)
{
  RigidGroup& g = sim.rigid_group(wall);
  const double du = u - g.velocity.z;
  g.velocity = {0, 0, u};
  if (du == 0)
    return;
  ParticleSet& P = sim.particles();
  const double inv_h = 1.0 / h;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (P.group[i] == free_particle)
      P.vz[i] += du * std::max(0.0, 1.0 - P.x[i] * inv_h);
}

/// The first sample after the start-up ramp: a sample holds the steps since the previous one,
/// so the first one counted is the first whose interval starts at or after the ramp's end.
std::size_t first_after_ramp(const Series& S, const WallRamp& ramp)
{
  std::size_t first = 0;
  while (first < S.t.size() && (first == 0 ? 0.0 : S.t[first - 1]) < ramp.duration)
    ++first;
  return first;
}

/// The steady window over the samples taken after the start-up ramp.
measure::SteadyWindow steady_after_ramp(const Series& S, const WallRamp& ramp,
                                        std::size_t min_samples)
{
  if (ramp.duration <= 0)
    return measure::detect_steady({&S.mu, &S.phi}, min_samples);
  const std::size_t first = first_after_ramp(S, ramp);
  const auto tail = [&](const std::vector<double>& v) {
    return std::vector<double>(v.begin() + static_cast<long>(first), v.end());
  };
  const std::vector<double> mu = tail(S.mu), phi = tail(S.phi);
  measure::SteadyWindow w = measure::detect_steady({&mu, &phi}, min_samples);
  w.start = std::min(w.start + first, S.t.empty() ? 0 : S.t.size() - 1);
  return w;
}

Measured measured(const std::vector<double>& x, std::size_t begin)
{
  const measure::MeanError e = measure::block_average(x, begin, x.size());
  return {e.mean, e.error};
}
}  // namespace

/// Expected gap of the cell: the grains' volume at phi 0.6 over the periodic area, plus one d.
static double expected_gap(const ShearCellSettings& cs, const Material& m)
{
  const double L = cs.lateral_size * m.d_mean();
  return cs.n_particles * mean_sphere_volume(m.d_min, m.d_max) / (expected_phi * L * L) +
         m.d_mean();
}

double ShearCellSettings::ramp_strain_for(const Material& m) const
{
  if (!(ramp_coefficient > 0))
    return ramp_strain;
  const double d = m.d_mean(), h = expected_gap(*this, m);
  const double I_c = control == Control::dimensionless
                         ? inertial_number
                         : wall_velocity / h * d / std::sqrt(sigma / m.rho_p);
  return std::max(ramp_strain, ramp_coefficient * std::pow(I_c, 1.5) * h / d);
}

namespace
{
/// The cell's controls: the wall speed and eta_f of the dimensionless targets (gamma_dot =
/// I_c / t_inertial over the expected gap, eta_f = I_v sigma / gamma_dot), and the contact
/// modulus E = min(E_material, sigma kappa^1.5).
struct CellControls
{
  double U_w = 0, eta_f = 0, E = 0, kappa = 0;
};

CellControls cell_controls(const ShearCellSettings& cs, const Material& m, double h_expected,
                           double t_inertial)
{
  CellControls c{cs.wall_velocity, m.eta_f, 0, 0};
  if (cs.control == ShearCellSettings::Control::dimensionless)
  {
    const double gamma_dot = cs.inertial_number / t_inertial;
    c.U_w = gamma_dot * h_expected;
    c.eta_f = cs.viscous_number * cs.sigma / gamma_dot;
  }
  c.E = std::min(m.youngs_modulus, cs.sigma * std::pow(cs.stiffness_number, 1.5));
  c.kappa = std::pow(c.E / cs.sigma, 2.0 / 3.0);
  if (c.kappa < cs.min_stiffness_number * (1 - 1e-9))
    throw InputError("shear_cell/stiffness_number: the material's modulus gives kappa = " +
                     std::to_string(c.kappa) + " below min_stiffness_number");
  return c;
}

/// The pre-compaction's outcome as a "shear"-stage checkpoint recorded it (the starting gap and
/// solid fraction into `cell`).
Compaction compaction_from_checkpoint(const SceneData& R, Cell& cell)
{
  cell.x_top0 = R.real("x_top0");
  cell.phi_initial = R.real("phi_initial");
  Compaction c;
  c.x_top = cell.x_top0;
  c.inertial_times = R.real("compaction_inertial_times");
  c.steps = static_cast<long>(R.integer("compaction_steps"));
  c.settled = R.integer("compaction_settled") != 0;
  c.sheared = R.integer("compaction_sheared") != 0;
  return c;
}

/// After the pre-compaction: the compacted gap, its solid fraction, and (unless it was sheared
/// dry already) the free grains on the linear profile of the starting wall speed U_start (0 with
/// a start-up ramp).
void start_after_compaction(ParticleSet& p, Cell& cell, const Compaction& c, double U_start)
{
  cell.x_top0 = c.x_top;
  double volume = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.id[i] >= static_cast<std::int64_t>(cell.n_wall))
    {
      volume += 4.0 / 3.0 * pi * p.radius[i] * p.radius[i] * p.radius[i];
      if (!c.sheared)
      {
        p.vx[i] = p.vy[i] = p.wx[i] = p.wy[i] = p.wz[i] = 0;
        p.vz[i] = U_start * std::max(0.0, 1.0 - p.x[i] / cell.x_top0);
      }
    }
  cell.phi_initial = volume / (cell.area * cell.x_top0);
}

/// The log line of the cell as it starts to shear.
std::string start_line(const ShearCellSettings& cs, const Cell& cell, double U_w, double eta_f,
                       double E, const ShearCellResult& res, const TimeStepEstimate& est,
                       const WallRamp& ramp, const Compaction& compaction)
{
  std::ostringstream o;
  o << "shear cell: " << cs.n_particles << " grains + " << cell.n_wall << " wall grains, L = "
    << cell.L << " m, h0 = " << cell.x_top0 << " m, U_w = " << U_w << " m/s, eta_f = " << eta_f
    << " Pa s, E = " << E << " Pa (kappa " << res.stiffness_number << "), dt = " << est.stable
    << " s (" << est.limited_by << ")"
    << (res.lubrication_integration != "none" ? ", " + res.lubrication_integration + " lubrication"
                                              : std::string())
    << ", deposit phi " << cell.phi_deposit << ", start phi " << cell.phi_initial;
  if (ramp.duration > 0)
    o << ", wall speed ramped from rest over " << ramp.duration << " s (travel " << res.ramp_strain
      << " h0)";
  if (cs.precompact)
    o << " after a dry pre-compaction of " << compaction.inertial_times << " inertial times"
      << (compaction.sheared ? " and a dry shear of " + std::to_string(cs.precompact_shear_strain) +
                                   " strain"
                             : std::string())
      << " (" << compaction.steps << " steps" << (compaction.settled ? "" : ", not settled") << ")";
  return o.str();
}

/// The bulk measures of one sample, appended to the series: wall stresses `w`, the gap h, the
/// bulk slab (lo, hi) = (excl, h - excl) for phi_s, the shear rate, Z_c, phi_NR, T_g and the
/// strong network, and the slab profile.
void append_sample(Series& S, const Simulation& sim, const measure::WallStress& w, double strain,
                   double h, double excl, double d, double area, double rho)
{
  const ParticleSet& P = sim.particles();
  const double lo = excl, hi = h - excl;
  const std::size_t n_bins = std::max<std::size_t>(4, static_cast<std::size_t>(2 * h / d));
  measure::Profile prof = measure::slab_profile(P, 0.0, h, n_bins, area);
  const measure::LineFit fit = measure::velocity_gradient(P, lo, hi, 2);
  const measure::Coordination co = measure::coordination(P, sim.contact_counts(), lo, hi, area);
  S.t.push_back(sim.time());
  S.strain.push_back(strain);
  S.h.push_back(h);
  S.sigma.push_back(w.sigma);
  S.tau.push_back(w.tau);
  S.tau_c.push_back(w.tau_c);
  S.tau_v.push_back(w.tau_v);
  S.sigma_v.push_back(w.sigma_v);
  S.sigma_top.push_back(w.sigma_top);
  S.tau_top.push_back(w.tau_top);
  S.tau_bottom.push_back(w.tau_bottom);
  S.mu.push_back(w.sigma > 0 ? w.tau / w.sigma : 0.0);
  S.phi.push_back(hi > lo ? measure::slab_solid_fraction(P, lo, hi, area) : 0.0);
  S.shear_rate.push_back(-fit.slope);  // u_z decreases from the moving bottom wall upwards
  S.Z_c.push_back(co.Z_c);
  S.phi_NR.push_back(co.phi_NR);
  S.T_g.push_back(measure::granular_temperature(P, prof, lo, hi, rho));
  const measure::StrongNetwork sn = measure::strong_network_measures(P, sim.pairs(), lo, hi);
  S.strong_contacts.push_back(sn.contact_share);
  S.strong_force.push_back(sn.force_share);
  S.strong_cluster.push_back(sn.largest_cluster);
  S.profiles.push_back(std::move(prof));
}

/// VTK frames of the particles and the strong force network every `every` strains (0: none),
/// with their ParaView collections.
struct VtkFrames
{
  long frame = 0;
  double next = -1;  // strain of the next frame; < 0: off
  std::ostringstream pvd_particles, pvd_network;

  void write_if_due(RunOutput& out, const Simulation& sim, double strain, double every)
  {
    if (next < 0 || strain < next)
      return;
    const std::string pn = "vtk/particles_" + std::to_string(frame) + ".vtp";
    const std::string nn = "vtk/network_" + std::to_string(frame) + ".vtp";
    if (frame == 0)
      std::filesystem::create_directories(out.path("vtk"));
    double f_mean = 0;
    const auto chains = measure::strong_network(sim.particles(), sim.pairs(), f_mean);
    out.write(pn, measure::particles_vtp(sim.particles()));
    out.write(nn, measure::force_network_vtp(chains));
    pvd_particles << "<DataSet timestep=\"" << strain << "\" file=\"" << pn.substr(4) << "\"/>\n";
    pvd_network << "<DataSet timestep=\"" << strain << "\" file=\"" << nn.substr(4) << "\"/>\n";
    ++frame;
    next += every;
  }
  void write_collections(RunOutput& out) const
  {
    if (frame == 0)
      return;
    auto pvd = [](const std::string& body) {
      return "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n"
             "<Collection>\n" + body + "</Collection>\n</VTKFile>\n";
    };
    out.write("vtk/particles.pvd", pvd(pvd_particles.str()));
    out.write("vtk/network.pvd", pvd(pvd_network.str()));
  }
};

/// The wall stresses of one sample interval, the gap at its end, and the wall's travel over it.
struct Interval
{
  measure::WallStress wall;
  double gap = 0, travel = 0;
};

/// One sample interval: `per_sample` steps, the walls' forces averaged over them. While the
/// start-up ramp runs (and until the wall is at U_w) the wall speed and the grains' linear
/// profile follow it; with drag the fluid's linear profile (paper section 4.2) spans the current
/// gap at the moving wall's current speed, u_f,z(x) = U (1 - x / h).
Interval shear_interval(Simulation& sim, std::size_t ib, std::size_t it, const WallRamp& ramp,
                        double U_w, const Cell& cell, double dt, long per_sample, bool drag_on)
{
  const RigidGroup& bot = sim.rigid_group(ib);
  const RigidGroup& tp = sim.rigid_group(it);
  RigidGroup acc_b, acc_t;  // sums of the wall forces over the sample interval
  const bool ramping = ramp.active(sim.time()) || bot.velocity.z != U_w;
  double travel = 0;  // m, the wall's travel over the sample interval (ramping)
  for (long k = 0; k < per_sample; ++k)
  {
    if (ramping)
    {
      const double u = ramp.speed(sim.time());
      raise_linear_profile(sim, ib, u, cell.x_top0 + tp.displacement.x);
      travel += u * dt;
    }
    if (drag_on)
      set_shear_profile(sim.mutable_settings().drag, bot.velocity.z, cell.x_top0 + tp.displacement.x);
    sim.step();
    acc_b.contact_force += bot.contact_force;
    acc_b.lubrication_force += bot.lubrication_force;
    acc_t.contact_force += tp.contact_force;
    acc_t.lubrication_force += tp.lubrication_force;
  }
  const double inv = 1.0 / static_cast<double>(per_sample);
  acc_b.contact_force *= inv;
  acc_b.lubrication_force *= inv;
  acc_t.contact_force *= inv;
  acc_t.lubrication_force *= inv;
  Interval r;
  r.wall = measure::wall_stress(acc_b, acc_t, cell.area);
  r.gap = cell.x_top0 + tp.displacement.x;
  r.travel = ramping ? travel : U_w * per_sample * dt;
  return r;
}

/// The shear stage's own checkpoint entries (docs/checkpoints.md): the series, the strain, the
/// VTK frames, the wall time so far and the pre-compaction's outcome.
void save_shear_state(SceneData& d, const Series& S, double strain, const VtkFrames& vtk,
                      double elapsed, const Cell& cell, const Compaction& compaction)
{
  save_series(S, d);
  d.set("strain", strain);
  d.set_integer("vtk_frame", vtk.frame);
  d.set("next_vtk", vtk.next);
  d.texts["pvd_particles"] = vtk.pvd_particles.str();
  d.texts["pvd_network"] = vtk.pvd_network.str();
  d.set("elapsed", elapsed);
  d.set("x_top0", cell.x_top0);
  d.set("phi_initial", cell.phi_initial);
  d.set("compaction_inertial_times", compaction.inertial_times);
  d.set_integer("compaction_steps", compaction.steps);
  d.set_integer("compaction_settled", compaction.settled ? 1 : 0);
  d.set_integer("compaction_sheared", compaction.sheared ? 1 : 0);
  d.texts["stage"] = "shear";
}

void restore_shear_state(const SceneData& R, Series& S, double& strain, VtkFrames& vtk)
{
  S = load_series(R);
  strain = R.real("strain");
  vtk.frame = static_cast<long>(R.integer("vtk_frame"));
  vtk.next = R.real("next_vtk");
  vtk.pvd_particles << R.text("pvd_particles");
  vtk.pvd_network << R.text("pvd_network");
}

/// The log line of a convergence check: the window's means and standard errors.
std::string check_line(const Series& S, double strain, const measure::SteadyWindow& window,
                       const Measured& mu, const Measured& phi)
{
  std::ostringstream o;
  o << std::setprecision(4) << "strain " << strain << ": mu " << mu.value << " +- " << mu.error
    << ", phi " << phi.value << " +- " << phi.error << ", window from strain "
    << S.strain[window.start] << (window.steady ? " steady" : " not steady") << " (z "
    << window.max_z << ")";
  return o.str();
}

/// The set-up's numbers in the result: controls, stiffness, the packing as it starts.
void record_setup(ShearCellResult& res, const ShearCellSettings& cs, const CellControls& ctl,
                  const Cell& cell, const Compaction& compaction)
{
  res.stiffness_number = ctl.kappa;
  res.sigma = cs.sigma;
  res.wall_velocity = ctl.U_w;
  res.eta_f = ctl.eta_f;
  res.youngs_modulus = ctl.E;
  res.n_particles = cs.n_particles;
  res.n_wall_particles = cell.n_wall;
  res.lateral_size = cell.L;
  res.initial_solid_fraction = cell.phi_initial;
  res.initial_max_overlap = cell.max_overlap;
  res.precompaction_steps = compaction.steps;
}

/// How the run went: steady or not, strains, the ramp's end, steps and the multiple-time-stepping
/// intervals in use.
void fill_run(ShearCellResult& res, const Series& S, const measure::SteadyWindow& window,
              double strain, const WallRamp& ramp, const Simulation& sim)
{
  res.steady = window.steady;
  res.total_strain = strain;
  res.steady_start_strain = S.strain[window.start];
  if (ramp.duration > 0)
  {
    const std::size_t first = first_after_ramp(S, ramp);
    res.ramp_end_strain = first > 0 ? S.strain[first - 1] : 0.0;
  }
  res.steps = sim.step_count();
  res.far_lubrication_interval = sim.far_interval_in_use();
  res.far_geometry_interval = sim.far_geometry_interval_in_use();
}

std::string done_line(const ShearCellResult& res)
{
  std::ostringstream o;
  o << std::setprecision(4) << "shear cell done (" << res.stop_reason << "): mu_eff "
    << res.mu_eff.value << " +- " << res.mu_eff.error << ", phi_s " << res.phi_s.value << " +- "
    << res.phi_s.error << ", I_c " << res.I_c.value << ", I_v " << res.I_v.value << ", "
    << res.steps << " steps, " << res.wall_time << " s";
  return o.str();
}

/// The checkpoint to continue from (none without a restart): of either stage, "precompacting"
/// (inside the dry pre-compaction: the scene is rebuilt as in a fresh run and the pre-compaction
/// continues from the file) or "shear" (after it: its outcome and the sheared state come from the
/// file). Any other stage, or "precompacting" without a pre-compaction, is refused.
const SceneData* usable_checkpoint(const Checkpointer* ck, bool precompact)
{
  const SceneData* R = ck && ck->restarting() ? &ck->restored() : nullptr;
  const std::string stage = R && R->has_text("stage") ? R->text("stage") : "";
  if (R && stage != "shear" && !(stage == "precompacting" && precompact))
    throw InputError("checkpoint/restart: " + ck->path() +
                     " is not a usable checkpoint (scene stage '" + stage + "')");
  return R;
}

/// Sampling: a sample every `per_sample` steps (sample_strain of the expected gap at U_w), the
/// wall forces averaged over every step in between; a convergence check every `per_check`
/// samples; a steady window of at least `min_steady` samples.
struct Sampling
{
  long per_sample = 1, per_check = 1;
  std::size_t min_steady = 1;
  Sampling(const ShearCellSettings& cs, double h_expected, double U_w, double dt)
      : per_sample(std::max(1L, static_cast<long>(std::lround(cs.sample_strain * h_expected / (U_w * dt))))),
        per_check(std::max(1L, static_cast<long>(std::lround(cs.check_strain / cs.sample_strain)))),
        min_steady(static_cast<std::size_t>(std::ceil(cs.min_steady_strain / cs.sample_strain)))
  {
  }
};

/// The results over the steady window from sample b on: means and standard errors, the bulk
/// I_c = gamma_dot d / sqrt(sigma / rho_p), I_v = eta_f gamma_dot / sigma, St = I_c^2 / I_v,
/// Ge's G and A (paper Eq. 2.8), and the time-averaged profiles.
void fill_measured(ShearCellResult& res, const Series& S, std::size_t b, double d, double rho,
                   double eta_f, double U_w)
{
  res.n_samples = S.t.size();
  res.n_steady_samples = S.t.size() - b;
  res.mu_eff = measured(S.mu, b);
  res.phi_s = measured(S.phi, b);
  res.tau = measured(S.tau, b);
  res.tau_c = measured(S.tau_c, b);
  res.tau_v = measured(S.tau_v, b);
  res.sigma_wall = measured(S.sigma, b);
  res.sigma_servo = measured(S.sigma_top, b);
  res.Z_c = measured(S.Z_c, b);
  res.phi_NR = measured(S.phi_NR, b);
  res.strong_contacts = measured(S.strong_contacts, b);
  res.strong_force = measured(S.strong_force, b);
  res.strong_cluster = measured(S.strong_cluster, b);
  res.T_g = measured(S.T_g, b);
  res.shear_rate = measured(S.shear_rate, b);
  const Measured hm = measured(S.h, b);
  res.gap = hm.value;
  res.nominal_shear_rate = U_w / hm.value;
  const Measured ttop = measured(S.tau_top, b), tbot = measured(S.tau_bottom, b);
  res.wall_disagreement = res.tau.value != 0 ? (ttop.value - tbot.value) / res.tau.value : 0;
  const double g = res.shear_rate.value, eg = res.shear_rate.error;
  const double sg = res.sigma_wall.value, es = res.sigma_wall.error;
  res.I_c.value = g * d / std::sqrt(sg / rho);
  res.I_c.error = res.I_c.value * std::hypot(eg / g, 0.5 * es / sg);
  res.I_v.value = eta_f * g / sg;
  res.I_v.error = res.I_v.value * std::hypot(eg / g, es / sg);
  // St = I_c^2 / I_v = rho_p d^2 gamma_dot / eta_f (infinite when dry: null in JSON).
  res.St.value = eta_f > 0 ? rho * d * d * g / eta_f : std::numeric_limits<double>::infinity();
  res.St.error = eta_f > 0 ? res.St.value * eg / g : std::numeric_limits<double>::infinity();
  res.G.value = ge_G(res.I_c.value, res.I_v.value);
  res.A.value = ge_A(res.I_c.value, res.I_v.value);
  {
    const double dGc = ge_G(res.I_c.value + res.I_c.error, res.I_v.value) - res.G.value;
    const double dGv = ge_G(res.I_c.value, res.I_v.value + res.I_v.error) - res.G.value;
    res.G.error = std::hypot(dGc, dGv);
    const double dAc = ge_A(res.I_c.value + res.I_c.error, res.I_v.value) - res.A.value;
    const double dAv = ge_A(res.I_c.value, res.I_v.value + res.I_v.error) - res.A.value;
    res.A.error = std::hypot(dAc, dAv);
  }
  // Time-averaged profiles over the window (bins follow the current gap: average by bin index
  // over samples of the most common bin count).
  if (!S.profiles.empty())
  {
    const std::size_t nb = S.profiles.back().size();
    std::vector<double> x(nb, 0.0), ph(nb, 0.0), uz(nb, 0.0);
    double n = 0;
    for (std::size_t k = b; k < S.profiles.size(); ++k)
      if (S.profiles[k].size() == nb)
      {
        for (std::size_t j = 0; j < nb; ++j)
        {
          x[j] += S.profiles[k].centre(j);
          ph[j] += S.profiles[k].phi[j];
          uz[j] += S.profiles[k].uz[j];
        }
        n += 1;
      }
    for (std::size_t j = 0; j < nb; ++j)
    {
      x[j] /= n;
      ph[j] /= n;
      uz[j] /= n;
    }
    res.profile_x = x;
    res.profile_phi = ph;
    res.profile_uz = uz;
  }
}

/// time_series.csv and .h5 (with the result), profiles.csv and the VTK collections.
void write_cell_outputs(RunOutput& out, const Series& S, const ShearCellResult& res, const VtkFrames& vtk)
{
  const std::vector<TableColumn> series = series_columns(S);
  out.write("time_series.csv", columns_csv(series));
  write_hdf5_table(out.path("time_series.h5"), "time_series", series,
                   {{"source", "viscol shear-cell"}, {"result", res.to_json().dump()}});
  std::ostringstream o;
  o << std::setprecision(10) << "# units: x m (from the bottom wall plane), phi -, u_z m/s\nx,phi,u_z\n";
  for (std::size_t j = 0; j < res.profile_x.size(); ++j)
    o << res.profile_x[j] << ',' << res.profile_phi[j] << ',' << res.profile_uz[j] << '\n';
  out.write("profiles.csv", o.str());
  vtk.write_collections(out);
}
}  // namespace

ShearCellResult run_shear_cell(const ShearCellSettings& cs, const Material& m,
                               const ShearCellHooks& hooks)
{
  cs.validate();
  m.validate();
  const auto wall_start = std::chrono::steady_clock::now();
  Checkpointer* ck = hooks.checkpoint;
  const SceneData* R = usable_checkpoint(ck, cs.precompact);
  const bool restart = R && R->text("stage") == "shear";
  const double elapsed_before = R ? R->real("elapsed") : 0.0;
  auto log = [&](const std::string& line) {
    if (hooks.log)
      hooks.log(line);
  };
  auto elapsed = [&] {
    return elapsed_before +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  };
  ShearCellResult res;
  const double d = m.d_mean(), rho = m.rho_p, sigma = cs.sigma;
  const double v_inertial = std::sqrt(sigma / rho);  // m/s
  const double t_inertial = d / v_inertial;          // s
  const double h_expected = expected_gap(cs, m);
  // The start-up ramp (shear_cell/ramp_strain, or the rule of shear_cell/ramp_coefficient).
  cs.validate_ramp(m);
  const double ramp_strain = cs.ramp_strain_for(m);
  res.ramp_strain = ramp_strain;
  const CellControls ctl = cell_controls(cs, m, h_expected, t_inertial);
  const double U_w = ctl.U_w, eta_f = ctl.eta_f, E = ctl.E;

  ParticleSet p;
  std::vector<std::size_t> bottom_ids, top_ids;
  // The wall's speed when the shear starts: U_w over a linear profile, or 0 (grains at rest)
  // with a start-up ramp (shear_cell/ramp_strain).
  const double U_start = ramp_strain > 0 ? 0.0 : U_w;
  Cell cell = build_cell(cs, m, U_start, p, bottom_ids, top_ids);
  const double x_top_built = cell.x_top0;
  Compaction compaction;
  if (restart)
  {
    // The pre-compaction is not redone: its outcome comes from the checkpoint (the particle
    // state is read after the scene is assembled).
    compaction = compaction_from_checkpoint(*R, cell);
  }
  else if (cs.precompact)
  {
    const double dry_shear = eta_f > 0 ? cs.precompact_shear_strain : 0.0;
    CompactionCheckpoint io;
    io.ck = ck;
    io.stamp = [&](SceneData& d) { d.set("elapsed", elapsed()); };
    io.log = log;
    compaction = precompact(cs, m, E, cell, h_expected, p, bottom_ids.size(), t_inertial, U_w,
                            dry_shear, io);
    start_after_compaction(p, cell, compaction, U_start);
  }
  record_setup(res, cs, ctl, cell, compaction);

  Simulation sim(make_cell_settings(cs, m, E, eta_f, U_w, h_expected, cell.L, x_top_built));
  sim.particles() = std::move(p);
  sim.sort_spatially();
  const auto [ib, it] = add_walls(sim, cs, cell, bottom_ids.size(), U_start, t_inertial);
  // The start-up ramp runs on the shear's own clock (sim.time(), restored by a restart) over the
  // gap it started from (x_top0, in the checkpoint): a restart needs no state of its own.
  const WallRamp ramp(U_w, ramp_strain, cell.x_top0);

  const double gamma_nominal = U_w / h_expected;
  sim.mutable_settings().impact_speed =
      std::max(2 * v_inertial, 2 * gamma_nominal * m.d_max);
  const TimeStepEstimate est = sim.time_step_estimate();
  sim.mutable_settings().dt = est.stable;
  res.time_step = est.stable;
  if (restart)
    read_checkpoint(sim, ck->path());
  else
    sim.initialise();
  if (sim.settings().lubrication.active())
    res.lubrication_integration = lubrication_integration_name(sim.settings().lubrication.integration);
  log(start_line(cs, cell, U_w, eta_f, E, res, est, ramp, compaction));

  const Sampling sampling(cs, h_expected, U_w, est.stable);
  const double excl = cs.bulk_exclusion * d;
  Series S;
  double strain = 0;
  VtkFrames vtk;
  vtk.next = cs.vtk_every_strain > 0 ? 0.0 : -1.0;
  measure::SteadyWindow window;
  if (restart)
  {
    restore_shear_state(*R, S, strain, vtk);
    std::ostringstream o;
    o << std::setprecision(6) << "restart from " << ck->path() << " at step "
      << compaction.steps + sim.step_count() << ", strain " << strain << " (" << S.t.size() << " samples)";
    log(o.str());
  }
  const auto save = [&](SceneData& d) { save_shear_state(d, S, strain, vtk, elapsed(), cell, compaction); };
  const bool drag_on = sim.settings().drag.active();
  for (;;)
  {
    const Interval iv = shear_interval(sim, ib, it, ramp, U_w, cell, est.stable, sampling.per_sample, drag_on);
    strain += iv.travel / iv.gap;
    append_sample(S, sim, iv.wall, strain, iv.gap, excl, d, cell.area, rho);
    if (hooks.output)
      vtk.write_if_due(*hooks.output, sim, strain, cs.vtk_every_strain);
    if (hooks.progress)
      hooks.progress(std::min(1.0, strain / cs.strain_budget), strain);

    const bool budget_spent = strain >= cs.strain_budget;
    const bool out_of_time = cs.max_wall_time > 0 && elapsed() > cs.max_wall_time;
    if (static_cast<long>(S.t.size()) % sampling.per_check == 0 || budget_spent || out_of_time)
    {
      window = steady_after_ramp(S, ramp, sampling.min_steady);
      const Measured mu = measured(S.mu, window.start), phi = measured(S.phi, window.start);
      log(check_line(S, strain, window, mu, phi));
      if (window.steady && mu.error <= cs.tolerance_mu && phi.error <= cs.tolerance_phi)
      {
        res.converged = true;
        res.stop_reason = "standard errors below tolerance";
        break;
      }
      if (budget_spent || out_of_time)
      {
        res.stop_reason = budget_spent ? "strain budget spent" : "wall-time limit";
        // Not finished: keep the state so the run can go on with a larger limit.
        if (ck && hooks.checkpoint_on_limit)
        {
          SceneData d;
          save(d);
          ck->write(&sim, std::move(d), compaction.steps + sim.step_count());
          res.continuable = true;
          log("stopped unconverged (" + res.stop_reason + "): to go on, rerun with --set "
              "checkpoint/restart=true and a larger shear_cell/" +
              (budget_spent ? "strain_budget" : "max_wall_time"));
        }
        break;
      }
    }
    // The step count runs over the whole run: pre-compaction steps, then those plus the shear's.
    if (ck)
      ck->poll(&sim, compaction.steps + sim.step_count(), save);
  }

  // Results over the steady window (the MSER window when the run stopped unsteady).
  fill_run(res, S, window, strain, ramp, sim);
  fill_measured(res, S, window.start, d, rho, eta_f, U_w);
  res.wall_time = elapsed();
  if (hooks.output)
    write_cell_outputs(*hooks.output, S, res, vtk);
  log(done_line(res));
  return res;
}

}  // namespace viscol::dem
