#include "dem/scenes/bed.h"

#include "coupling/common/parameters.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

namespace viscol::dem
{
namespace
{
constexpr double sqrt2 = 1.41421356237309504880;

void say(const std::function<void(const std::string&)>& log, const std::string& s)
{
  if (log)
    log(s);
}

/// Runs until the mean kinetic energy per grain is below that of `v_rest`, or `max_steps`.
long settle(Simulation& sim, double v_rest, long max_steps,
            const std::function<void(const std::string&)>& log, long chunk = 500)
{
  const auto& p = sim.particles();
  double m_mean = 0;
  for (double m : p.mass)
    m_mean += m / p.size();
  const double ke_rest = p.size() * 0.5 * m_mean * v_rest * v_rest;
  long n = 0;
  while (n < max_steps)
  {
    sim.run(chunk);
    n += chunk;
    double ke = 0;  // translational only: free rattlers may keep spinning
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.group[i] == free_particle)
        ke += 0.5 * p.mass[i] * norm2(p.velocity(i));
    if (log && n % (20 * chunk) == 0)
      log("bed:   step " + std::to_string(sim.step_count()) + ", t = " +
          std::to_string(sim.time()) + " s, rms speed " +
          std::to_string(std::sqrt(ke / ke_rest) * v_rest) + " m/s");
    if (ke < ke_rest)
      break;
  }
  return n;
}
}  // namespace

Simulation make_bed_simulation(const Bed& bed, const BedSpec& spec, SimulationSettings s)
{
  s.domain = bed.domain;
  s.gravity = {0, 0, -spec.gravity};
  Simulation sim(s);
  auto& p = sim.particles();
  for (std::size_t i = 0; i < bed.particles.size(); ++i)
    p.add(bed.particles.position(i), bed.particles.radius[i], spec.rho,
          bed.particles.velocity(i), bed.particles.omega(i));
  sim.sort_spatially();
  FlatWall bottom, top;
  bottom.point = {0, 0, bed.bottom};
  bottom.normal = {0, 0, 1};
  bottom.mu = spec.wall_mu;
  top.point = {0, 0, bed.top};
  top.normal = {0, 0, -1};
  top.mu = spec.wall_mu;
  sim.add_flat_wall(bottom);
  sim.add_flat_wall(top);
  return sim;
}

void measure_bed(const Simulation& sim, Bed& bed)
{
  const auto& p = sim.particles();
  double z_top = bed.bottom;
  for (std::size_t i = 0; i < p.size(); ++i)
    z_top = std::max(z_top, p.z[i] + p.radius[i]);
  const double z0 = bed.bottom + 0.2 * (z_top - bed.bottom), z1 = bed.bottom + 0.8 * (z_top - bed.bottom);
  double v = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    // Volume of the sphere inside the slab [z0, z1] (spherical caps cut off).
    const double r = p.radius[i];
    auto below = [&](double h) {  // volume of the sphere below height h
      const double a = std::clamp(h - (p.z[i] - r), 0.0, 2 * r);
      return pi * a * a * (3 * r - a) / 3;
    };
    v += below(z1) - below(z0);
  }
  bed.solid_fraction = v / (bed.domain.length(0) * bed.domain.length(1) * (z1 - z0));
  const auto c = sim.contact_counts();
  double sum = 0;
  for (int k : c)
    sum += k;
  bed.mean_contacts = sum / p.size();
}

Bed prepare_bed(const BedSpec& spec, const SimulationSettings& target,
                const std::function<void(const std::string&)>& log)
{
  if (!(spec.d_max >= spec.d_min && spec.d_min > 0 && spec.n_particles > 0))
    throw InputError("bed: need 0 < d_min <= d_max and at least one particle");
  Bed bed;
  // FCC lattice, nearest-neighbour distance 1.01 d_max, periodic in x and y.
  const double a = 1.01 * spec.d_max, ac = a * sqrt2;
  const double d_mean = 0.5 * (spec.d_min + spec.d_max);
  const int nx = std::max(3, static_cast<int>(std::lround(spec.lateral_diameters * d_mean / ac)));
  const std::size_t per_layer = 4 * static_cast<std::size_t>(nx) * nx;
  const int nz = static_cast<int>((spec.n_particles + per_layer - 1) / per_layer);
  const double L = nx * ac;
  bed.domain.lo = {0, 0, 0};
  bed.domain.hi = {L, L, nz * ac + 2 * a};
  bed.domain.periodic = {true, true, false};
  bed.bottom = 0;
  bed.top = bed.domain.hi.z;
  std::mt19937_64 gen(spec.seed);
  std::uniform_real_distribution<double> U(0, 1);
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  for (int k = 0; k < nz; ++k)
    for (int b = 0; b < 4; b += 2)  // two half-layers per cell: (0, 1) then (2, 3)
      for (int j = 0; j < nx; ++j)
        for (int i = 0; i < nx; ++i)
          for (int q = b; q < b + 2; ++q)
          {
            if (bed.particles.size() == spec.n_particles)
              continue;
            const double d = spec.d_min + (spec.d_max - spec.d_min) * U(gen);
            const Vec3 x{(i + basis[q][0] + 0.25) * ac, (j + basis[q][1] + 0.25) * ac,
                         0.5 * a + (k + basis[q][2]) * ac};
            bed.particles.add(x, 0.5 * d, spec.rho);
          }

  // 1. Settle with softened grains (a longer stable step).
  SimulationSettings s = target;
  s.lubrication.eta_f = 0;
  s.drag.enabled = false;
  ContactModel soft = target.contact;
  soft.youngs_modulus /= spec.softening;
  s.contact = soft;
  {
    Simulation probe(s);
    probe.particles() = bed.particles;
    s.dt = probe.time_step_estimate().stable;
  }
  Simulation sim = make_bed_simulation(bed, spec, s);
  long steps = settle(sim, 2e-3, 200000, log);
  say(log, "bed: settled " + std::to_string(sim.particles().size()) + " grains at E/" +
               std::to_string(static_cast<int>(spec.softening)) + " in " + std::to_string(steps) +
               " steps");
  // 2. Ramp the modulus geometrically to its target, with the stable step of each stage.
  const int stages = 10;
  for (int k = 1; k <= stages; ++k)
  {
    ContactModel c = target.contact;
    c.youngs_modulus = soft.youngs_modulus * std::pow(spec.softening, double(k) / stages);
    sim.set_contact_model(c);
    SimulationSettings probe_settings = sim.settings();
    probe_settings.contact = c;
    Simulation probe(probe_settings);
    probe.particles() = sim.particles();
    sim.set_time_step(std::min(probe.time_step_estimate().stable, sim.settings().dt));
    sim.run(400);
    steps += 400;
  }
  // 3. Relax at the target modulus and time step.
  sim.set_time_step(target.dt);
  steps += settle(sim, 1e-3, 20000, log);
  const auto& p = sim.particles();
  double z_top = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    z_top = std::max(z_top, p.z[i] + p.radius[i]);
  Bed out;
  out.particles = ParticleSet();
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    Vec3 x = p.position(i);
    x.x = bed.domain.wrap(0, x.x);
    x.y = bed.domain.wrap(1, x.y);
    out.particles.add(x, p.radius[i], spec.rho);  // at rest: velocities dropped
  }
  out.domain = bed.domain;
  out.bottom = 0;
  out.top = z_top + 0.05 * d_mean;
  out.domain.hi.z = out.top + spec.d_max;
  out.preparation_steps = steps;
  measure_bed(sim, out);
  say(log, "bed: compacted in " + std::to_string(steps) + " steps; solid fraction " +
               std::to_string(out.solid_fraction) + ", contacts per grain " +
               std::to_string(out.mean_contacts));
  return out;
}

std::string bed_csv(const Bed& bed)
{
  std::ostringstream o;
  o.precision(17);
  o << "x,y,z,radius\n";
  for (std::size_t i = 0; i < bed.particles.size(); ++i)
    o << bed.particles.x[i] << "," << bed.particles.y[i] << "," << bed.particles.z[i] << ","
      << bed.particles.radius[i] << "\n";
  return o.str();
}

Bed read_bed_csv(const std::string& path, const BedSpec& spec)
{
  std::ifstream in(path);
  if (!in)
    throw InputError("bench/initial_csv: cannot open '" + path + "'");
  Bed bed;
  std::string line;
  std::getline(in, line);
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300}, r_max = 0;
  long row = 1;
  while (std::getline(in, line))
  {
    ++row;
    if (line.empty())
      continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ls(line);
    double x, y, z, r;
    std::string rest;
    if (!(ls >> x >> y >> z >> r) || (ls >> rest) || !(r > 0) || !std::isfinite(x) ||
        !std::isfinite(y) || !std::isfinite(z) || !std::isfinite(r))
      throw InputError("bench/initial_csv: " + path + " line " + std::to_string(row) +
                       ": expected x,y,z,radius (SI, finite, radius > 0)");
    bed.particles.add({x, y, z}, r, spec.rho);
    const double c[3] = {x, y, z};
    for (int k = 0; k < 3; ++k)
    {
      lo[k] = std::min(lo[k], c[k] - r);
      hi[k] = std::max(hi[k], c[k] + r);
    }
    r_max = std::max(r_max, r);
  }
  if (bed.particles.size() == 0)
    throw InputError("bench/initial_csv: " + path + " has no particles");
  const double d_mean = 0.5 * (spec.d_min + spec.d_max);
  const double Lx = spec.lateral_size > 0 ? spec.lateral_size : hi[0] - lo[0] - 2 * r_max + d_mean;
  const double Ly = spec.lateral_size > 0 ? spec.lateral_size : hi[1] - lo[1] - 2 * r_max + d_mean;
  bed.domain.lo = {lo[0], lo[1], lo[2]};
  bed.domain.hi = {lo[0] + Lx, lo[1] + Ly, hi[2] + 2 * r_max};
  bed.domain.periodic = {true, true, false};
  bed.bottom = lo[2];
  bed.top = hi[2] + 0.05 * d_mean;
  return bed;
}

}  // namespace viscol::dem
