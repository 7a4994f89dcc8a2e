#include "dem/dem_parameters.h"

#include "dem/contact/restitution.h"

#include <stdexcept>

namespace viscol::dem
{
LubricationIntegration lubrication_integration_from(const std::string& name)
{
  if (name == "explicit")
    return LubricationIntegration::explicit_forces;
  if (name == "exact")
    return LubricationIntegration::exact;
  if (name == "auto")
    return LubricationIntegration::automatic;
  throw InputError("dem/lubrication_integration: '" + name + "' is not one of auto, explicit, exact");
}

void DemParameters::declare_fluid(Parameters& prm, const std::string& s)
{
  if (prm.has(s + "/lubrication_integration"))
    return;  // already declared by another part of the same command
  prm.declare(s + "/gap_min", "0.1", Pattern::real(1e-4, 1), "mean diameters",
              "Lubrication: smallest gap (roughness); gaps below and overlaps use it");
  prm.declare(s + "/gap_max", "1.0", Pattern::real(1e-3, 5), "mean diameters",
              "Lubrication: rupture distance; no lubrication beyond it");
  prm.declare(s + "/use_G_f", "true", Pattern::boolean(), "",
              "Lubrication: reduction factor G_f of paper Eq. 2.5 (false: G_f = 1, paper Fig. 13)");
  prm.declare(s + "/theta_c", "0.5", Pattern::real(0, 3.14159), "rad",
              "Lubrication: contact angle in the effective volume V of Eq. 2.5");
  prm.declare(s + "/tangential_lubrication", "true", Pattern::boolean(), "",
              "Lubrication: tangential force of Eq. 2.2b and its torques (false: normal only)");
  prm.declare(s + "/tangential_form", "paper", Pattern::choice({"paper", "sphere_sphere"}), "",
              "Lubrication: the tangential resistance: paper (Eq. 2.2b as printed, "
              "6 pi eta R_eff [8/15 ln(R_eff/gap) + 0.9588], Goldman-Cox-Brenner's sphere beside "
              "a plane) or sphere_sphere (two spheres a, b, Jeffrey & Onishi's leading term "
              "6 pi eta 4ab(2a^2+ab+2b^2)/(15(a+b)^3) ln((a+b)/(2 gap)), 2.7x below the paper's "
              "at gap_min = <d>/10) (docs/paper_reproduction.md)");
  prm.declare(s + "/tangential_G_f", "true", Pattern::boolean(), "",
              "Lubrication: multiply the tangential force of Eq. 2.2b by G_f^2 as Eq. 2.2a does "
              "the normal (the reading on the paper's Eq. 3.1a at I_c <= 0.1 and at the viscous "
              "end; false: Eq. 2.2b as printed, docs/paper_reproduction.md)");
  prm.declare(s + "/lubrication_in_contact", "true", Pattern::boolean(), "",
              "Lubrication: overlapping pairs keep the lubrication of the clamped gap gap_min "
              "(false: none once in contact)");
  prm.declare(s + "/lubrication_integration", "auto", Pattern::choice({"auto", "explicit", "exact"}),
              "",
              "Lubrication pair damping: explicit forces in the Verlet kicks (step limited by the "
              "lubrication time), exact pairwise decay over the step (unconditionally stable, "
              "~2.4x the cost per step where not stiff), or auto: exact when the lubrication time "
              "t_L is below 30 contact-limited steps (where explicit forces would be stiff, "
              "docs/stability.md), else explicit");
  prm.declare(s + "/lubrication_far_interval", "20", Pattern::integer(1, 1000), "steps",
              "Explicit lubrication: largest number of steps between evaluations of the "
              "lubrication-only pairs (gap > skin at the last list build), whose forces are held "
              "in between; fewer when their damping rate asks (far rate x interval x dt <= 0.1). "
              "Exact lubrication: largest number of steps the pairs' decay factors are held "
              "(fewer when the fastest |v_n|/gap x interval x dt > 0.01)");
  prm.declare(s + "/lubrication_far_geometry_accuracy", "0.01", Pattern::real(0, 0.1), "-",
              "Explicit lubrication: the far pairs' geometry (normal, lever arms, the "
              "coefficients of Eq. 2.2/2.3/2.5) is held between refreshes while the fastest "
              "relative gap change |v_n|/max(gap, gap_min) x steps x dt, and the normal's "
              "rotation |v_ij|/dist x steps x dt, stay below this (at most 50 steps); their "
              "forces use every evaluation's velocities. "
              "0: recomputed at every evaluation (docs/dem.md)");
  prm.declare(s + "/drag", "false", Pattern::boolean(), "",
              "Stokes drag 3 pi d eta_f (u_f - v) against the scene's fluid profile");
  prm.declare(s + "/time_step_safety", "0.2", Pattern::real(1e-3, 1), "-",
              "Stable step = safety x min(Rayleigh time, Hertz time / 10, lubrication time)");
  prm.add_check([s](const Parameters& p) {
    if (!(p.get_double(s + "/gap_max") > p.get_double(s + "/gap_min")))
      throw InputError(s + "/gap_max: must be > " + s + "/gap_min");
  });
}

namespace
{
/// The keys of declare_fluid() into d (read once, for parse() and apply_fluid()).
void parse_fluid(const Parameters& prm, const std::string& s, DemParameters& d)
{
  d.gap_min = prm.get_double(s + "/gap_min");
  d.gap_max = prm.get_double(s + "/gap_max");
  d.use_G_f = prm.get_bool(s + "/use_G_f");
  d.theta_c = prm.get_double(s + "/theta_c");
  d.tangential_lubrication = prm.get_bool(s + "/tangential_lubrication");
  d.tangential_form = prm.get(s + "/tangential_form") == "paper"
                          ? TangentialLubricationForm::sphere_wall
                          : TangentialLubricationForm::sphere_sphere;
  d.tangential_G_f = prm.get_bool(s + "/tangential_G_f");
  d.lubrication_in_contact = prm.get_bool(s + "/lubrication_in_contact");
  d.lubrication_integration = lubrication_integration_from(prm.get(s + "/lubrication_integration"));
  d.lubrication_far_interval = static_cast<int>(prm.get_integer(s + "/lubrication_far_interval"));
  d.lubrication_far_geometry_accuracy = prm.get_double(s + "/lubrication_far_geometry_accuracy");
  d.drag = prm.get_bool(s + "/drag");
  d.time_step_safety = prm.get_double(s + "/time_step_safety");
}

/// The lubrication regularisation and scheme of d, gaps in metres from the mean diameter.
void set_lubrication(const DemParameters& d, double d_mean, Lubrication& l)
{
  l.gap_min = d.gap_min * d_mean;
  l.gap_max = d.gap_max * d_mean;
  l.use_G_f = d.use_G_f;
  l.theta_c = d.theta_c;
  l.tangential = d.tangential_lubrication;
  l.tangential_form = d.tangential_form;
  l.tangential_G_f = d.tangential_G_f;
  l.in_contact = d.lubrication_in_contact;
  l.integration = d.lubrication_integration;
  l.far_interval = d.lubrication_far_interval;
  l.far_geometry_accuracy = d.lubrication_far_geometry_accuracy;
}
}  // namespace

void DemParameters::apply_fluid(const Parameters& prm, Lubrication& l, double d_mean,
                                const std::string& s)
{
  DemParameters d;
  parse_fluid(prm, s, d);
  set_lubrication(d, d_mean, l);
}

void DemParameters::declare(Parameters& prm, const std::string& s)
{
  prm.declare(s + "/damping_from", "restitution", Pattern::choice({"restitution", "alpha"}), "",
              "Tsuji damping from material/restitution (alpha(e) solved from the collision ODE) "
              "or from dem/alpha");
  prm.declare(s + "/alpha", "0.9", Pattern::real(0, 100), "-",
              "Tsuji damping coefficient eta = alpha sqrt(m_eff k) when damping_from = alpha");
  prm.declare(s + "/clip_attractive", "false", Pattern::boolean(), "",
              "End of contact: clip the attractive part of the damped normal force (max(F_n,0))");
  declare_fluid(prm, s);
  prm.declare(s + "/time_step", "2e-7", Pattern::real(1e-12, 1), "s", "DEM time step");
  prm.declare(s + "/impact_speed", "0.5", Pattern::real(1e-6, 1e3), "m/s",
              "Largest expected impact speed (sets the Hertz contact time of the stable step)");
  prm.declare(s + "/allow_unstable_time_step", "false", Pattern::boolean(), "",
              "Warn instead of refusing a time step above the stable one");
  prm.declare(s + "/skin", "0.1", Pattern::real(1e-3, 2), "smallest diameters",
              "Verlet skin; the list is rebuilt when a grain has moved half of it");
  prm.declare(s + "/max_overlap_fraction", "0.2", Pattern::real(1e-3, 1), "-",
              "Blow-up detection: stop when an overlap exceeds this fraction of the smaller radius");
  prm.declare(s + "/adaptive_threads", "true", Pattern::boolean(), "",
              "Run the step on one thread while that is faster than the thread team (another "
              "process on the cores); the trajectory is the same bit for bit either way");
}

DemParameters DemParameters::parse(const Parameters& prm, const std::string& s)
{
  DemParameters d;
  d.damping_from_restitution = prm.get(s + "/damping_from") == "restitution";
  d.alpha = prm.get_double(s + "/alpha");
  d.clip_attractive = prm.get_bool(s + "/clip_attractive");
  parse_fluid(prm, s, d);
  d.time_step = prm.get_double(s + "/time_step");
  d.impact_speed = prm.get_double(s + "/impact_speed");
  d.allow_unstable_time_step = prm.get_bool(s + "/allow_unstable_time_step");
  d.skin = prm.get_double(s + "/skin");
  d.max_overlap_fraction = prm.get_double(s + "/max_overlap_fraction");
  d.adaptive_threads = prm.get_bool(s + "/adaptive_threads");
  return d;
}

SimulationSettings make_settings(const Material& m, const DemParameters& d)
{
  SimulationSettings s;
  s.contact.youngs_modulus = m.youngs_modulus;
  s.contact.poisson_ratio = m.poisson_ratio;
  s.contact.mu_p = m.mu_p;
  s.contact.clip_attractive = d.clip_attractive;
  try
  {
    s.contact.alpha = d.damping_from_restitution ? alpha_from_restitution(m.restitution,
                                                                          d.clip_attractive)
                                                 : d.alpha;
  }
  catch (const std::invalid_argument& e)
  {
    throw InputError(std::string("material/restitution: ") + e.what());
  }
  const double d_mean = m.d_mean();
  s.lubrication.eta_f = m.eta_f;
  set_lubrication(d, d_mean, s.lubrication);
  s.drag.enabled = d.drag;
  s.drag.eta_f = m.eta_f;
  s.dt = d.time_step;
  s.time_step_safety = d.time_step_safety;
  s.impact_speed = d.impact_speed;
  s.allow_unstable_time_step = d.allow_unstable_time_step;
  s.skin = d.skin * m.d_min;
  s.max_overlap_fraction = d.max_overlap_fraction;
  s.adaptive_threads = d.adaptive_threads;
  return s;
}

}  // namespace viscol::dem
