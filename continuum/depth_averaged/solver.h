#pragma once
// Depth-averaged granular flow along a 1-D channel: finite volumes on the active cells of a deal.II
// Triangulation<1> (Mesh1D), MUSCL/minmod reconstruction of (h, u), HLL fluxes, SSP-RK2 (Heun) in
// time with a CFL step, and an implicit, non-reversing basal friction that stops a flow exactly.
// See docs/depth_averaged.md for the equations, the scheme and its measured accuracy and cost.

#include "continuum/depth_averaged/kernels.h"
#include "continuum/depth_averaged/mesh.h"
#include "coupling/collapse/metrics.h"
#include "coupling/rheology/range_monitor.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace viscol::depth_averaged
{
enum class Boundary
{
  wall,    // reflective: no mass or momentum crosses
  outflow  // transmissive (zero gradient); mass leaving is counted in mass_out()
};

enum class Reconstruction
{
  first_order,  // piecewise constant (Godunov-type HLL)
  muscl         // piecewise linear (h, u), slopes limited by SchemeSettings::limiter
};

/// The physical problem: channel, bed, gravity, friction and the initial depth (at rest).
struct ShallowProblem
{
  double x_min = 0, x_max = 1;  // m
  int n_cells = 200;            // cells of the initial (coarsest) mesh
  std::string mesh_file;        // a 1-D mesh instead of the uniform one (empty: uniform)
  double gravity = 9.81;        // m/s^2
  double slope_rad = 0;         // bed inclination, positive downhill in +x
  double earth_pressure = 1;    // k in the pressure k g cos(theta) h^2 / 2
  Boundary left = Boundary::wall, right = Boundary::wall;
  FrictionModel friction;
  /// Mean initial depth over the cell [a, b] (m). The material starts at rest.
  std::function<double(double a, double b)> initial_depth;

  /// Throws InputError for an impossible setting.
  void validate() const;
};

struct SchemeSettings
{
  Reconstruction reconstruction = Reconstruction::muscl;
  Limiter limiter = Limiter::mc;
  /// true: the velocity slope of a wet cell next to a dry one is the one-sided slope from its wet
  /// neighbour (a dry cell holds no velocity); false: the dry cell's u = 0 enters the limiter,
  /// which then flattens u in the front cell.
  bool one_sided_front = true;
  double cfl = 0.45;       // Courant number per stage; 0.5 is the positivity limit
  double max_dt = 1.0;     // s, upper bound on the step (the CFL step wins when smaller)
  double dry_depth = 1e-10;  // m: below it a cell holds no momentum (u = 0)
  bool adaptive = false;   // refine near fronts and steep gradients, coarsen elsewhere
  int max_refinement = 2;  // levels above the initial mesh
  int adapt_interval = 5;  // steps between adaptations
  double refine_fraction = 0.05;  // refine where |jump of h| > this fraction of max h
  /// true (always, in a collapse): a stage above the positivity limit or with a negative depth
  /// is retried with half the step. false only for the stability map (viscol bench --target
  /// stability): cfl may exceed 0.5, no retry, negative depths are clipped to 0 and the clipped
  /// volume counted (clipped_volume()), so a too large step shows as lost mass conservation.
  bool positivity_guard = true;

  void validate() const;
};

class Solver
{
public:
  Solver(const ShallowProblem& problem, const SchemeSettings& scheme);

  /// One SSP-RK2 step with dt = min(max_dt, CFL step, t_stop - t); returns dt.
  double step(double t_stop = 1e300);
  /// Steps until time() == t (exactly).
  void advance_to(double t);

  double time() const { return t; }
  long n_steps() const { return steps; }
  int n_cells() const { return mesh.n_cells(); }
  const std::vector<double>& x() const { return mesh.centres(); }
  const std::vector<double>& dx() const { return mesh.widths(); }
  const std::vector<double>& h() const { return depth; }
  const std::vector<double>& q() const { return discharge; }
  /// Volume per unit width in the channel, sum h dx (m^2), and what left through outflow ends.
  double mass() const;
  double mass_out() const { return outflow_mass; }
  /// Volume (m^2) added by clipping negative depths; always 0 with the positivity guard.
  double clipped_volume() const { return clipped; }
  /// Stage retries of the positivity guard so far (each halves the step once).
  long n_retries() const { return retries; }
  /// Largest |u| over cells deeper than `min_depth`.
  double max_velocity(double min_depth) const;
  /// h(x) now: the finest cells' centres and both channel ends (its trapezoid integral is sum h dx).
  SurfaceProfile profile() const;
  /// Adds the flowing cells (deeper than the dry depth, |u| > min_speed) to `tally`: the basal
  /// I_c, I_v of the Bagnold closure (basal_state) with the measure h dx dt (m^2 s per unit
  /// width). Call after each step with the step's dt (the state at the end of the step).
  void tally_range(rheology::RangeTally& tally, double dt, double min_speed) const;
  /// VTU of h, u, q, mu_eff, I_c, I_v, refinement level.
  std::string vtu() const;

  /// What a checkpoint holds of the solver (docs/checkpoints.md): the active cells (centres and
  /// levels, x order), the cell averages h and q, the time and the counters. The work arrays
  /// are rebuilt by every stage and hold nothing between steps.
  struct State
  {
    double t = 0, outflow_mass = 0, clipped = 0;
    long steps = 0, retries = 0;
    std::vector<double> centres;
    std::vector<int> levels;
    std::vector<double> h, q;
  };
  State state() const;
  /// Continues from `s`, written by a solver of the same problem and scheme: the next step is
  /// the one that solver took next, bit for bit. False (this solver then unusable) when its
  /// cells are not a refinement of this problem's initial mesh or its arrays do not fit them.
  bool restore(const State& s);

private:
  ShallowProblem prm;
  SchemeSettings sch;
  Mesh1D mesh;
  std::vector<double> depth, discharge;
  double t = 0, outflow_mass = 0, G = 0, g_sin = 0, kG = 0, clipped = 0;
  long steps = 0, retries = 0;
  FrictionConstants fconst;  // the law's constants, evaluated once
  double mu_s = 0;           // fconst.mu_s
  // work arrays (sized once per mesh change; no allocation in the step loop)
  std::vector<double> h1, q1, h2, q2, face_mass, face_mom, u_c, slope_h, slope_u;
  std::vector<char> stuck;
  // the friction passes over the moving cells: cell index, |u*|, k_c, k_v, speed, accepted
  std::vector<int> fr_cell;
  std::vector<double> fr_a, fr_kc, fr_kv, fr_v;
  std::vector<char> fr_ok;
  std::vector<double> inv_width, inv_spacing;  // 1/dx[k]; 1/(x[k] - x[k-1]) (k >= 1)
  std::vector<double> inv_face_width;  // face f: 1/min(dx[f-1], dx[f]) (ends: the end cell's)
  /// Every cell outside [lo, hi] is dry (h = q = 0) at the start of the step and in both stages'
  /// work arrays: the loops run over this window only (the state is the same bit for bit).
  int win_lo = 0, win_hi = -1;
  /// What the last step's final pass measured on the new state, so that the next step needs no
  /// pass of its own (valid until the mesh or the state is replaced: adapt, restore): the CFL
  /// rate max(speed / width) over the faces (cfl_rate), max |u| over cells deeper than the dry
  /// depth, and the first and last wet cell.
  struct StepMeasures
  {
    bool valid = false;
    double rate = 0, max_u = 0;
    int first_wet = 0, last_wet = -1;
  } measured;

  void resize_work();
  /// The window of the current state: the wet cells plus a margin that the front cannot cross
  /// in one step (CFL <= 1/2 per stage), and the reconstruction's neighbours.
  void update_window();
  /// The same from the wet range [a, b] (a > b: all dry).
  void set_window(int a, int b);
  /// Forward Euler stage from (h, q) to (h_out, q_out) on the window; returns the largest CFL
  /// number it used (dt * speed / dx); negative when a depth turned negative (the caller retries).
  double euler_stage(const double* h, const double* q, double dt, double* h_out, double* q_out,
                     double& mass_lost);
  /// max(HLL speed / width) over the faces of the current state (cfl / rate is the step).
  double cfl_rate() const;
  void adapt();
};

}  // namespace viscol::depth_averaged
