#pragma once
// Parameters of the 2-D mu(I) collapse (section `mu_i_2d`), declared once with units and bounds.
// Free of deal.II so that apps/ can declare and parse them cheaply.

#include "coupling/common/parameters.h"

#include <string>

namespace viscol::mu_i_2d
{
struct Settings
{
  unsigned int cells_per_height = 16;  // finest cells across the column height H0
  unsigned int adaptive_levels = 2;    // levels between the coarse mesh and the finest cells
  std::string mesh_file;               // empty: generated rectangle; else a GridIn mesh (channel_mesh.h)
  double domain_height_factor = 1.25;  // domain height / H0 (the ambient phase fills the rest)
  double viscosity_cap = 1e4;          // Pa s, eta_max
  double ambient_density = 1.2;        // kg/m^3
  double ambient_viscosity = 1e-3;     // Pa s
  double fluid_density = 1000;         // kg/m^3, interstitial fluid (bulk density of the mixture)
  double cfl = 0.4;                    // -, advective Courant number of the time step
  double max_time_step = 2e-3;         // s
  double end_time = 3;                 // s
  double rest_speed = 2e-3;            // m/s, the deposit is at rest below this granular speed
  unsigned int nonlinear_iterations = 20;  // most Picard iterates per time step
  double nonlinear_tolerance = 1e-2;       // relative velocity change that ends them
  unsigned int anderson_depth = 3;         // Anderson acceleration depth (0: plain Picard)
  unsigned int reinit_steps = 2;       // conservative level-set re-initialisation steps per step
  double interface_width = 0.6;        // eps, in finest cells
  unsigned int refine_interval = 4;    // time steps between mesh adaptations
  double flowing_shear_rate = 1.0;     // 1/s, refine the granular phase above this shear rate
  std::string direct_solver = "mumps";  // mumps | klu
  std::string linear_solver = "direct";    // direct | iterative (flow system)
  std::string bottom = "no-slip";      // no-slip | coulomb
  double wall_friction = 0.4;          // -, mu_w of the bottom friction law
  double friction_slip_velocity = 1e-4;  // m/s
  bool side_walls_free_slip = false;
  double profile_interval = 0.01;      // s, h(x, t) sampling
  std::string surface_profile = "thickness";  // thickness | depth-integral | contour: h(x) from c
  double vtu_interval = 0.1;           // s, 0: no VTU output
  /// Not a parameter: true only in the stability map (viscol bench --target stability), where
  /// validate() lets cfl exceed 1 so that the map can show where the step really fails.
  bool allow_large_cfl = false;

  static void declare(Parameters& prm, const std::string& section = "mu_i_2d");
  static Settings parse(const Parameters& prm, const std::string& section = "mu_i_2d");
};

}  // namespace viscol::mu_i_2d
