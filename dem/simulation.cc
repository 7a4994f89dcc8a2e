#include "dem/simulation.h"

#include "coupling/common/parameters.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace viscol::dem
{
namespace
{
constexpr std::size_t min_grains_per_thread = 1000;
constexpr double far_interval_accuracy = 0.1;  // S_far x interval x dt, per grain (simulation.h)
// Held far-pair geometry: at most this many steps between refreshes, however slow the grains
// (their velocities, and so the gap rates, are the refresh's).
constexpr long far_geometry_max_steps = 50;
constexpr double explicit_lubrication_limit = 2;  // c dt / m of one pair (see check_blow_up)
}

Simulation::Simulation(SimulationSettings settings) : s(std::move(settings)) {}

std::size_t Simulation::add_rigid_group(const std::vector<std::size_t>& members,
                                        const RigidGroup& g)
{
  if (ready)
    throw std::logic_error("add_rigid_group after initialise()");
  const int k = static_cast<int>(groups.size());
  for (std::size_t i : members)
  {
    if (i >= p.size() || p.group[i] != free_particle)
      throw std::invalid_argument("rigid group member " + std::to_string(i) +
                                  " is not a free particle");
    p.group[i] = k;
  }
  groups.push_back(g);
  groups.back().members = members;
  return groups.size() - 1;
}

std::size_t Simulation::add_flat_wall(const FlatWall& w)
{
  if (ready)
    throw std::logic_error("add_flat_wall after initialise()");
  walls.push_back(w);
  const double l = norm(w.normal);
  if (!(l > 0))
    throw std::invalid_argument("flat wall normal must be non-zero");
  walls.back().normal = (1.0 / l) * w.normal;
  return walls.size() - 1;
}

void Simulation::sort_spatially()
{
  if (ready || !groups.empty())
    throw std::logic_error("sort_spatially only before groups are added and before initialise()");
  if (p.size() == 0)
    return;
  double r_max = *std::max_element(p.radius.begin(), p.radius.end());
  const double h = 2 * r_max;
  int nc[3];
  for (int k = 0; k < 3; ++k)
    nc[k] = std::max(1, static_cast<int>(s.domain.length(k) / h));
  std::vector<std::size_t> key(p.size()), order(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    const Vec3 x = p.position(i);
    std::size_t c[3];
    for (int k = 0; k < 3; ++k)
      c[k] = static_cast<std::size_t>(std::clamp(
          static_cast<int>((x[k] - s.domain.lo[k]) / s.domain.length(k) * nc[k]), 0, nc[k] - 1));
    key[i] = c[0] + nc[0] * (c[1] + static_cast<std::size_t>(nc[1]) * c[2]);
  }
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
  p.permute(order);
}

TimeStepEstimate Simulation::time_step_estimate() const
{
  std::size_t i_min = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.radius[i] < p.radius[i_min])
      i_min = i;
  const double r = p.size() ? p.radius[i_min] : 1e-3;
  const double rho = p.size() ? p.mass[i_min] / (4.0 / 3.0 * pi * r * r * r) : 2650;
  return estimate_time_step(s.contact, s.lubrication, r, rho, s.impact_speed, s.time_step_safety);
}

void Simulation::resolve_lubrication_integration()
{
  if (s.lubrication.integration == LubricationIntegration::automatic)
    s.lubrication.integration = time_step_estimate().integration;
}

void Simulation::allocate_buffers()
{
  const std::size_t n = p.size();
  // Small systems run on one thread: forking costs more than it gains below ~1000 grains.
  n_threads = n >= min_grains_per_thread ? std::max(1, omp_get_max_threads()) : 1;
  const bool explicit_lub = s.lubrication.active() &&
                            s.lubrication.integration == LubricationIntegration::explicit_forces;
  buffers.assign(n_threads, std::vector<double>((explicit_lub ? 17 : 9) * n, 0.0));
  if (far_held.size() != (explicit_lub ? 6 * n : 0))  // kept when resuming from a checkpoint
    far_held.assign(explicit_lub ? 6 * n : 0, 0.0);
  geo_hold = explicit_lub && s.lubrication.far_geometry_accuracy > 0;
  far_sf.assign(geo_hold ? n : 0, 0.0);
  geo_wait = 0;
  overlap_flags.assign(n_threads, {});
  governor = ThreadGovernor(n_threads, s.adaptive_threads);
  active_threads = forced_threads > 0 ? std::min(forced_threads, n_threads) : governor.threads();
  wall_hist.resize(walls.size());
  for (auto& h : wall_hist)
    h.resize(3 * n, 0.0);
  wall_near.resize(walls.size());
  wall_ref.resize(walls.size());
  ref_x.resize(3 * n);
  group_mass.resize(groups.size());
  for (std::size_t k = 0; k < groups.size(); ++k)
  {
    double m = 0;
    for (std::size_t i : groups[k].members)
      m += p.mass[i];
    group_mass[k] = groups[k].mass > 0 ? groups[k].mass : m;
  }
  hm = HertzMindlinCoefficients::from(s.contact);
  lub_volume = s.lubrication.active() ? s.lubrication.volume() : 0;
  range = s.lubrication.active() ? s.lubrication.gap_max : 0;
  const bool lub = s.lubrication.active();
  const bool exact = lub && s.lubrication.integration == LubricationIntegration::exact;
  const bool tangential = s.lubrication.tangential;
  if (!lub)
    pair_kernel = &Simulation::pair_forces<false, false, false>;
  else if (exact)
    pair_kernel = &Simulation::pair_forces<false, true, false>;  // contacts; the sweep lubricates
  else
    pair_kernel = tangential ? &Simulation::pair_forces<true, true, true>
                             : &Simulation::pair_forces<true, true, false>;
  sweep_kernel = !exact ? nullptr
                        : (tangential ? &Simulation::lubrication_sweep<true>
                                      : &Simulation::lubrication_sweep<false>);
  sweep_force.assign(exact ? 3 * n : 0, 0.0);
  body_kernel = s.drag.active() ? &Simulation::body_forces<true> : &Simulation::body_forces<false>;
}

void Simulation::initialise()
{
  s.contact.validate();
  if (s.lubrication.active())
    s.lubrication.validate();
  if (p.size() == 0)
    throw InputError("dem: the simulation has no particles");
  if (!(s.dt > 0))
    throw InputError("dem/time_step: must be > 0");
  const double r_min = *std::min_element(p.radius.begin(), p.radius.end());
  if (s.skin <= 0)
    s.skin = 0.2 * r_min;
  resolve_lubrication_integration();
  check_time_step();
  // Grains glued to groups are driven, not integrated: zero inverse mass and inertia (and
  // m_eff of a grain against a wall grain is the grain's own mass).
  for (const auto& g : groups)
    for (std::size_t i : g.members)
    {
      p.inv_mass[i] = 0;
      p.inv_inertia[i] = 0;
      p.set_velocity(i, g.velocity);
      p.set_omega(i, {});
    }
  allocate_buffers();
  rebuild();
  compute_forces();
  ready = true;
}

void Simulation::check_time_step() const
{
  const TimeStepEstimate est = time_step_estimate();
  if (s.dt > est.stable)
  {
    std::ostringstream msg;
    msg << "dem/time_step: " << s.dt << " s is above the stable step " << est.stable
        << " s (limited by the " << est.limited_by << " time; Rayleigh " << est.rayleigh
        << " s, Hertz contact " << est.hertz << " s, lubrication " << est.lubrication << " s)";
    if (!s.allow_unstable_time_step)
      throw InputError(msg.str());
    std::cerr << "warning: " << msg.str() << "\n";
  }
}

void Simulation::set_contact_model(const ContactModel& c)
{
  c.validate();
  s.contact = c;
  hm = HertzMindlinCoefficients::from(s.contact);
  if (ready)
  {
    store_near_history();  // regathered from the list below
    update_pair_constants();
  }
}

void Simulation::set_time_step(double dt)
{
  s.dt = dt;
  far_wait = 0;  // the held lubrication (far forces' interval, the exact sweep's factors) assumed the old step
  geo_wait = 0;
  check_time_step();
}

void Simulation::resume()
{
  const double r_min = *std::min_element(p.radius.begin(), p.radius.end());
  if (s.skin <= 0)
    s.skin = 0.2 * r_min;
  resolve_lubrication_integration();
  allocate_buffers();
  // The near-wall lists as the last rebuild made them (from the reference positions).
  for (std::size_t w = 0; w < walls.size(); ++w)
  {
    wall_near[w].clear();
    for (std::uint32_t i = 0; i < p.size(); ++i)
    {
      const Vec3 x{ref_x[3 * i], ref_x[3 * i + 1], ref_x[3 * i + 2]};
      if (p.group[i] == free_particle &&
          dot(x - wall_ref[w], walls[w].normal) < p.radius[i] + s.skin)
        wall_near[w].push_back(i);
    }
  }
  update_pair_constants();
  ready = true;  // forces and histories are restored, not recomputed
}

void Simulation::rebuild()
{
  const std::size_t n = p.size();
  for (int k = 0; k < 3; ++k)
    if (s.domain.periodic[k])
    {
      std::vector<double>& c = k == 0 ? p.x : (k == 1 ? p.y : p.z);
      for (std::size_t i = 0; i < n; ++i)
        c[i] = s.domain.wrap(k, c[i]);
    }
  store_near_history();  // the merge below carries the list's histories
  list.build(p, s.domain, range, s.skin);
  // The batched dry kernel gathers with signed 32-bit indices (dry_pair_batch.h).
  constexpr std::size_t index_limit = std::size_t(1) << 31;
  if (n >= index_limit || list.n_entries() >= index_limit)
    throw std::runtime_error("DEM: " + std::to_string(n) + " grains and " +
                             std::to_string(list.n_entries()) +
                             " neighbour-list entries; the pair kernels index both with 31 bits");
  for (std::size_t i = 0; i < n; ++i)
  {
    ref_x[3 * i] = p.x[i];
    ref_x[3 * i + 1] = p.y[i];
    ref_x[3 * i + 2] = p.z[i];
  }
  update_pair_constants();  // after ref_x: the near/far split uses the reference positions
  far_wait = 0;             // the far pairs changed: evaluate them at the next force call
  geo_wait = 0;
  for (std::size_t w = 0; w < walls.size(); ++w)
  {
    wall_ref[w] = walls[w].point;
    wall_near[w].clear();
    for (std::uint32_t i = 0; i < n; ++i)
    {
      const bool near = p.group[i] == free_particle &&
                        dot(p.position(i) - walls[w].point, walls[w].normal) < p.radius[i] + s.skin;
      if (near)
        wall_near[w].push_back(i);
      else
        wall_hist[w][3 * i] = wall_hist[w][3 * i + 1] = wall_hist[w][3 * i + 2] = 0;
    }
  }
  max_disp2 = 0;
}

void Simulation::kick_half()
{
  const double h = 0.5 * s.dt;
  for (std::size_t k = 0; k < groups.size(); ++k)
  {
    RigidGroup& g = groups[k];
    const Vec3 F = g.total_force() + g.external_force;
    for (int a = 0; a < 3; ++a)
      if (g.force_controlled[a])
        g.velocity[a] += h * (F[a] - g.damping * g.velocity[a]) / group_mass[k];
  }
  const std::size_t n = p.size();
  double* vx = p.vx.data(); double* vy = p.vy.data(); double* vz = p.vz.data();
  double* wx = p.wx.data(); double* wy = p.wy.data(); double* wz = p.wz.data();
  const double* fx = p.fx.data(); const double* fy = p.fy.data(); const double* fz = p.fz.data();
  const double* tx = p.tx.data(); const double* ty = p.ty.data(); const double* tz = p.tz.data();
  const double* im = p.inv_mass.data(); const double* ii = p.inv_inertia.data();
#pragma omp parallel for schedule(static) if (active_threads > 1) num_threads(active_threads)
  for (std::size_t i = 0; i < n; ++i)
  {
    vx[i] += h * fx[i] * im[i];
    vy[i] += h * fy[i] * im[i];
    vz[i] += h * fz[i] * im[i];
    wx[i] += h * tx[i] * ii[i];
    wy[i] += h * ty[i] * ii[i];
    wz[i] += h * tz[i] * ii[i];
  }
  for (const auto& g : groups)
    for (std::size_t i : g.members)
      p.set_velocity(i, g.velocity);
}

void Simulation::drift()
{
  const double dt = s.dt;
  const std::size_t n = p.size();
  double* x = p.x.data(); double* y = p.y.data(); double* z = p.z.data();
  const double* vx = p.vx.data(); const double* vy = p.vy.data(); const double* vz = p.vz.data();
  const double* rx = ref_x.data();
  double d2 = 0;
#pragma omp parallel for schedule(static) if (active_threads > 1) num_threads(active_threads) reduction(max : d2)
  for (std::size_t i = 0; i < n; ++i)
  {
    x[i] += dt * vx[i];
    y[i] += dt * vy[i];
    z[i] += dt * vz[i];
    const double dx = x[i] - rx[3 * i], dy = y[i] - rx[3 * i + 1], dz = z[i] - rx[3 * i + 2];
    d2 = std::max(d2, dx * dx + dy * dy + dz * dz);
  }
  for (auto& g : groups)
    g.displacement += dt * g.velocity;
  double wall_move = 0;
  for (std::size_t w = 0; w < walls.size(); ++w)
  {
    walls[w].point += dt * walls[w].velocity;
    wall_move = std::max(wall_move, std::abs(dot(walls[w].point - wall_ref[w], walls[w].normal)));
  }
  max_disp2 = d2;
  if (std::sqrt(max_disp2) + wall_move > 0.5 * s.skin)
    rebuild();
}

void Simulation::compute_forces()
{
  far_now = far_wait <= 0;
  geo_now = !geo_hold || geo_wait <= 0;
  (this->*pair_kernel)();
  if (!far_held.empty())
  {
    if (far_now)
    {
      // Per grain, the summed damping rates of its far and of all its lubricated pairs (the
      // threads' partial sums): the largest far sum sets the next interval, at most
      // far_interval steps and short enough that the held far damping of any grain lags by
      // < 10 % of its decay (rate k dt <= 0.1); the largest total is checked in check_blow_up.
      const std::size_t n = p.size();
      double rate = 0;
      grain_rate = 0;
      grain_rate_i = 0;
      const bool held = geo_hold && !geo_now;  // the far rates are the refresh's
      for (std::size_t i = 0; i < n; ++i)
      {
        double sf = 0, sn = 0;
        for (const auto& b : buffers)
        {
          sf += b[15 * n + i];
          sn += b[16 * n + i];
        }
        if (held)
          sf = far_sf[i];
        else if (geo_hold)
          far_sf[i] = sf;
        rate = std::max(rate, sf);
        if (sf + sn > grain_rate)
        {
          grain_rate = sf + sn;
          grain_rate_i = i;
        }
      }
      const long cap = s.lubrication.far_interval;
      const double by_rate = rate > 0 ? far_interval_accuracy / (rate * s.dt) : double(cap);
      far_k = std::clamp(static_cast<long>(std::min(by_rate, double(cap))), 1L, cap);
      far_wait = far_k - 1;
      if (geo_hold && geo_now)
      {
        // The far geometry is held while the fastest relative gap change (and the normal's
        // rotation) stays below the accuracy (as the exact sweep holds its factors), at most
        // far_geometry_max_steps; the far pairs' largest c/m of the refresh is checked at every
        // step until the next one.
        double gap_rate = 0;
        held_far_rate = 0;
        for (const auto& f : overlap_flags)
        {
          gap_rate = std::max(gap_rate, f.gap_rate);
          if (f.far_lub_rate > held_far_rate)
          {
            held_far_rate = f.far_lub_rate;
            held_far_rate_i = f.far_lub_i;
          }
        }
        const long geo_cap = far_geometry_max_steps;
        const double by_gap = gap_rate > 0
                                  ? s.lubrication.far_geometry_accuracy / (gap_rate * s.dt)
                                  : double(geo_cap);
        geo_k = std::clamp(static_cast<long>(std::min(by_gap, double(geo_cap))), 1L, geo_cap);
        geo_wait = geo_k;
      }
      else if (geo_hold && held_far_rate > overlap_flags[0].lub_rate)
      {
        overlap_flags[0].lub_rate = held_far_rate;
        overlap_flags[0].lub_i = held_far_rate_i;
      }
    }
    else
      --far_wait;
    if (geo_hold)
      --geo_wait;  // steps, whether or not the far pairs were evaluated
  }
  reduce_and_sum_groups();
  wall_forces();
  (this->*body_kernel)();
}

void Simulation::step()
{
  if (!ready)
    initialise();
  kick_half();
  // Exact lubrication: the pair damping over the whole step, with the kick of the other forces
  // F^n held constant (an exponential integrator per pair, lubrication.h), at the positions x^n;
  // the drift then moves the grains with the resulting velocities.
  if (sweep_kernel)
    (this->*sweep_kernel)();
  drift();
  compute_forces();
  kick_half();
  t += s.dt;
  ++n_steps;
  check_blow_up();
  if (n_threads > 1 && forced_threads == 0)
  {
    governor.step_done(
        std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count());
    active_threads = governor.threads();
  }
}

void Simulation::set_active_threads(int threads)
{
  forced_threads = std::max(0, threads);
  active_threads = forced_threads > 0 ? std::min(forced_threads, n_threads) : governor.threads();
}

void Simulation::run(long n, long sample_every,
                     const std::function<void(const Simulation&)>& sample)
{
  for (long k = 1; k <= n; ++k)
  {
    step();
    if (sample && sample_every > 0 && k % sample_every == 0)
      sample(*this);
  }
}

void Simulation::blow_up(const std::string& what, std::size_t i) const
{
  std::ostringstream msg;
  msg << "DEM blow-up at step " << n_steps << ", t = " << t << " s: " << what << " (particle "
      << i << ", id " << p.id[i] << ", at " << p.x[i] << " " << p.y[i] << " " << p.z[i]
      << " m, v " << p.vx[i] << " " << p.vy[i] << " " << p.vz[i]
      << " m/s); reduce the time step or check the set-up";
  if (s.lubrication.active() &&
      s.lubrication.integration == LubricationIntegration::explicit_forces &&
      what.rfind("explicit lubrication", 0) != 0)
    msg << " (explicit lubrication: the pair damping of a grain's ~30 lubricated neighbours adds "
           "up to several times one pair's, so a dense wet packing can blow up below the pair "
           "limit of the stable step; dem/lubrication_integration = exact is unconditionally "
           "stable, docs/stability.md)";
  throw std::runtime_error(msg.str());
}

void Simulation::check_blow_up() const
{
  for (const auto& f : overlap_flags)
  {
    if (f.ratio > s.max_overlap_fraction)
      blow_up("overlap " + std::to_string(f.ratio) + " of the smaller radius", f.i);
    // Explicit pair damping: c dt / m > 2 makes the pair's relative velocity oscillate with a
    // growing amplitude (a necessary condition of stability; the stable step asks 0.2 at gap_min).
    if (f.lub_rate * s.dt > explicit_lubrication_limit)
      blow_up("explicit lubrication is unstable: c dt / m_eff = " +
                  std::to_string(f.lub_rate * s.dt) +
                  " > 2 for a pair of this particle (stiff pair damping); set "
                  "dem/lubrication_integration = exact or reduce the time step",
              f.lub_i);
  }
  // Explicit lubrication, per grain: a grain's velocity and spin are damped by the sum of its
  // ~30 lubricated pairs' rates S_i = sum_k [(c_n + c_t)/m_i + c_t a_i^2/I_i] (10-20 times one
  // pair's). M^-1 C has its eigenvalues below 2 max S_i (Gershgorin), so dt S_i < 1 is stable;
  // dt S_i > 2 lets that grain's damped velocity overshoot and reverse every step (blow-ups in
  // docs/stability.md lie at dt S = 1.6 to 4). Updated at every far-pair evaluation.
  if (grain_rate * s.dt > explicit_lubrication_limit)
    blow_up("explicit lubrication is unstable: dt x the summed damping rate of this grain's "
                "lubricated pairs = " + std::to_string(grain_rate * s.dt) +
                " > 2 (a dense wet packing: ~30 lubricated neighbours per grain); set "
                "dem/lubrication_integration = exact or reduce the time step",
            grain_rate_i);
  const double lim2 = s.max_speed * s.max_speed;
  const std::size_t n = p.size();
  // A cheap scan (no branch taken in a healthy run); NaN fails the comparison too.
  bool bad = false;
  for (std::size_t i = 0; i < n; ++i)
    bad |= !(p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i] <= lim2);
  if (bad)
    for (std::size_t i = 0; i < n; ++i)
      if (!(p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i] <= lim2) ||
          !std::isfinite(p.x[i] + p.y[i] + p.z[i]))
        blow_up("speed beyond dem max_speed or not a number", i);
}

}  // namespace viscol::dem
