#pragma once
// The plane shear cell of the paper (Man et al., section 2.3, Table 3): polydisperse spheres
// between two rough walls of glued grains normal to x, periodic in y and z. The bottom wall moves
// in +z at U_w; the top wall is free in x only and carries a constant normal stress sigma (servo).
// The run starts from a linear velocity profile with the wall already moving (or, with a start-up
// ramp, from rest with the wall speed raised smoothly to U_w), samples the wall
// stresses, profiles and fabric, detects the steady state from the series (MSER truncation and a
// two-halves check, dem/measure/steady_state.h) and stops when the block-averaged standard errors
// of mu_eff and phi_s are below their tolerances or the strain budget is spent.
//
// Library entry point for `viscol shear-cell` and for a calibration sweep: run_shear_cell().

#include "coupling/common/material.h"
#include "coupling/common/parameters.h"
#include "dem/simulation.h"

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace viscol
{
class RunOutput;
}

namespace viscol::dem
{
/// The version of what a shear cell measures and how it runs beyond its parameters: the steady
/// detector (dem/measure/steady_state.h), the estimators of ShearCellResult and the rule of
/// dem/lubrication_integration = auto. Part of a calibration sweep point's resume key, so that a
/// sweep resumed with a build that measures differently runs its points again. Change it with
/// any such change (the date of the change).
inline constexpr const char* shear_cell_measurement_version = "2026-12-21";

class Checkpointer;
}

namespace viscol::dem
{
struct ShearCellSettings
{
  enum class Control { dimensional, dimensionless };
  Control control = Control::dimensionless;
  double sigma = 100;              // Pa, normal stress on the servo wall
  double wall_velocity = 0.1;      // m/s, U_w (dimensional control)
  double inertial_number = 0.1;    // -, target I_c (dimensionless control)
  double viscous_number = 0;       // -, target I_v (dimensionless control; 0: dry)
  std::size_t n_particles = 2500;  // free grains
  double lateral_size = 10;        // mean diameters, periodic box size in y and z
  double initial_solid_fraction = 0.35;  // -, target of the deposit (stretched along x if denser)
  bool precompact = true;          // dry pre-compaction under sigma before the shear starts
  double precompact_shear_strain = 0;  // -, then a dry shear at U_w (lubricated cells only)
  double ramp_strain = 0;          // -, start-up ramp: wall travel ramp_strain h0 from rest to U_w
  double ramp_coefficient = 0;     // -, ramp at least ramp_coefficient I_c^1.5 h/d (0: ramp_strain only)
  double stiffness_number = 1e4;   // -, kappa = (E/sigma)^(2/3); E = min(material E, sigma kappa^1.5)
  double min_stiffness_number = 1e4;  // -, lower bound accepted for kappa
  bool drag = false;               // Stokes drag against the linear fluid profile (paper 4.2)
  bool use_G_f = true;             // gap-dependent lubrication factor G_f; false: G_f = 1
  double gap_min = 0.1, gap_max = 1.0;  // mean diameters, lubrication cut-offs (paper defaults)
  Lubrication lubrication_scheme;  // theta_c, tangential switch, integration, far interval (dem/...)
  double strain_budget = 40;       // -, largest total strain U_w t / h
  double min_steady_strain = 3;    // -, shortest steady window
  double tolerance_mu = 0.01;      // -, target standard error of mu_eff
  double tolerance_phi = 0.002;    // -, target standard error of phi_s
  double sample_strain = 0.02;     // -, strain between samples
  double check_strain = 1;         // -, strain between steady-state checks
  double servo_mass = 1;           // -, servo inertia in units of the top wall's grain mass
  double servo_response_time = 0.5;  // inertial times d/sqrt(sigma/rho_p): damping c = M / t_r
  double bulk_exclusion = 3;       // mean diameters excluded next to each wall for bulk values
  double time_step_safety = 0.2;   // -, see dem/timestep.h
  double max_wall_time = 0;        // s, 0: unlimited
  unsigned seed = 1;
  double vtk_every_strain = 0;     // -, strain between VTK frames (0: none)

  void validate() const;  // throws InputError("shear_cell/key: why")
  /// The periodic box must hold 3 pair cut-offs (contact + lubrication range + skin) once
  /// lateral_size is rounded to the wall lattice (1.01 d_max): throws InputError naming
  /// shear_cell/lateral_size and the smallest value that works.
  void validate_box(const Material& material, bool lubricated) const;
  /// The start-up ramp that runs: max(ramp_strain, ramp_coefficient I_c^1.5 h/d), with I_c the
  /// target (dimensionless control) or U_w d / (h sqrt(sigma/rho_p)) and h the expected gap.
  double ramp_strain_for(const Material& material) const;
  /// InputError (shear_cell/ramp_coefficient) when that ramp leaves no room for
  /// min_steady_strain within strain_budget.
  void validate_ramp(const Material& material) const;
  static void declare(Parameters& prm, const std::string& section = "shear_cell");
  static ShearCellSettings parse(const Parameters& prm, const std::string& section = "shear_cell");
};

/// A measured mean with its standard error (block averaged over the steady window).
struct Measured
{
  double value = 0, error = 0;
};

struct ShearCellResult
{
  // Controls actually used.
  double sigma = 0, wall_velocity = 0, eta_f = 0;  // Pa, m/s, Pa s
  double youngs_modulus = 0, stiffness_number = 0;  // Pa, -
  double time_step = 0;                             // s
  std::string lubrication_integration = "none";  // explicit | exact (what auto chose) | none (dry)
  long far_lubrication_interval = 1;  // at the end: steps between far-pair evaluations (explicit) or factor refreshes (exact)
  long far_geometry_interval = 1;     // at the end: steps the far pairs' geometry is held (k_g, docs/dem.md)
  std::size_t n_particles = 0, n_wall_particles = 0;
  double lateral_size = 0, gap = 0;                 // m; gap: mean wall-plane distance h
  double initial_solid_fraction = 0;                // -, of the generated packing
  double initial_max_overlap = 0;                   // -, largest overlap / radius (< 0: none)
  long precompaction_steps = 0;                     // steps of the dry pre-compaction
  // Measured over the steady window.
  Measured I_c, I_v, mu_eff, phi_s, St, G, A, tau, tau_c, tau_v, sigma_wall, sigma_servo, Z_c, phi_NR, T_g;
  // strong network (paper Fig. 10): share of the bulk contacts with |F_c| >= their mean, their
  // share of the summed force, the largest strong cluster's share of the strong grains
  Measured strong_contacts, strong_force, strong_cluster;
  Measured shear_rate;                              // 1/s, bulk fit of u_z(x)
  double nominal_shear_rate = 0;                    // 1/s, U_w / h
  double wall_disagreement = 0;                     // -, (tau_top - tau_bottom) / tau
  // Run.
  bool steady = false, converged = false;
  bool continuable = false;  // stopped by a limit with a checkpoint kept to go on from
  std::string stop_reason;
  double total_strain = 0, steady_start_strain = 0;
  double ramp_end_strain = 0;  // -, strain when the start-up ramp ended (0: no ramp)
  double ramp_strain = 0;      // -, the ramp's wall travel over h0 that ran (ramp_strain or the rule)
  long steps = 0;
  std::size_t n_samples = 0, n_steady_samples = 0;
  double wall_time = 0;                             // s
  // Time-averaged profiles over the steady window.
  std::vector<double> profile_x, profile_phi, profile_uz;

  nlohmann::ordered_json to_json() const;
};

struct ShearCellHooks
{
  std::function<void(const std::string&)> log;
  std::function<void(double fraction, double strain)> progress;
  RunOutput* output = nullptr;  // time series, profiles and VTK frames are written here when set
  /// Wall-clock/on-signal checkpoints and restart (dem/io/checkpoint.h); polled between samples.
  Checkpointer* checkpoint = nullptr;
  /// A run stopped by its strain budget or wall-time limit writes a last checkpoint to go on
  /// from (result.continuable); the caller keeps it (`viscol shear-cell`; a sweep does not).
  bool checkpoint_on_limit = false;
};

/// The start-up ramp of the moving wall (shear_cell/ramp_strain): U(t) = U_w sin^2(pi t / (2 T))
/// for t < T, U_w after, with T = 2 ramp_strain h0 / U_w, so that the wall travels ramp_strain h0
/// during the ramp (h0: the gap when the shear starts). It starts and ends with zero acceleration
/// (largest, pi U_w / (2 T), at mid-ramp); the bed dilates with the rising shear rate (the grains'
/// linear profile is raised with the wall, run_shear_cell).
struct WallRamp
{
  double wall_velocity = 0;  // m/s, U_w
  double duration = 0;       // s, T (0: no ramp)
  WallRamp() = default;
  WallRamp(double U_w, double ramp_strain, double h0);
  bool active(double t) const { return t < duration; }
  double speed(double t) const;  // m/s
};

/// Dimensionless groups of Ge et al. (2023), paper Eq. 2.6-2.7:
///   St = I_c^2 / I_v,  lambda_St = (1 - exp(-18/St)) / (18 - St (1 - exp(-18/St))),
///   G = 12 (I_v + lambda_St I_c^2),  A = a_v - da / (1 + c I_v / I_c), a_v 4, da 3, c 41.
/// Dry (I_v = 0): lambda_St -> 1/9, G = 4/3 I_c^2, A = 1.
double ge_lambda(double St);
double ge_G(double I_c, double I_v);
double ge_A(double I_c, double I_v);

ShearCellResult run_shear_cell(const ShearCellSettings& settings, const Material& material,
                               const ShearCellHooks& hooks = {});

}  // namespace viscol::dem
