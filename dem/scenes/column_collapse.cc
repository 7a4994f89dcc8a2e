#include "dem/scenes/column_collapse.h"

#include "dem/io/checkpoint.h"
#include "dem/scenes/collapse_checkpoint.h"
#include "dem/measure/surface_profile.h"
#include "dem/scenes/random_packing.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace viscol::dem
{
namespace
{
constexpr double standard_gravity = 9.81;  // m/s^2
constexpr double pi = 3.14159265358979323846;
/// Solid fraction expected after the dry deposition (sets how much to deposit; the trimming to
/// H0 makes the result independent of it as long as enough grains are deposited).
constexpr double expected_packed_fraction = 0.6;
/// Gap between the lifted gate's lowest grains and the top of the base grains (d_min units):
/// smaller than a grain, so nothing leaks under the gate while it is closed.
constexpr double gate_clearance = 0.05;
/// The deposition counts as settled when E_k < this times M g d_mean (an rms grain speed of
/// sqrt(2e-4 g d) = 1.4 mm/s for d = 1 mm): the packing is trimmed and released at once, so
/// grains still creeping at a mm/s change nothing but cost time (measured: the bulk solid
/// fraction of the trimmed column is 0.60-0.61 either way).
constexpr double deposition_rest_energy = 1e-4;

/// During the deposition a grain's speed is capped at dem/impact_speed (the speed the time
/// step is made for), checked often enough that gravity adds at most this fraction of it in
/// between. Without the cap the top of a 40 mm column's loose fill (11 cm high) lands at
/// sqrt(2 g 0.11 m) = 1.5 m/s: a Hertz overlap of 0.19 r_min for two d_min grains at E = 2 MPa,
/// at the core's blow-up limit (measured: the run stopped at overlap 0.2008 r_min).
/// The cap acts on the loose fill in free fall only (a settled packing is far slower).
constexpr double deposition_cap_gain = 0.1;

/// Rough side walls reach this many d_max above the trimmed column (H0): no grain of the
/// collapse, which only spreads and lowers the column, rises past them.
constexpr double side_wall_clearance = 3;

/// Scales down the translational velocity of free grains faster than v_cap.
void cap_speeds(ParticleSet& p, double v_cap)
{
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    if (p.group[i] != free_particle)
      continue;
    const double v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
    if (v2 > v_cap * v_cap)
    {
      const double f = v_cap / std::sqrt(v2);
      p.vx[i] *= f;
      p.vy[i] *= f;
      p.vz[i] *= f;
    }
  }
}

std::string fmt(double v)
{
  std::ostringstream s;
  s << v;
  return s.str();
}

/// Everything of one stage's simulation besides the particles: walls and groups.
struct Layout
{
  double channel = 0, width = 0, L0 = 0, top = 0;
  bool periodic = true;
  double floor_mu = 0.3, wall_mu = 0.3, side_mu = 0.3;
  /// m, how far outside [0, width] the flat side planes stand: 0 for flat walls, d_max behind
  /// the glued layers of rough walls.
  double side_offset = 0;
};

/// The layout of `column` under `spec` in a slice of `width` (top: set by the deposition).
Layout make_layout(const ColumnGeometry& column, const ColumnCollapseSpec& spec,
                   const SimulationSettings& model, double width, double d_max)
{
  Layout l;
  l.channel = column.channel_length;
  l.width = width;
  l.L0 = column.length;
  l.periodic = spec.sides == ColumnCollapseSpec::Sides::periodic;
  l.floor_mu = spec.base_mu;
  l.wall_mu = model.contact.mu_p;
  l.side_mu = spec.side_wall_mu;
  if (spec.sides == ColumnCollapseSpec::Sides::rough_walls)
    l.side_offset = d_max;
  return l;
}

Domain make_domain(const Layout& l, double d_max)
{
  Domain d;
  d.lo = {-d_max, 0, -d_max};
  d.hi = {l.channel + d_max, l.width, l.top};
  if (!l.periodic)
  {
    d.lo.y = -d_max - l.side_offset;
    d.hi.y = l.width + d_max + l.side_offset;
  }
  d.periodic = {false, l.periodic, false};
  return d;
}

FlatWall wall(const Vec3& point, const Vec3& normal, double mu)
{
  FlatWall w;
  w.point = point;
  w.normal = normal;
  w.mu = mu;
  return w;
}

void add_channel_walls(Simulation& sim, const Layout& l)
{
  sim.add_flat_wall(wall({0, 0, 0}, {0, 0, 1}, l.floor_mu));             // floor z = 0
  sim.add_flat_wall(wall({0, 0, 0}, {1, 0, 0}, l.wall_mu));             // back wall x = 0
  sim.add_flat_wall(wall({l.channel, 0, 0}, {-1, 0, 0}, l.wall_mu));     // end wall
  if (!l.periodic)
  {
    sim.add_flat_wall(wall({0, -l.side_offset, 0}, {0, 1, 0}, l.side_mu));
    sim.add_flat_wall(wall({0, l.width + l.side_offset, 0}, {0, -1, 0}, l.side_mu));
  }
}

/// Indices whose stable id lies in [lo, hi) (after sort_spatially reordered the set).
std::vector<std::size_t> members_by_id(const ParticleSet& p, std::int64_t lo, std::int64_t hi)
{
  std::vector<std::size_t> m;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.id[i] >= lo && p.id[i] < hi)
      m.push_back(i);
  return m;
}

/// A simulation of `scene`-style particles: [0, n_free) free, then n_base glued (base and side
/// walls: one rigid group at rest), then n_gate gate. Returns the gate group index (or -1).
long assemble(Simulation& sim, std::size_t n_free, std::size_t n_base, std::size_t n_gate)
{
  sim.sort_spatially();
  const auto nf = static_cast<std::int64_t>(n_free), nb = static_cast<std::int64_t>(n_base),
             ng = static_cast<std::int64_t>(n_gate);
  if (n_base > 0)
    sim.add_rigid_group(members_by_id(sim.particles(), nf, nf + nb), RigidGroup{});
  if (n_gate == 0)
    return -1;
  return static_cast<long>(
      sim.add_rigid_group(members_by_id(sim.particles(), nf + nb, nf + nb + ng), RigidGroup{}));
}

double total_mass(const ParticleSet& p)
{
  double m = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.group[i] == free_particle)
      m += p.mass[i];
  return m;
}

void check_periodic_width(const Layout& l, const SimulationSettings& s, double d_max, double d_mean)
{
  if (!l.periodic)
    return;
  const double range = s.lubrication.active() ? s.lubrication.gap_max : 0;
  const double cell = d_max + range + s.skin;
  if (l.width < 3 * cell)
    throw InputError("dem_collapse/width: a periodic slice needs at least 3 neighbour cells (" +
                     fmt(3 * cell / d_mean) + " mean diameters with these grains and gap_max); got " +
                     fmt(l.width / d_mean));
}
}  // namespace

void ColumnCollapseSpec::declare(Parameters& prm, const std::string& s)
{
  prm.declare(s + "/width", "8", Pattern::real(1, 1000), "d_mean",
              "Slice width across the channel (periodic slices need >= 3 neighbour cells)");
  prm.declare(s + "/sides", "periodic", Pattern::choice({"periodic", "walls", "rough_walls"}), "",
              "Across the channel: periodic slice, flat frictional side walls, or rough side walls "
              "(one random layer of glued grains on each, as the rough base; the free grains start "
              "in the width, the layers outside it)");
  prm.declare(s + "/side_wall_mu", "0.3", Pattern::real(0, 10), "-",
              "Friction of the flat side walls (walls) or of the flat planes behind the glued "
              "layers (rough_walls)");
  prm.declare(s + "/base", "rough", Pattern::choice({"rough", "flat"}), "",
              "Channel bed: rough (one random layer of glued grains) or flat frictional floor");
  prm.declare(s + "/base_mu", "0.3", Pattern::real(0, 10), "-", "Friction of the flat floor");
  prm.declare(s + "/gate", "instant", Pattern::choice({"instant", "lift"}), "",
              "Gate removal: instant, or a rough plate of glued grains lifted at gate_speed");
  prm.declare(s + "/gate_speed", "0.5", Pattern::real(1e-3, 100), "m/s", "Lift speed of the gate");
  prm.declare(s + "/youngs_modulus", "2e6", Pattern::real(0, 1e13), "Pa",
              "Softened DEM modulus (0: material/youngs_modulus); kappa = (E/(rho g H0))^(2/3) "
              "is reported");
  prm.declare(s + "/auto_time_step", "true", Pattern::boolean(), "",
              "Use the stable step estimate (dem time-step safety) instead of a fixed step");
  prm.declare(s + "/fill_fraction", "0.32", Pattern::real(0.05, 0.4), "-",
              "Solid fraction of the random loose fill that is settled into the column");
  prm.declare(s + "/fill_margin", "0.12", Pattern::real(0, 2), "-",
              "Extra volume deposited above H0 and trimmed away after settling");
  prm.declare(s + "/rest_speed", "0.1", Pattern::real(1e-6, 1), "sqrt(g d_mean)",
              "At rest when every grain with >= 2 contacts moves slower than this ...");
  prm.declare(s + "/rest_window", "0.05", Pattern::real(0, 100), "s",
              "... at every output over this window (and after min_time): the end of the flow");
  prm.declare(s + "/strict_rest_speed", "0.02", Pattern::real(1e-6, 1), "sqrt(g d_mean)",
              "The verdict: after the end of the flow the run goes on until the same test holds at "
              "this speed (at rest: the summary's metrics; the end of flow's beside them); at or "
              "above rest_speed the end of the flow is the verdict");
  prm.declare(s + "/min_time", "2", Pattern::real(0, 1e3), "sqrt(H0/g)",
              "The collapse runs at least this long before rest is tested");
  prm.declare(s + "/max_time", "3", Pattern::real(1e-3, 1e3), "s",
              "Safety stop of the collapse (the summary then says at_rest = false)");
  prm.declare(s + "/max_deposition_time", "1", Pattern::real(1e-3, 1e3), "s",
              "Safety stop of the deposition (an error: the column did not settle)");
  prm.declare(s + "/output_interval", "0.01", Pattern::real(1e-6, 10), "s",
              "Interval of the surface profile, front and energy samples");
  prm.declare(s + "/bin_width", "1", Pattern::real(0.1, 100), "d_mean",
              "Surface profile bin width along the channel");
  prm.declare(s + "/connect_gap", "0.5", Pattern::real(0, 100), "d_mean",
              "Surface: a grain farther than this above the pile below it is not part of it");
  prm.declare(s + "/vtk_every", "5", Pattern::integer(0, 1000000), "",
              "Particles (.vtp) every n-th output (0: initial and final state only)");
  prm.declare(s + "/seed", "1", Pattern::integer(0, 2147483647), "", "Random seed of the packing");
  prm.declare(s + "/seeds", "1", Pattern::integer(1, 10000), "",
              "Packings run in turn, with seeds seed, seed + 1, ...: more than one writes each "
              "into seed-<s>/ and reports every packing's runout, angle and H_inf with their mean, "
              "standard deviation and standard error");
  prm.add_check([s](const Parameters& p) {
    if (p.get_double(s + "/min_time") * std::sqrt(p.get_double("column/height") / standard_gravity) >=
        p.get_double(s + "/max_time"))
      throw InputError(s + "/max_time: must exceed min_time sqrt(H0/g)");
    if (p.get_integer(s + "/seed") + p.get_integer(s + "/seeds") - 1 > 2147483647L)
      throw InputError(s + "/seeds: seed + seeds - 1 must not exceed 2147483647");
  });
}

ColumnCollapseSpec ColumnCollapseSpec::parse(const Parameters& prm, const std::string& s)
{
  ColumnCollapseSpec c;
  c.width_diameters = prm.get_double(s + "/width");
  const std::string sides = prm.get(s + "/sides");
  c.sides = sides == "walls" ? Sides::walls
                             : (sides == "rough_walls" ? Sides::rough_walls : Sides::periodic);
  c.side_wall_mu = prm.get_double(s + "/side_wall_mu");
  c.base = prm.get(s + "/base") == "flat" ? Base::flat : Base::rough;
  c.base_mu = prm.get_double(s + "/base_mu");
  c.gate = prm.get(s + "/gate") == "lift" ? Gate::lift : Gate::instant;
  c.gate_speed = prm.get_double(s + "/gate_speed");
  c.youngs_modulus = prm.get_double(s + "/youngs_modulus");
  c.auto_time_step = prm.get_bool(s + "/auto_time_step");
  c.fill_fraction = prm.get_double(s + "/fill_fraction");
  c.fill_margin = prm.get_double(s + "/fill_margin");
  c.time_step_safety = prm.get_double("dem/time_step_safety");  // the scene default 0.5
  c.rest_speed = prm.get_double(s + "/rest_speed");
  c.rest_window = prm.get_double(s + "/rest_window");
  c.strict_rest_speed = prm.get_double(s + "/strict_rest_speed");
  c.min_time = prm.get_double(s + "/min_time");
  c.max_time = prm.get_double(s + "/max_time");
  c.max_deposition_time = prm.get_double(s + "/max_deposition_time");
  c.output_interval = prm.get_double(s + "/output_interval");
  c.bin_width = prm.get_double(s + "/bin_width");
  c.connect_gap = prm.get_double(s + "/connect_gap");
  c.vtk_every = static_cast<int>(prm.get_integer(s + "/vtk_every"));
  c.seed = static_cast<unsigned>(prm.get_integer(s + "/seed"));
  c.seeds = static_cast<int>(prm.get_integer(s + "/seeds"));
  return c;
}

double clear_width(const CollapseScene& sc)
{
  if (sc.n_side == 0)
    return sc.width;
  // Mean inner face of each layer: a grain touching the plane y = -d_max reaches y = -d_max + 2r.
  double lo = 0, hi = 0;
  std::size_t n_lo = 0, n_hi = 0;
  const ParticleSet& p = sc.particles;
  for (std::size_t i = sc.n_free + sc.n_base; i < sc.n_free + sc.n_base + sc.n_side; ++i)
    if (p.y[i] < 0.5 * sc.width)
    {
      lo += p.y[i] + p.radius[i];
      ++n_lo;
    }
    else
    {
      hi += p.y[i] - p.radius[i];
      ++n_hi;
    }
  if (n_lo == 0 || n_hi == 0)
    return sc.width;
  return hi / n_hi - lo / n_lo;
}

double stiffness_number(double E, double rho, double g, double H0)
{
  return std::pow(E / (rho * g * H0), 2.0 / 3.0);
}

SimulationSettings collapse_settings(const SimulationSettings& model,
                                     const ColumnCollapseSpec& spec, double d_min, double rho)
{
  SimulationSettings s = model;
  if (spec.youngs_modulus > 0)
    s.contact.youngs_modulus = spec.youngs_modulus;
  s.gravity = {0, 0, -standard_gravity};
  if (s.skin <= 0)
    s.skin = 0.1 * d_min;
  s.time_step_safety = spec.time_step_safety;
  if (spec.auto_time_step)
    s.dt = estimate_time_step(s.contact, s.lubrication, 0.5 * d_min, rho, s.impact_speed,
                              s.time_step_safety)
               .stable;
  return s;
}

CollapseScene prepare_column(const ColumnGeometry& column, const ColumnCollapseSpec& spec,
                             const SimulationSettings& model, double d_min, double d_max,
                             double rho, const MetricsSettings&, const CollapseHooks& hooks)
{
  if (std::abs(column.slope_deg) > 0)
    throw InputError("column/slope: the DEM collapse runs on a horizontal channel (slope 0)");
  CollapseScene sc;
  sc.d_min = d_min;
  sc.d_max = d_max;
  sc.d_mean = 0.5 * (d_min + d_max);
  sc.rho = rho;
  sc.width = spec.width_diameters * sc.d_mean;
  const SimulationSettings full = collapse_settings(model, spec, d_min, rho);
  SimulationSettings dry = full;
  dry.lubrication.eta_f = 0;
  dry.drag.enabled = false;

  Layout l = make_layout(column, spec, model, sc.width, d_max);
  check_periodic_width(l, full, d_max, sc.d_mean);

  RandomPacker packer(spec.seed, d_min, d_max, sc.width, l.periodic);
  // Rough base: one random layer of grains resting on the floor over the whole channel.
  ParticleSet base;
  if (spec.base == ColumnCollapseSpec::Base::rough)
  {
    base = packer.base_layer(l.channel, rho);
    double tops = 0;
    for (std::size_t i = 0; i < base.size(); ++i)
      tops += base.z[i] + base.radius[i];
    sc.base_level = tops / base.size();
  }
  const double fill_bottom = spec.base == ColumnCollapseSpec::Base::rough ? d_max : 0;
  // Rough side walls: the settled column also fills the layers' pockets (their inner faces
  // stand up to d_max - d_min outside the width), so enough is deposited for that wider slice.
  const double settled_width = sc.width + (l.side_offset > 0 ? d_max - d_min : 0);
  const double target_volume = expected_packed_fraction * column.length * settled_width *
                               column.height * (1 + spec.fill_margin);
  const double fill_height = target_volume / (spec.fill_fraction * column.length * sc.width);
  ParticleSet fill = packer.loose_fill(column.length, fill_bottom, fill_height, target_volume, rho);
  double fill_top = 0;
  for (std::size_t i = 0; i < fill.size(); ++i)
    fill_top = std::max(fill_top, fill.z[i] + fill.radius[i]);
  l.top = fill_top + 2 * d_max;

  // Lifted gate: a square lattice of touching d_min grains in the plane x = L0 + r_g.
  ParticleSet gate;
  if (spec.gate == ColumnCollapseSpec::Gate::lift)
    gate = gate_plate(column.length, sc.width, fill_bottom + gate_clearance * d_min, fill_top,
                      d_min, rho, l.periodic);

  // Rough side walls: a glued layer on each flat side plane. Along the whole channel they reach
  // side_wall_clearance d_max above the trimmed column; behind the gate (x < L0 + d_max), where
  // the loose fill settles, up to the top of the fill.
  ParticleSet sides;
  const double z_cut = sc.base_level + column.height;
  if (spec.sides == ColumnCollapseSpec::Sides::rough_walls)
  {
    const double z_low = z_cut + side_wall_clearance * d_max;
    const double z_high = std::max(z_low, l.top);
    for (const auto& [plane, inward] : {std::pair{-l.side_offset, 1},
                                        std::pair{sc.width + l.side_offset, -1}})
    {
      const ParticleSet layer = packer.side_layer(l.channel, column.length + d_max, z_low, z_high,
                                                  plane, inward, rho);
      for (std::size_t i = 0; i < layer.size(); ++i)
        sides.add(layer.position(i), layer.radius[i], rho);
    }
  }

  // Stage 1: dry deposition behind the gate.
  if (hooks.log)
    hooks.log("deposition: " + std::to_string(fill.size()) + " grains, " +
              std::to_string(base.size()) + " base grains, " +
            (sides.size() > 0 ? std::to_string(sides.size()) + " side-wall grains, " : "") +
            "fill height " + fmt(fill_top) + " m");
  Simulation sim(dry);
  sim.mutable_settings().domain = make_domain(l, d_max);
  for (const ParticleSet* s : {&fill, &base, &sides, &gate})
    for (std::size_t i = 0; i < s->size(); ++i)
      sim.particles().add(s->position(i), s->radius[i], rho);
  assemble(sim, fill.size(), base.size() + sides.size(), gate.size());
  add_channel_walls(sim, l);
  if (spec.gate == ColumnCollapseSpec::Gate::instant)
    sim.add_flat_wall(wall({column.length, 0, 0}, {-1, 0, 0}, model.contact.mu_p));
  // Restart inside the deposition: the set-up above is deterministic (seeded packer, same
  // parameters: the checkpoint's fingerprint), so the same scene is rebuilt and its state read.
  Checkpointer* ck = hooks.checkpoint;
  const bool restart = ck && ck->restarting() && ck->restored().text("stage") == "depositing";
  if (restart)
  {
    read_checkpoint(sim, ck->path());
    if (hooks.log)
      hooks.log("restart from " + ck->path() + " in the deposition at step " +
                std::to_string(sim.step_count()) + ", t = " + fmt(sim.time()) + " s");
  }
  else
    sim.initialise();

  const long every = std::max(1L, std::lround(spec.output_interval / sim.settings().dt));
  const double M = total_mass(sim.particles());
  const double e_rest = deposition_rest_energy * M * standard_gravity * sc.d_mean;
  // Free fall to the cap speed, then at most the cap speed down the fill height.
  const double v_cap = model.impact_speed;
  const double t_fall = std::max(std::sqrt(2 * fill_top / standard_gravity),
                                 fill_top / v_cap + 0.5 * v_cap / standard_gravity);
  const long cap_every = std::clamp(
      std::lround(deposition_cap_gain * v_cap / standard_gravity / sim.settings().dt), 1L, every);
  while (true)
  {
    for (long done = 0; done < every; done += cap_every)
    {
      sim.run(std::min(cap_every, every - done));
      cap_speeds(sim.particles(), v_cap);
    }
    const double ek = sim.particles().kinetic_energy();
    if (hooks.progress)
      hooks.progress("deposition", sim.time(), std::min(0.99, sim.time() / (1.5 * t_fall)), "");
    if (sim.time() > t_fall && ek < e_rest)
      break;
    if (sim.time() > spec.max_deposition_time)
      throw std::runtime_error("dem_collapse: the deposition did not settle within " +
                               fmt(spec.max_deposition_time) + " s (E_k/(M g d) = " +
                               fmt(ek / (M * standard_gravity * sc.d_mean)) +
                               "); raise dem_collapse/max_deposition_time");
    // Wall-clock / signal checkpoints between output intervals (the loop's only state is the
    // simulation's); the step counts the whole run (deposition, then collapse).
    if (ck)
      ck->poll(&sim, sim.step_count(),
               [](SceneData& d) { d.texts["stage"] = "depositing"; });
  }
  sc.deposition_time = sim.time();
  sc.deposition_steps = sim.step_count();

  // Trim to H0: keep free grains inside the column whose top lies below base_level + H0.
  const ParticleSet& p = sim.particles();
  double highest = 0;
  ParticleSet kept;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.group[i] == free_particle)
    {
      highest = std::max(highest, p.z[i] + p.radius[i]);
      if (p.z[i] + p.radius[i] <= z_cut && p.x[i] < column.length)
        kept.add(p.position(i), p.radius[i], rho);
    }
  if (highest < z_cut + d_max)
    throw std::runtime_error("dem_collapse: the settled column (" + fmt(highest - sc.base_level) +
                             " m) is not higher than column/height + d_max; raise "
                             "dem_collapse/fill_margin");
  // The side walls' part above the flow's reach (behind the gate, where the fill was) goes too.
  ParticleSet kept_sides;
  for (std::size_t i = 0; i < sides.size(); ++i)
    if (sides.z[i] + sides.radius[i] <= z_cut + side_wall_clearance * sc.d_max)
      kept_sides.add(sides.position(i), sides.radius[i], rho);
  sc.n_free = kept.size();
  sc.n_base = base.size();
  sc.n_side = kept_sides.size();
  sc.n_gate = gate.size();
  sc.particles = std::move(kept);
  for (const ParticleSet* s : {&base, &kept_sides, &gate})
    for (std::size_t i = 0; i < s->size(); ++i)
      sc.particles.add(s->position(i), s->radius[i], rho);
  // The lifted gate travels until its lowest grain clears the column top; the box holds it.
  const double gate_travel = z_cut + d_max - (fill_bottom + gate_clearance * d_min);
  l.top = spec.gate == ColumnCollapseSpec::Gate::lift ? fill_top + gate_travel + 2 * d_max
                                                      : z_cut + 4 * d_max;
  sc.domain = make_domain(l, d_max);

  // Bulk solid fraction of the trimmed column.
  SurfaceBinning b;
  b.x_min = 0;
  b.x_max = column.length;
  b.bin_width = spec.bin_width * sc.d_mean;
  b.base_level = sc.base_level;
  b.connect_gap = spec.connect_gap * sc.d_mean;
  // Glued grains are not marked in the plain set: measure on the free ones only.
  ParticleSet free_only;
  for (std::size_t i = 0; i < sc.n_free; ++i)
    free_only.add(sc.particles.position(i), sc.particles.radius[i], rho);
  // Between rough side walls the grains fill the clear width (the layers' pockets too).
  sc.initial_solid_fraction = deposit_solid_fraction(free_only, surface_profile(free_only, b, 0), b,
                                                     clear_width(sc), sc.d_mean)
                                  .bulk;
  if (hooks.log)
    hooks.log("deposition settled after " + fmt(sc.deposition_time) + " s (" +
              std::to_string(sc.deposition_steps) + " steps); column of " +
              std::to_string(sc.n_free) + " grains, bulk solid fraction " +
              fmt(sc.initial_solid_fraction));
  return sc;
}

}  // namespace viscol::dem

namespace viscol::dem
{
CollapseResult run_collapse(const CollapseScene& sc, const ColumnGeometry& column,
                            const ColumnCollapseSpec& spec, const SimulationSettings& model,
                            const MetricsSettings& metrics, const CollapseHooks& hooks)
{
  CollapseResult res;
  SimulationSettings s = collapse_settings(model, spec, sc.d_min, sc.rho);
  s.domain = sc.domain;
  Layout l = make_layout(column, spec, model, sc.width, sc.d_max);
  check_periodic_width(l, s, sc.d_max, sc.d_mean);

  Simulation sim(s);
  for (std::size_t i = 0; i < sc.particles.size(); ++i)
    sim.particles().add(sc.particles.position(i), sc.particles.radius[i], sc.rho);
  const long gate = assemble(sim, sc.n_free, sc.n_base + sc.n_side, sc.n_gate);
  add_channel_walls(sim, l);
  // Instant gate: the column prepared behind it starts without it. Lifted gate: it moves up
  // from t = 0 and stops once its lowest grain is d_max above the column top.
  double gate_stop_time = 0;
  if (gate >= 0)
  {
    double lowest = 1e300;
    for (std::size_t i : sim.rigid_group(gate).members)
      lowest = std::min(lowest, sim.particles().z[i] - sim.particles().radius[i]);
    gate_stop_time = (sc.base_level + column.height + sc.d_max - lowest) / spec.gate_speed;
    sim.rigid_group(gate).velocity = {0, 0, spec.gate_speed};
  }
  Checkpointer* ck = hooks.checkpoint;
  const bool restart = ck && ck->restarting() && ck->restored().text("stage") == "collapse";
  if (restart)
    read_checkpoint(sim, ck->path());
  else
    sim.initialise();
  const TimeStepEstimate est = sim.time_step_estimate();
  res.time_step = sim.settings().dt;
  res.time_step_limited_by = est.limited_by;
  if (s.lubrication.active())
    res.lubrication_integration = lubrication_integration_name(sim.settings().lubrication.integration);
  res.kappa = stiffness_number(s.contact.youngs_modulus, sc.rho, standard_gravity, column.height);
  res.n_free = sc.n_free;
  res.n_base = sc.n_base;
  res.n_side = sc.n_side;
  res.n_gate = sc.n_gate;
  if (hooks.log)
    hooks.log("collapse: " + std::to_string(sc.n_free) + " grains, E = " +
              fmt(s.contact.youngs_modulus) + " Pa (kappa " + fmt(res.kappa) + "), dt = " +
              fmt(res.time_step) + " s (stable " + fmt(est.stable) + " s, " + est.limited_by +
              "), eta_f = " + fmt(s.lubrication.eta_f) + " Pa s" +
              (s.lubrication.active() ? " (" + res.lubrication_integration + " lubrication)" : ""));

  SurfaceBinning b;
  b.x_min = 0;
  b.x_max = column.channel_length;
  b.bin_width = spec.bin_width * sc.d_mean;
  b.base_level = sc.base_level;
  b.connect_gap = spec.connect_gap * sc.d_mean;

  const double t_min = spec.min_time * std::sqrt(column.height / standard_gravity);
  res.rest_speed = spec.rest_speed * std::sqrt(standard_gravity * sc.d_mean);
  res.strict_rest_speed =
      std::min(spec.strict_rest_speed, spec.rest_speed) * std::sqrt(standard_gravity * sc.d_mean);
  // Two tests on the same samples: the end of the flow (rest_speed), then the verdict (the
  // strict speed). A sample quiet for the strict one is quiet for the other, so the strict test
  // is never met first; with equal speeds both are met at once.
  RestDetector rest(res.rest_speed, spec.rest_window, t_min);
  RestDetector strict(res.strict_rest_speed, spec.rest_window, t_min);
  const bool strict_is_stricter = res.strict_rest_speed < res.rest_speed;
  long end_of_flow_index = -1;  // profile index at the end of the flow (-1: not yet)
  const long every = std::max(1L, std::lround(spec.output_interval / s.dt));
  auto sample = [&](int k) {
    res.profiles.push_back(surface_profile(sim.particles(), b, sim.time()));
    res.motion.push_back(
        measure_motion(sim.particles(), sim.contact_counts(), sim.time(), res.rest_speed));
    res.kinetic_energy.push_back(res.motion.back().kinetic_energy);
    if (hooks.output)
      hooks.output(sim, res.profiles.back(), k);
  };
  int k = 0;
  if (restart)
  {
    const SceneData& R = ck->restored();
    res.profiles = load_profiles(R);
    res.motion = load_motion(R);
    res.kinetic_energy = R.real_array("kinetic_energy", res.profiles.size());
    k = static_cast<int>(R.integer("output_index"));
    if (res.motion.size() != res.profiles.size() || res.profiles.size() != static_cast<std::size_t>(k) + 1)
      throw InputError(ck->path() + ": not a usable checkpoint: inconsistent collapse history");
    rest.restore(R.real("rest_quiet_since"));
    // Absent from a checkpoint whose run had no strict test: such a run stopped at the end of
    // the flow, so its checkpoints lie before it; the strict window starts again.
    if (R.reals.count("strict_rest_quiet_since"))
      strict.restore(R.real("strict_rest_quiet_since"));
    if (R.integers.count("end_of_flow_index"))
      end_of_flow_index = static_cast<long>(R.integer("end_of_flow_index"));
    if (end_of_flow_index > k)
      throw InputError(ck->path() +
                       ": not a usable checkpoint: end of flow after the last profile");
    if (sim.time() >= spec.max_time)
      throw InputError("checkpoint/restart: " + ck->path() + " holds the run stopped at t = " +
                       fmt(sim.time()) + " s, at or past dem_collapse/max_time = " +
                       fmt(spec.max_time) + " s: give a larger max_time to go on");
    if (hooks.resumed)
      hooks.resumed(res.profiles);
    if (hooks.log)
      hooks.log("restart from " + ck->path() + " at step " + std::to_string(sim.step_count()) +
                ", t = " + fmt(sim.time()) + " s (" + std::to_string(k + 1) + " profiles)");
  }
  else
    sample(0);
  const auto save = [&](SceneData& d) {
    save_collapse_scene(sc, d);
    save_profiles(res.profiles, d);
    save_motion(res.motion, d);
    d.reals["kinetic_energy"] = res.kinetic_energy;
    d.set_integer("output_index", k);
    d.set("rest_quiet_since", rest.quiet_since());
    d.set("strict_rest_quiet_since", strict.quiet_since());
    d.set_integer("end_of_flow_index", end_of_flow_index);
    d.texts["stage"] = "collapse";
  };
  while (true)
  {
    long n = every;
    const bool gate_moving = gate >= 0 && sim.rigid_group(gate).velocity.z != 0;
    if (gate_moving)
      n = std::clamp(std::lround((gate_stop_time - sim.time()) / s.dt), 1L, every);
    sim.run(n);
    if (gate_moving && sim.time() >= gate_stop_time - 0.5 * s.dt)
      sim.rigid_group(gate).velocity = {};
    if (n < every && gate_moving)
      continue;  // finish the output interval after the gate stopped
    sample(++k);
    const MotionSample& m = res.motion.back();
    const bool quiet = rest.add(m);
    const bool strictly_quiet = strict.add(m);
    const bool gate_done = !(gate >= 0 && sim.rigid_group(gate).velocity.z != 0);
    if (hooks.progress)
    {
      // The flow's own time scale (3 t_min) gives the fraction; past it the deposit settles
      // (creep above the rest speeds) for a time nothing predicts: say how far from rest it is.
      const double f = sim.time() / (3 * t_min);
      const double v = end_of_flow_index < 0 ? res.rest_speed : res.strict_rest_speed;
      if (f < 0.99)
        hooks.progress("collapse", sim.time(), f, "");
      else
        hooks.progress("settling", sim.time(), -1,
                       "fastest network grain " + fmt(m.max_speed_network) + " m/s, " +
                           std::to_string(m.n_moving) + " of " + std::to_string(m.n_network) +
                           " faster than the rest speed " + fmt(res.rest_speed) + " m/s" +
                           (end_of_flow_index < 0 ? "" : " (after the end of the flow: to " +
                                                              fmt(v) + " m/s)"));
    }
    if (quiet && gate_done && end_of_flow_index < 0)
    {
      end_of_flow_index = k;
      if (hooks.log && strict_is_stricter)  // equal speeds: the one line below says it
        hooks.log("end of flow at t = " + fmt(sim.time()) + " s: every grain with >= " +
                  std::to_string(network_min_contacts) + " contacts slower than " +
                  fmt(res.rest_speed) + " m/s since t = " + fmt(rest.quiet_since()) +
                  " s (fastest of all grains " + fmt(m.max_speed_all) +
                  " m/s); going on to the strict rest " + fmt(res.strict_rest_speed) + " m/s");
    }
    if (strictly_quiet && gate_done && end_of_flow_index >= 0)
    {
      res.at_rest = true;
      if (hooks.log)
        hooks.log("at rest at t = " + fmt(sim.time()) + " s: every grain with >= " +
                  std::to_string(network_min_contacts) + " contacts slower than " +
                  fmt(res.strict_rest_speed) + " m/s since t = " + fmt(strict.quiet_since()) +
                  " s (fastest of all grains " + fmt(m.max_speed_all) + " m/s)");
      break;
    }
    if (sim.time() >= spec.max_time)
    {
      if (hooks.log)
        hooks.log("warning: not at rest at dem_collapse/max_time = " + fmt(spec.max_time) +
                  " s (" +
                  (end_of_flow_index < 0 ? "the flow has not ended" : "after the end of the flow") +
                  "; fastest network grain " + fmt(m.max_speed_network) + " m/s against " +
                  fmt(end_of_flow_index < 0 ? res.rest_speed : res.strict_rest_speed) + " m/s, " +
                  std::to_string(m.n_moving) + " of " + std::to_string(m.n_network) +
                  " network grains faster than " + fmt(res.rest_speed) + " m/s; the fastest at x = " +
                  fmt(m.x_fastest) + " m, z = " + fmt(m.z_fastest) + " m)");
      // Not finished: keep the state so the run can go on with a larger max_time. The state
      // is the one the uninterrupted run polls next (its restart point), so the continuation
      // is the run that had the larger max_time from the start.
      if (ck && hooks.checkpoint_on_limit)
      {
        SceneData d;
        save(d);
        ck->write(&sim, std::move(d), sc.deposition_steps + sim.step_count());
        res.continuable = true;
        if (hooks.log)
          hooks.log("stopped before rest: to go on, rerun with --set checkpoint/restart=true and "
                    "a larger dem_collapse/max_time");
      }
      break;
    }
    if (ck)
      ck->poll(&sim, sc.deposition_steps + sim.step_count(), save);
  }
  res.collapse_time = sim.time();
  res.collapse_steps = sim.step_count();
  res.far_lubrication_interval = sim.far_interval_in_use();
  res.far_geometry_interval = sim.far_geometry_interval_in_use();
  res.metrics = measure_collapse(column, res.profiles, metrics);
  if (end_of_flow_index >= 0)
  {
    res.end_of_flow = true;
    const std::vector<SurfaceProfile> upto(res.profiles.begin(),
                                           res.profiles.begin() + end_of_flow_index + 1);
    res.end_of_flow_time = upto.back().time;
    res.end_of_flow_metrics = measure_collapse(column, upto, metrics);
  }
  const DepositSolidFraction f =
      deposit_solid_fraction(sim.particles(), res.profiles.back(), b, clear_width(sc), sc.d_mean);
  res.solid_fraction_bulk = f.bulk;
  res.solid_fraction_envelope = f.envelope;
  for (std::size_t i = 1; i < res.metrics.front.size(); ++i)
    res.max_speed_front = std::max(res.max_speed_front,
                                   (res.metrics.front[i] - res.metrics.front[i - 1]) /
                                       (res.metrics.times[i] - res.metrics.times[i - 1]));
  return res;
}

}  // namespace viscol::dem
