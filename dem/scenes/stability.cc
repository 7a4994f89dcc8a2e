#include "dem/scenes/stability.h"

#include "coupling/common/parameters.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace viscol::dem
{
namespace
{
/// Default of dem/time_step_safety: the step the beds are prepared with.
constexpr double default_safety = 0.2;
/// Durations in Hertz contact times t_H(impact_speed) after the approach flight.
constexpr double collision_contact_times = 4;
constexpr double packing_contact_times = 10;
/// Dry collisions start this fraction of d apart (a few steps of flight).
constexpr double dry_gap_fraction = 0.01;
/// Packing: per-component velocity spread; rms grain speed impact_speed/2, so that neighbours
/// meet at about impact_speed (the speed the Hertz time of the estimate assumes).
constexpr double agitation_rms_fraction = 0.5;
/// A probe's run has at least this many steps: a step longer than a tenth of the run probes
/// nothing (the largest ratio searched follows from it).
constexpr double min_steps_per_run = 10;
/// Kinetic energy gain beyond this factor in a dissipative run is a blow-up (runaway energy).
constexpr double energy_gain_limit = 1.0 + 1e-3;

double seconds_since(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// dt = ratio x unit estimate; the simulation's own check then sees a safety of 2 x ratio (no
/// refusal and no warning: exceeding the estimate is the point of the probe).
SimulationSettings at_ratio(SimulationSettings s, double ratio, double estimate)
{
  s.dt = ratio * estimate;
  s.time_step_safety = std::max(1.0, 2.0 * ratio);
  s.allow_unstable_time_step = false;
  return s;
}

/// The core's blow-up message reduced to its criterion (the full text is in the trial record).
std::string blow_up_reason(const std::string& what)
{
  if (what.find("explicit lubrication is unstable") != std::string::npos)
    return "explicit lubrication c dt/m_eff > 2";
  if (what.find("overlap") != std::string::npos)
    return "overlap > max_overlap_fraction";
  if (what.find("speed") != std::string::npos)
    return "speed > max_speed or NaN";
  return what;
}
}  // namespace

TimeStepEstimate unit_safety_estimate(const SimulationSettings& s, double r_min, double rho)
{
  return estimate_time_step(s.contact, s.lubrication, r_min, rho, s.impact_speed, 1.0);
}

// ---------------------------------------------------------------------------------------------
CollisionProbe::CollisionProbe(const SimulationSettings& s, double diameter, double rho_)
    : base(s), R(0.5 * diameter), rho(rho_)
{
  est = unit_safety_estimate(base, R, rho);
  const double v0 = base.impact_speed;
  gap0 = base.lubrication.active() ? base.lubrication.gap_min : dry_gap_fraction * diameter;
  T = 2 * gap0 / v0 + collision_contact_times * est.hertz;
  const double half = 4 * R + base.lubrication.gap_max + gap0 + 2 * v0 * T;
  base.domain.lo = {-half, -half, -half};
  base.domain.hi = {half, half, half};
  base.domain.periodic = {false, false, false};
  base.gravity = {0, 0, 0};
  base.drag.enabled = false;
}

std::vector<StepTolerance> CollisionProbe::tolerances() const
{
  // e to 0.02 absolute; the peak overlap (parabolic vertex of the samples) to 5 %.
  return {{"restitution", 0, 0.02}, {"peak_overlap_over_R", 0.05, 1e-9}};
}

StepSearchSettings CollisionProbe::search_settings() const
{
  StepSearchSettings s;
  s.reference_ratio = 0.02;
  s.start_ratio = default_safety;
  s.max_ratio = std::max(2 * s.start_ratio, T / (min_steps_per_run * est.stable));
  return s;
}

StepProbe CollisionProbe::operator()(double ratio) const
{
  const auto t0 = std::chrono::steady_clock::now();
  StepProbe out;
  const double v0 = base.impact_speed;
  Simulation sim(at_ratio(base, ratio, est.stable));
  auto& p = sim.particles();
  p.add({-R - 0.5 * gap0, 0, 0}, R, rho, {0.5 * v0, 0, 0});
  p.add({R + 0.5 * gap0, 0, 0}, R, rho, {-0.5 * v0, 0, 0});
  const double ke0 = p.kinetic_energy();
  const long n = std::max<long>(1, std::lround(std::ceil(T / sim.settings().dt)));
  // Peak overlap: the vertex of the parabola through the largest sample and its neighbours (so
  // that a coarse step is not charged for sampling the maximum between two steps).
  double peak = 0, o0 = -1, o1 = -1;
  try
  {
    sim.initialise();
    for (long k = 0; k < n; ++k)
    {
      sim.step();
      const double o2 = 2 * R - norm(p.position(1) - p.position(0));
      peak = std::max(peak, o2);
      const double curvature = o0 - 2 * o1 + o2;
      if (o1 > 0 && o1 >= o0 && o1 > o2 && curvature < 0)
        peak = std::max(peak, o1 - 0.125 * (o0 - o2) * (o0 - o2) / curvature);
      o0 = o1;
      o1 = o2;
    }
  }
  catch (const InputError&)
  {
    throw;
  }
  catch (const std::runtime_error& e)
  {
    out.failure = blow_up_reason(e.what());
    out.seconds = seconds_since(t0);
    return out;
  }
  out.values = {(p.vx[1] - p.vx[0]) / v0, peak / R};
  if (!(p.kinetic_energy() <= energy_gain_limit * ke0))
    out.failure = "kinetic energy grew";
  out.finished = out.failure.empty();
  out.seconds = seconds_since(t0);
  return out;
}

// ---------------------------------------------------------------------------------------------
Bed stability_bed(const SimulationSettings& s, std::size_t n, double diameter, double rho,
                  BedSpec& spec)
{
  spec.n_particles = n;
  spec.d_min = 0.9 * diameter;
  spec.d_max = 1.1 * diameter;
  spec.rho = rho;
  spec.gravity = 10 * 9.81;
  spec.lateral_diameters = 7.5;  // a lubricated list needs a box of 3 pair cut-offs (2.2 d)
  spec.wall_mu = s.contact.mu_p;
  // Settle at most 100x softer, never below 2 MPa (softer grains would overlap beyond the check).
  spec.softening = std::clamp(s.contact.youngs_modulus / 2e6, 1.0, 100.0);
  SimulationSettings target = s;
  target.lubrication.eta_f = 0;
  target.drag.enabled = false;
  target.time_step_safety = default_safety;
  target.dt = default_safety * unit_safety_estimate(target, 0.5 * spec.d_min, rho).stable;
  return prepare_bed(spec, target);
}

PackingProbe::PackingProbe(const SimulationSettings& s, const Bed& bed_, const BedSpec& spec_)
    : base(s), bed(bed_), spec(spec_)
{
  double r_min = 1e300, sum = 0;
  for (double r : bed.particles.radius)
  {
    r_min = std::min(r_min, r);
    sum += r;
  }
  r_mean = sum / bed.particles.size();
  est = unit_safety_estimate(base, r_min, spec.rho);
  T = packing_contact_times * est.hertz;
  base.drag.enabled = false;
}

std::vector<StepTolerance> PackingProbe::tolerances() const
{
  // KE(T)/KE(0) to 5 % (0.01 absolute when most is dissipated), mean overlap to 5 %.
  return {{"kinetic_energy_ratio", 0.05, 0.01}, {"mean_overlap_over_R", 0.05, 1e-9}};
}

StepSearchSettings PackingProbe::search_settings() const
{
  StepSearchSettings s;
  s.reference_ratio = 0.05;
  s.start_ratio = default_safety;
  s.max_ratio = std::max(2 * s.start_ratio, T / (min_steps_per_run * est.stable));
  return s;
}

StepProbe PackingProbe::operator()(double ratio) const
{
  const auto t0 = std::chrono::steady_clock::now();
  StepProbe out;
  Simulation sim = make_bed_simulation(bed, spec, at_ratio(base, ratio, est.stable));
  auto& p = sim.particles();
  // The same agitation for every ratio: drawn in the (sorted) order of the grains.
  std::mt19937_64 gen(spec.seed);
  const double sigma = agitation_rms_fraction * base.impact_speed / std::sqrt(3.0);
  std::normal_distribution<double> N(0.0, sigma);
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    const double vx = N(gen), vy = N(gen), vz = N(gen);
    p.set_velocity(i, {vx, vy, vz});
  }
  const double ke0 = p.kinetic_energy();
  const long n = std::max<long>(1, std::lround(std::ceil(T / sim.settings().dt)));
  try
  {
    sim.initialise();
    sim.run(n);
  }
  catch (const InputError&)
  {
    throw;
  }
  catch (const std::runtime_error& e)
  {
    out.failure = blow_up_reason(e.what());
    out.seconds = seconds_since(t0);
    return out;
  }
  double overlap = 0;
  long contacts = 0;
  for (const PairRecord& r : sim.pairs())
    if (r.overlap > 0)
    {
      overlap += r.overlap;
      ++contacts;
    }
  const double ke = p.kinetic_energy();
  out.values = {ke / ke0, contacts ? overlap / contacts / r_mean : 0.0};
  if (!(ke <= energy_gain_limit * ke0))
    out.failure = "kinetic energy grew";
  out.finished = out.failure.empty();
  out.seconds = seconds_since(t0);
  return out;
}

PackingProbe::Damping PackingProbe::lubrication_damping() const
{
  Damping d;
  const double inf = std::numeric_limits<double>::infinity();
  if (!base.lubrication.active())
  {
    d.pair_time = d.grain_time = inf;
    return d;
  }
  Simulation sim = make_bed_simulation(bed, spec, at_ratio(base, 0.05, est.stable));
  sim.initialise();
  const auto& p = sim.particles();
  const double V = base.lubrication.volume();
  std::vector<double> sum(p.size(), 0.0);
  double pair_rate = 0;
  long n = 0;
  for (const PairRecord& r : sim.pairs())
  {
    const double gap = -r.overlap;
    if (!(gap < base.lubrication.gap_max))
      continue;
    ++n;
    const double Ri = p.radius[r.i], Rj = p.radius[r.j];
    const LubricationCoefficients c =
        lubrication_coefficients(base.lubrication, V, Ri, Rj, gap);
    // Modes of one pair: normal 1/m_n = 1/m_i + 1/m_j, tangential 1/m_t adds R^2/I (lever arms
    // ~R); a glued or wall grain has zero inverse mass and inertia.
    const double im_i = p.inv_mass[r.i], im_j = p.inv_mass[r.j];
    const double ir_i = Ri * Ri * p.inv_inertia[r.i], ir_j = Rj * Rj * p.inv_inertia[r.j];
    pair_rate = std::max({pair_rate, c.normal * (im_i + im_j),
                          c.tangential * (im_i + im_j + ir_i + ir_j)});
    sum[r.i] += c.normal * im_i + c.tangential * (im_i + ir_i);
    sum[r.j] += c.normal * im_j + c.tangential * (im_j + ir_j);
  }
  const double grain_rate = *std::max_element(sum.begin(), sum.end());
  d.pair_time = pair_rate > 0 ? 1 / pair_rate : inf;
  d.grain_time = grain_rate > 0 ? 1 / grain_rate : inf;
  d.pairs_per_grain = 2.0 * n / p.size();
  return d;
}

}  // namespace viscol::dem
