#include "continuum/mu_i_2d/settings.h"

namespace viscol::mu_i_2d
{
void Settings::declare(Parameters& prm, const std::string& s)
{
  prm.declare(s + "/cells_per_height", "16", Pattern::integer(4, 1024), "-",
              "Finest cells across the column height H0 (the interface and flowing layer get them)");
  prm.declare(s + "/adaptive_levels", "2", Pattern::integer(0, 6), "-",
              "Refinement levels between the coarse mesh (deposit at rest, ambient) and the finest");
  prm.declare(s + "/mesh_file", "", Pattern::text(), "",
              "Coarse mesh of the channel, read with deal.II GridIn (e.g. meshes/channel_step.msh; "
              "ids 0/1 wall, 2 bed, 3 open top, docs/mu_i_2d.md); empty: the generated rectangle");
  prm.declare(s + "/domain_height_factor", "1.25", Pattern::real(1.05, 10), "-",
              "Domain height as a multiple of H0; the light ambient phase fills the space above");
  prm.declare(s + "/viscosity_cap", "1e4", Pattern::real(1e-2, 1e12), "Pa s",
              "eta_max: cap of eta = mu p/|gamma_dot| at small shear rate (regularisation)");
  prm.declare(s + "/ambient_density", "1.2", Pattern::real(1e-3, 1e4), "kg/m^3",
              "Density of the ambient phase above the free surface");
  prm.declare(s + "/ambient_viscosity", "1e-3", Pattern::real(1e-7, 1e3), "Pa s",
              "Viscosity of the ambient phase above the free surface");
  prm.declare(s + "/fluid_density", "1000", Pattern::real(0, 1e5), "kg/m^3",
              "Interstitial fluid density: bulk density = phi rho_p + (1 - phi) rho_f, phi = phi_s(0,0)");
  prm.declare(s + "/cfl", "0.4", Pattern::real(0.01, 2), "-",
              "Courant number of the time step, dt = cfl h/|u| (stable up to about 1)");
  prm.declare(s + "/max_time_step", "2e-3", Pattern::real(1e-7, 1), "s", "Largest time step");
  prm.declare(s + "/end_time", "3", Pattern::real(1e-4, 1e4), "s",
              "Stop here if the deposit has not come to rest before");
  prm.declare(s + "/rest_speed", "2e-3", Pattern::real(1e-8, 10), "m/s",
              "The deposit is final once the largest granular speed falls below this");
  prm.declare(s + "/nonlinear_iterations", "20", Pattern::integer(1, 100), "-",
              "Most Picard (lagged-viscosity) iterates per time step");
  prm.declare(s + "/nonlinear_tolerance", "1e-2", Pattern::real(0, 1), "-",
              "Fewer iterates once the relative change of the velocity falls below this");
  prm.declare(s + "/anderson_depth", "3", Pattern::integer(0, 10), "-",
              "Anderson acceleration of the Picard iterates: the next iterate combines the last "
              "this + 1 solves (0: plain Picard)");
  prm.declare(s + "/reinit_steps", "2", Pattern::integer(0, 20), "-",
              "Conservative level-set re-initialisation steps per time step");
  prm.declare(s + "/interface_width", "0.6", Pattern::real(0.2, 5), "cells",
              "Width eps of the level-set profile c = 1/(1 + exp(-s/eps)), in finest cells");
  prm.declare(s + "/refine_interval", "4", Pattern::integer(1, 1000), "steps",
              "Time steps between mesh adaptations");
  prm.declare(s + "/flowing_shear_rate", "1", Pattern::real(0, 1e6), "1/s",
              "Granular cells shearing faster than this are refined (the flowing layer)");
  prm.declare(s + "/direct_solver", "mumps", Pattern::choice({"mumps", "klu"}), "",
              "Sparse direct solver of the flow system (Trilinos Amesos): klu or mumps");
  prm.declare(s + "/linear_solver", "direct", Pattern::choice({"direct", "iterative"}), "",
              "Flow system: direct (direct_solver) or iterative (FGMRES, AMG/mass-matrix blocks)");
  prm.declare(s + "/bottom", "no-slip", Pattern::choice({"no-slip", "coulomb"}), "",
              "Bottom condition: no-slip, or Coulomb friction tau = mu_w p (no penetration)");
  prm.declare(s + "/wall_friction", "0.4", Pattern::real(0, 5), "-",
              "mu_w of the Coulomb bottom friction (bottom = coulomb)");
  prm.declare(s + "/friction_slip_velocity", "1e-4", Pattern::real(1e-9, 1), "m/s",
              "Regularisation of the friction law: tau = mu_w p u / max(|u|, this)");
  prm.declare(s + "/side_walls_free_slip", "false", Pattern::boolean(), "",
              "Free slip (instead of no slip) on the back wall and the outflow-end wall");
  prm.declare(s + "/profile_interval", "0.01", Pattern::real(1e-5, 100), "s",
              "Interval between surface profiles h(x, t) handed to the collapse metrics");
  prm.declare(s + "/surface_profile", "thickness",
              Pattern::choice({"thickness", "depth-integral", "contour"}), "",
              "h(x) for the metrics: thickness (sharp layer holding int c dz on the bed), "
              "depth-integral (int c dz) or contour (highest z where c = 1/2)");
  prm.declare(s + "/vtu_interval", "0.1", Pattern::real(0, 100), "s",
              "Interval between VTU/PVD field outputs (0: none)");
}

Settings Settings::parse(const Parameters& prm, const std::string& s)
{
  Settings r;
  r.cells_per_height = static_cast<unsigned int>(prm.get_integer(s + "/cells_per_height"));
  r.adaptive_levels = static_cast<unsigned int>(prm.get_integer(s + "/adaptive_levels"));
  r.mesh_file = prm.get(s + "/mesh_file");
  r.domain_height_factor = prm.get_double(s + "/domain_height_factor");
  r.viscosity_cap = prm.get_double(s + "/viscosity_cap");
  r.ambient_density = prm.get_double(s + "/ambient_density");
  r.ambient_viscosity = prm.get_double(s + "/ambient_viscosity");
  r.fluid_density = prm.get_double(s + "/fluid_density");
  r.cfl = prm.get_double(s + "/cfl");
  r.max_time_step = prm.get_double(s + "/max_time_step");
  r.end_time = prm.get_double(s + "/end_time");
  r.rest_speed = prm.get_double(s + "/rest_speed");
  r.nonlinear_iterations = static_cast<unsigned int>(prm.get_integer(s + "/nonlinear_iterations"));
  r.nonlinear_tolerance = prm.get_double(s + "/nonlinear_tolerance");
  r.anderson_depth = static_cast<unsigned int>(prm.get_integer(s + "/anderson_depth"));
  r.reinit_steps = static_cast<unsigned int>(prm.get_integer(s + "/reinit_steps"));
  r.interface_width = prm.get_double(s + "/interface_width");
  r.refine_interval = static_cast<unsigned int>(prm.get_integer(s + "/refine_interval"));
  r.flowing_shear_rate = prm.get_double(s + "/flowing_shear_rate");
  r.direct_solver = prm.get(s + "/direct_solver");
  r.linear_solver = prm.get(s + "/linear_solver");
  r.bottom = prm.get(s + "/bottom");
  r.wall_friction = prm.get_double(s + "/wall_friction");
  r.friction_slip_velocity = prm.get_double(s + "/friction_slip_velocity");
  r.side_walls_free_slip = prm.get_bool(s + "/side_walls_free_slip");
  r.profile_interval = prm.get_double(s + "/profile_interval");
  r.vtu_interval = prm.get_double(s + "/vtu_interval");
  r.surface_profile = prm.get(s + "/surface_profile");
  return r;
}

}  // namespace viscol::mu_i_2d
