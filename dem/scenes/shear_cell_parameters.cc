// Parameters (section `shear_cell`), the result's JSON form, the start-up ramp of the wall and
// Ge's dimensionless groups.

#include "dem/scenes/shear_cell.h"

#include "dem/dem_parameters.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace viscol::dem
{
void ShearCellSettings::validate() const
{
  if (stiffness_number < min_stiffness_number)
    throw InputError("shear_cell/stiffness_number: " + std::to_string(stiffness_number) +
                     " is below shear_cell/min_stiffness_number (" +
                     std::to_string(min_stiffness_number) + "); lower that bound explicitly");
  if (gap_max <= gap_min)
    throw InputError("dem/gap_max: must be larger than dem/gap_min");
  if (min_steady_strain >= strain_budget)
    throw InputError("shear_cell/min_steady_strain: must be below shear_cell/strain_budget");
  if (ramp_strain + min_steady_strain >= strain_budget)
    throw InputError("shear_cell/ramp_strain: ramp_strain + min_steady_strain must be below "
                     "shear_cell/strain_budget (the steady window starts after the ramp)");
  if ((ramp_strain > 0 || ramp_coefficient > 0) && precompact_shear_strain > 0)
    throw InputError("shear_cell/ramp_strain: cannot be combined with "
                     "shear_cell/precompact_shear_strain (the dry pre-shear starts at full speed); "
                     "allowed: one of them 0");
  if (sample_strain * 20 > min_steady_strain)
    throw InputError("shear_cell/sample_strain: the steady window needs >= 20 samples "
                     "(sample_strain <= min_steady_strain / 20)");
  if (control == Control::dimensional && !(wall_velocity > 0))
    throw InputError("shear_cell/wall_velocity: must be > 0");
}

void ShearCellSettings::validate_ramp(const Material& m) const
{
  const double ramp = ramp_strain_for(m);
  if (ramp + min_steady_strain >= strain_budget)
    throw InputError("shear_cell/ramp_coefficient: the ramp of " + std::to_string(ramp) +
                     " strain plus min_steady_strain is not below shear_cell/strain_budget (" +
                     std::to_string(strain_budget) + "); allowed: a smaller coefficient or a larger budget");
}

void ShearCellSettings::validate_box(const Material& m, bool lubricated) const
{
  // Same rounding as the cell builder (shear_cell.cc: wall lattice spacing 1.01 d_max) and the
  // pair cut-off of the core (d_max + lubrication range + skin of 0.1 d_min).
  const double spacing = 1.01 * m.d_max;
  const auto box = [&](double lateral) {
    return std::max(3.0, std::round(lateral * m.d_mean() / spacing)) * spacing;
  };
  const double cutoff = m.d_max + (lubricated ? gap_max * m.d_mean() : 0.0) + 0.1 * m.d_min;
  validate_ramp(m);
  if (box(lateral_size) >= 3 * cutoff * 1.001)
    return;
  double need = lateral_size;
  while (box(need) < 3 * cutoff * 1.001)
    need += 0.5;
  throw InputError("shear_cell/lateral_size: " + std::to_string(lateral_size) +
                   " mean diameters makes a periodic box below 3 pair cut-offs" +
                   (lubricated ? " (lubrication range gap_max included)" : "") +
                   "; allowed: >= " + std::to_string(need));
}

void ShearCellSettings::declare(Parameters& prm, const std::string& s)
{
  DemParameters::declare_fluid(prm);  // dem/gap_min, gap_max, use_G_f, drag, time_step_safety, ...
  prm.declare(s + "/control", "dimensionless", Pattern::choice({"dimensional", "dimensionless"}),
              "-", "dimensional: sigma, wall_velocity and material/eta_f; dimensionless: "
              "sigma, inertial_number and viscous_number choose U_w and eta_f");
  prm.declare(s + "/sigma", "100", Pattern::real(1, 1e7), "Pa", "Normal stress on the servo wall");
  prm.declare(s + "/wall_velocity", "0.1", Pattern::real(0, 100), "m/s",
              "Speed U_w of the moving wall (control = dimensional)");
  prm.declare(s + "/inertial_number", "0.1", Pattern::real(1e-5, 5), "-",
              "Target I_c = gamma_dot d / sqrt(sigma/rho_p), gamma_dot = U_w/h (dimensionless)");
  prm.declare(s + "/viscous_number", "0", Pattern::real(0, 100), "-",
              "Target I_v = eta_f gamma_dot / sigma (dimensionless; 0: dry)");
  prm.declare(s + "/n_particles", "2500", Pattern::integer(50, 1000000), "-", "Free grains");
  prm.declare(s + "/lateral_size", "10", Pattern::real(4, 100), "mean diameters",
              "Periodic box size in y and z");
  prm.declare(s + "/initial_solid_fraction", "0.35", Pattern::real(0.1, 0.64), "-",
              "Target solid fraction of the generated packing (reached when the deposit is "
              "denser; the deposit's own value otherwise, see log)");
  prm.declare(s + "/precompact", "true", Pattern::boolean(), "-",
              "Press the packing dry (no lubrication, walls at rest) under sigma until the gap "
              "settles, then start the shear from it");
  prm.declare(s + "/precompact_shear_strain", "0", Pattern::real(0, 100), "-",
              "Lubricated cells: after the pre-compaction, a dry shear at U_w over this strain "
              "(the packing dilates to near its dry steady state before the fluid is switched on)");
  prm.declare(s + "/ramp_strain", "0", Pattern::real(0, 1000), "-",
              "Start-up ramp: the shear starts from rest, and the wall speed (U_w sin^2) and the "
              "grains' linear profile rise together from 0 to U_w while the wall travels "
              "ramp_strain times the starting gap; the steady window starts after it. 0: the "
              "wall starts at U_w over the linear profile. Needed where a dense start dilates "
              "faster than sigma can hold the bed (from dry I_c ~0.5); advised >~ "
              "0.6 I_c^1.5 h/d, about 15 at I_c 1 in a 24 d gap (docs/shear_cell.md)");
  prm.declare(s + "/ramp_coefficient", "0", Pattern::real(0, 100), "-",
              "Start-up ramp by rule: the ramp's wall travel (in starting gaps) is at least "
              "ramp_coefficient I_c^1.5 h/d, with I_c the target inertial number and h the "
              "expected gap (0.6: the advised ramp, so that one setting serves a whole sweep); "
              "the larger of this and ramp_strain runs. 0: ramp_strain alone");
  prm.declare(s + "/stiffness_number", "1e4", Pattern::real(10, 1e9), "-",
              "kappa = (E/sigma)^(2/3): E = min(material E, sigma kappa^1.5)");
  prm.declare(s + "/min_stiffness_number", "1e4", Pattern::real(10, 1e9), "-",
              "Smallest kappa accepted (guards against too soft grains)");
  prm.declare(s + "/strain_budget", "40", Pattern::real(0.1, 1e5), "-",
              "Largest total strain U_w t / h before the run stops");
  prm.declare(s + "/min_steady_strain", "3", Pattern::real(0.05, 1e5), "-",
              "Shortest steady window over which averages are taken");
  prm.declare(s + "/tolerance_mu", "0.01", Pattern::real(1e-5, 1), "-",
              "Stop once the standard error of mu_eff is below this (and phi_s's below its own)");
  prm.declare(s + "/tolerance_phi", "0.002", Pattern::real(1e-6, 1), "-",
              "Target standard error of phi_s");
  prm.declare(s + "/sample_strain", "0.02", Pattern::real(1e-4, 1), "-",
              "Strain between samples (wall stresses are averaged over every step in between)");
  prm.declare(s + "/check_strain", "1", Pattern::real(1e-3, 100), "-",
              "Strain between steady-state checks");
  prm.declare(s + "/servo_mass", "1", Pattern::real(1e-3, 1e3), "-",
              "Servo wall inertia in units of the mass of its glued grains");
  prm.declare(s + "/servo_response_time", "0.5", Pattern::real(1e-3, 1e3), "inertial times",
              "t_r in units of d sqrt(rho_p/sigma); servo damping c = M / t_r");
  prm.declare(s + "/bulk_exclusion", "3", Pattern::real(0, 20), "mean diameters",
              "Layer next to each wall left out of bulk phi_s, shear rate, Z_c, T_g");
  prm.declare(s + "/max_wall_time", "0", Pattern::real(0, 1e7), "s",
              "Stop after this wall-clock time (0: unlimited)");
  prm.declare(s + "/seed", "1", Pattern::integer(0, 1000000000), "-", "Packing random seed");
  prm.declare(s + "/vtk_every_strain", "0", Pattern::real(0, 1e3), "-",
              "Strain between VTK frames of grains and strong force network (0: none)");
  prm.add_check([s](const Parameters& p) { parse(p, s).validate(); });
}

ShearCellSettings ShearCellSettings::parse(const Parameters& prm, const std::string& s)
{
  ShearCellSettings c;
  c.control = prm.get(s + "/control") == "dimensional" ? Control::dimensional
                                                         : Control::dimensionless;
  c.sigma = prm.get_double(s + "/sigma");
  c.wall_velocity = prm.get_double(s + "/wall_velocity");
  c.inertial_number = prm.get_double(s + "/inertial_number");
  c.viscous_number = prm.get_double(s + "/viscous_number");
  c.n_particles = static_cast<std::size_t>(prm.get_integer(s + "/n_particles"));
  c.lateral_size = prm.get_double(s + "/lateral_size");
  c.initial_solid_fraction = prm.get_double(s + "/initial_solid_fraction");
  c.stiffness_number = prm.get_double(s + "/stiffness_number");
  c.min_stiffness_number = prm.get_double(s + "/min_stiffness_number");
  c.drag = prm.get_bool("dem/drag");
  c.precompact = prm.get_bool(s + "/precompact");
  c.precompact_shear_strain = prm.get_double(s + "/precompact_shear_strain");
  c.ramp_strain = prm.get_double(s + "/ramp_strain");
  c.ramp_coefficient = prm.get_double(s + "/ramp_coefficient");
  DemParameters::apply_fluid(prm, c.lubrication_scheme, 1.0);  // gaps in mean diameters here
  c.use_G_f = c.lubrication_scheme.use_G_f;
  c.gap_min = c.lubrication_scheme.gap_min;
  c.gap_max = c.lubrication_scheme.gap_max;
  c.strain_budget = prm.get_double(s + "/strain_budget");
  c.min_steady_strain = prm.get_double(s + "/min_steady_strain");
  c.tolerance_mu = prm.get_double(s + "/tolerance_mu");
  c.tolerance_phi = prm.get_double(s + "/tolerance_phi");
  c.sample_strain = prm.get_double(s + "/sample_strain");
  c.check_strain = prm.get_double(s + "/check_strain");
  c.servo_mass = prm.get_double(s + "/servo_mass");
  c.servo_response_time = prm.get_double(s + "/servo_response_time");
  c.bulk_exclusion = prm.get_double(s + "/bulk_exclusion");
  c.time_step_safety = prm.get_double("dem/time_step_safety");
  c.max_wall_time = prm.get_double(s + "/max_wall_time");
  c.seed = static_cast<unsigned>(prm.get_integer(s + "/seed"));
  c.vtk_every_strain = prm.get_double(s + "/vtk_every_strain");
  return c;
}

WallRamp::WallRamp(double U_w, double ramp_strain, double h0)
    : wall_velocity(U_w), duration(ramp_strain > 0 ? 2 * ramp_strain * h0 / U_w : 0.0)
{
}

double WallRamp::speed(double t) const
{
  if (!(t < duration))
    return wall_velocity;
  const double s = std::sin(0.5 * pi * std::max(0.0, t) / duration);
  return wall_velocity * s * s;
}

double ge_lambda(double St)
{
  if (!(St < 1e12))
    return 1.0 / 9.0;
  const double q = -std::expm1(-18.0 / St);  // 1 - exp(-18/St)
  // For large St the denominator 18 - St q loses digits: series 162/St - 1944/St^2 + ...
  const double x = 18.0 / St;
  const double den = x < 1e-3 ? 18.0 * (x / 2 - x * x / 6 + x * x * x / 24) : 18.0 - St * q;
  return q / den;
}

double ge_G(double I_c, double I_v)
{
  if (I_v <= 0)
    return 12.0 * I_c * I_c / 9.0;
  return 12.0 * (I_v + ge_lambda(I_c * I_c / I_v) * I_c * I_c);
}

double ge_A(double I_c, double I_v)
{
  constexpr double a_v = 4, da = 3, c = 41;  // Ge et al. (2023), paper Eq. 2.7
  return a_v - da / (1.0 + c * I_v / I_c);
}

namespace
{
nlohmann::ordered_json mj(const Measured& m)
{
  auto finite = [](double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nullptr; };
  return {{"value", finite(m.value)}, {"error", finite(m.error)}};
}
}  // namespace

nlohmann::ordered_json ShearCellResult::to_json() const
{
  nlohmann::ordered_json j;
  j["controls"] = {{"sigma", sigma}, {"U_w", wall_velocity}, {"eta_f", eta_f}};
  j["model"] = {{"youngs_modulus", youngs_modulus}, {"stiffness_number", stiffness_number},
                {"time_step", time_step}, {"lubrication_integration", lubrication_integration},
                {"far_lubrication_interval", far_lubrication_interval},
                {"far_geometry_interval", far_geometry_interval},
                {"n_particles", n_particles},
                {"n_wall_particles", n_wall_particles}, {"lateral_size", lateral_size},
                {"gap", gap}, {"initial_solid_fraction", initial_solid_fraction},
                {"initial_max_overlap", initial_max_overlap},
                {"precompaction_steps", precompaction_steps}};
  j["measured"] = {{"I_c", mj(I_c)}, {"I_v", mj(I_v)}, {"mu_eff", mj(mu_eff)},
                   {"phi_s", mj(phi_s)}, {"St", mj(St)}, {"G", mj(G)}, {"A", mj(A)},
                   {"tau", mj(tau)}, {"tau_c", mj(tau_c)}, {"tau_v", mj(tau_v)},
                   {"sigma_wall", mj(sigma_wall)},
                   {"sigma_servo", mj(sigma_servo)}, {"Z_c", mj(Z_c)}, {"phi_NR", mj(phi_NR)},
                   {"strong_contacts", mj(strong_contacts)}, {"strong_force", mj(strong_force)},
                   {"strong_cluster", mj(strong_cluster)},
                   {"T_g", mj(T_g)}, {"shear_rate", mj(shear_rate)},
                   {"nominal_shear_rate", nominal_shear_rate},
                   {"wall_disagreement", wall_disagreement}};
  j["run"] = {{"steady", steady}, {"converged", converged}, {"stop_reason", stop_reason},
              {"total_strain", total_strain}, {"steady_start_strain", steady_start_strain},
              {"ramp_strain", ramp_strain}, {"ramp_end_strain", ramp_end_strain},
              {"steps", steps}, {"n_samples", n_samples}, {"n_steady_samples", n_steady_samples},
              {"wall_time", wall_time}, {"continuable", continuable}};
  j["profiles"] = {{"x", profile_x}, {"phi", profile_phi}, {"u_z", profile_uz}};
  j["units"] = {{"sigma", "Pa"}, {"U_w", "m/s"}, {"eta_f", "Pa s"}, {"tau", "Pa"},
                {"T_g", "Pa"}, {"shear_rate", "1/s"}, {"gap", "m"}, {"time_step", "s"},
                {"far_lubrication_interval", "steps"}, {"far_geometry_interval", "steps"},
                {"wall_time", "s"}, {"profiles.x", "m (from the bottom wall plane)"},
                {"profiles.u_z", "m/s"}};
  return j;
}

}  // namespace viscol::dem
