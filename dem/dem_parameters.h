#pragma once
// The DEM model's own parameters (section `dem`, declared once here): damping (restitution or
// alpha, end-of-contact rule), lubrication regularisation, time step and its checks, skin.
// Combined with the shared `material` section (coupling/common/material.h) into the settings of
// a Simulation by make_settings().

#include "coupling/common/material.h"
#include "coupling/common/parameters.h"
#include "dem/simulation.h"

namespace viscol::dem
{
struct DemParameters
{
  bool damping_from_restitution = true;  // false: use `alpha` as given
  double alpha = 0.9;                    // -, Tsuji alpha when damping_from_restitution is false
  bool clip_attractive = false;          // end-of-contact rule (restitution.h)
  double gap_min = 0.1;                  // mean diameters
  double gap_max = 1.0;                  // mean diameters
  bool use_G_f = true;
  double theta_c = 0.5;                  // rad
  bool tangential_lubrication = true;    // Eq. 2.2b on (false: normal lubrication only)
  TangentialLubricationForm tangential_form = TangentialLubricationForm::sphere_wall;
  bool tangential_G_f = true;            // Eq. 2.2b times G_f^2 as Eq. 2.2a
  bool lubrication_in_contact = true;    // lubrication of overlapping pairs at gap_min
  LubricationIntegration lubrication_integration = LubricationIntegration::automatic;  // lubrication.h
  int lubrication_far_interval = 20;     // steps, Lubrication::far_interval
  double lubrication_far_geometry_accuracy = 0.01;  // -, Lubrication::far_geometry_accuracy
  bool drag = false;                     // Stokes drag against the imposed fluid profile
  double time_step = 2e-7;               // s
  double time_step_safety = 0.2;         // -
  double impact_speed = 0.5;             // m/s
  bool allow_unstable_time_step = false;
  bool adaptive_threads = true;  // thread_governor.h
  double skin = 0.1;                     // smallest diameters
  double max_overlap_fraction = 0.2;     // -

  static void declare(Parameters& prm, const std::string& section = "dem");
  static DemParameters parse(const Parameters& prm, const std::string& section = "dem");
  /// The fluid keys (gap_min, gap_max, use_G_f, theta_c, tangential_lubrication,
  /// tangential_form, tangential_G_f, lubrication_in_contact, lubrication_integration, lubrication_far_interval, lubrication_far_geometry_accuracy, drag) and time_step_safety, for scenes that build their own
  /// settings (shear cell): declared here once, skipped when the command has declared them
  /// already; declare() includes them.
  static void declare_fluid(Parameters& prm, const std::string& section = "dem");
  /// The lubrication regularisation and scheme of declare_fluid() into `l` (gaps in metres from
  /// the mean diameter); eta_f is the caller's.
  static void apply_fluid(const Parameters& prm, Lubrication& l, double d_mean,
                          const std::string& section = "dem");
};

/// The dem/lubrication_integration values: "auto" | "explicit" | "exact" (InputError otherwise).
LubricationIntegration lubrication_integration_from(const std::string& name);

/// Settings for grains of `material` under this model: alpha(e) derived here (once), gaps in
/// metres from the mean diameter, lubrication on when material.eta_f > 0. Domain, gravity and
/// drag profile are the scene's.
SimulationSettings make_settings(const Material& material, const DemParameters& dem);

}  // namespace viscol::dem
