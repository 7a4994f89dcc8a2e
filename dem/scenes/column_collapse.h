#pragma once
// The DEM column collapse (paper section 4.3, the FAM column): a column of polydisperse
// grains of length L0 and height H0 against the back wall x = 0 of a horizontal channel, in a
// quasi-2-D slice (periodic across the channel, between flat side walls, or between rough side
// walls of glued grains), on a rough base of glued grains (or a flat frictional floor). Packed by
// deposition under gravity behind a gate at x = L0, trimmed to H0, then released: the gate
// vanishes (instant) or is lifted at a speed.
// The run stops when the deposit is at rest (the contact network slower than a fraction of
// sqrt(g d) over a time window, dem/measure/rest.h), not at a time: the end of the flow is the
// first rest test (rest_speed), the verdict the strict one (strict_rest_speed) the run goes on to.
//
// Axes: x along the channel (flow towards +x), y across it (the slice), z up (gravity -z).
// Stages: (1) deposition, dry (lubrication only slows the settling, the packing it gives is the
// same within its scatter) with the contact model of the run; (2) collapse with the full model.

#include "coupling/collapse/column.h"
#include "coupling/collapse/metrics.h"
#include "coupling/common/parameters.h"
#include "dem/measure/rest.h"
#include "dem/simulation.h"

#include <functional>
#include <string>
#include <vector>

namespace viscol::dem
{
class Checkpointer;
/// The scene's own parameters (section `dem_collapse`). Lengths in mean diameters are converted
/// with the material's d_mean by the scene.
struct ColumnCollapseSpec
{
  enum class Sides { periodic, walls, rough_walls };
  enum class Base { rough, flat };
  enum class Gate { instant, lift };

  double width_diameters = 8;       // d_mean, slice width across the channel
  Sides sides = Sides::periodic;
  double side_wall_mu = 0.3;        // -, friction of flat side walls (sides = walls) and of the
                                    //    flat planes behind rough ones (sides = rough_walls)
  Base base = Base::rough;
  double base_mu = 0.3;             // -, friction of the flat floor (also under a rough base)
  Gate gate = Gate::instant;
  double gate_speed = 0.5;          // m/s, lift speed (gate = lift)
  double youngs_modulus = 2e6;      // Pa, softened DEM modulus (0: material/youngs_modulus)
  bool auto_time_step = true;       // true: dt = the core's stable estimate
  double time_step_safety = 0.5;    // -, factor on the stable estimate (t_c/20 at impact_speed)
  double fill_fraction = 0.32;      // -, solid fraction of the random loose fill before settling
  double fill_margin = 0.12;        // -, extra grain volume deposited above H0 (trimmed away)
  double rest_speed = 0.1;          // sqrt(g d_mean), network grains slower than this ...
  double rest_window = 0.05;        // s, ... at every sample over this window: end of flow
  double strict_rest_speed = 0.02;  // sqrt(g d_mean), the same test at this speed: at rest (the
                                    //    verdict); >= rest_speed: the end of flow is the verdict
  double min_time = 2.0;            // sqrt(H0/g), the collapse runs at least this long
  double max_time = 3.0;            // s, safety stop of the collapse (reported as not at rest)
  double max_deposition_time = 1.0; // s, safety stop of the deposition
  double output_interval = 0.01;    // s, profile/front sampling
  double bin_width = 1.0;           // d_mean, surface-profile bin width
  double connect_gap = 0.5;         // d_mean, vertical gap that detaches a grain from the pile
  int vtk_every = 5;                // particles written every n-th output (0: final state only)
  unsigned seed = 1;
  int seeds = 1;                    // packings seed, seed + 1, ... (the app runs them in turn)

  static void declare(Parameters& prm, const std::string& section = "dem_collapse");
  static ColumnCollapseSpec parse(const Parameters& prm, const std::string& section = "dem_collapse");
};

/// The prepared scene: the particle set, which of them are glued, and where things are.
struct CollapseScene
{
  ParticleSet particles;  // free grains first, then base, side-wall and gate grains
  std::size_t n_free = 0, n_base = 0, n_side = 0, n_gate = 0;
  Domain domain;
  double width = 0;                // m, slice width
  double base_level = 0;           // m, datum of h(x): mean top of the base grains (0 flat)
  double d_mean = 0, d_min = 0, d_max = 0, rho = 0;
  double deposition_time = 0;      // s, simulated
  long deposition_steps = 0;
  double initial_solid_fraction = 0;  // column bulk after trimming
};

/// Everything measured, for summary.json.
struct CollapseResult
{
  CollapseMetrics metrics;
  std::vector<SurfaceProfile> profiles;
  std::vector<double> kinetic_energy;  // J, at each profile time
  std::vector<MotionSample> motion;    // at each profile time
  bool at_rest = false;                // the strict rest test met: metrics are at rest
  bool continuable = false;            // stopped by max_time with a checkpoint kept to go on from
  double rest_speed = 0;               // m/s, v_rest of the end-of-flow test
  double strict_rest_speed = 0;        // m/s, v_rest of the strict test (the verdict)
  bool end_of_flow = false;            // the end-of-flow test (rest_speed) met
  double end_of_flow_time = 0;         // s, when it was met (end_of_flow only)
  CollapseMetrics end_of_flow_metrics; // measured on the profiles up to then (end_of_flow only)
  double collapse_time = 0;            // s, simulated, gate release to rest
  long collapse_steps = 0;
  double time_step = 0;                // s
  std::string time_step_limited_by;
  std::string lubrication_integration = "none";  // explicit | exact (what auto chose) | none (dry)
  long far_lubrication_interval = 1;   // at the end: steps between far-pair evaluations (explicit) or factor refreshes (exact)
  long far_geometry_interval = 1;      // at the end: steps the far pairs' geometry is held (explicit, dem/lubrication_far_geometry_accuracy > 0)
  double kappa = 0;                    // (E / (rho g H0))^(2/3)
  double solid_fraction_bulk = 0;      // deposit interior, at rest
  double solid_fraction_envelope = 0;  // grain volume / (W integral h dx)
  double max_speed_front = 0;          // m/s, largest dx_f/dt between outputs
  std::size_t n_free = 0, n_base = 0, n_side = 0, n_gate = 0;
};

/// Progress and output hooks of a run (all optional).
struct CollapseHooks
{
  std::function<void(const std::string&)> log;
  /// stage ("deposition" | "collapse" | "settling"), simulated time in the stage, fraction
  /// estimate (< 0: unknown, while the deposit settles past the flow's time scale) and a line of
  /// detail (while settling: the fastest network grain against the rest speed).
  std::function<void(const std::string&, double, double, const std::string&)> progress;
  /// Called at each output time of the collapse with the simulation and the new profile.
  std::function<void(const Simulation&, const SurfaceProfile&, int)> output;
  /// Restart in the collapse stage: called once with the profiles restored from the checkpoint
  /// (their outputs were written by the interrupted run; the writers re-adopt them).
  std::function<void(const std::vector<SurfaceProfile>&)> resumed;
  /// Wall-clock/on-signal checkpoints (dem/io/checkpoint.h), polled after each output time.
  Checkpointer* checkpoint = nullptr;
  /// Stopped by max_time before rest: write a last checkpoint there, so a restart with a larger
  /// max_time goes on (result.continuable); the caller keeps the file.
  bool checkpoint_on_limit = false;
};

/// Rough side walls: the mean clear width between the inner faces of the two glued layers (m;
/// the slice width otherwise). The free grains start in [0, width]; each layer's grains touch a
/// flat plane d_max outside it, so their inner faces lie between 0 and d_max - d_min outside.
double clear_width(const CollapseScene& scene);

/// kappa = (E / (rho g H0))^(2/3): the stiffness number (overlap at the base ~ d / kappa).
double stiffness_number(double youngs_modulus, double rho, double gravity, double height);

/// The model settings with the scene's modulus and (when asked) the stable time step.
SimulationSettings collapse_settings(const SimulationSettings& model,
                                     const ColumnCollapseSpec& spec, double d_min, double rho);

/// Stage 1: rough base, random loose fill behind the gate, dry settling, trimming to H0.
CollapseScene prepare_column(const ColumnGeometry& column, const ColumnCollapseSpec& spec,
                             const SimulationSettings& model, double d_min, double d_max,
                             double rho, const MetricsSettings& metrics,
                             const CollapseHooks& hooks = {});

/// Stage 2: release and run to rest; measures with measure_collapse.
CollapseResult run_collapse(const CollapseScene& scene, const ColumnGeometry& column,
                            const ColumnCollapseSpec& spec, const SimulationSettings& model,
                            const MetricsSettings& metrics, const CollapseHooks& hooks = {});

}  // namespace viscol::dem
