#pragma once
// Two-phase incompressible mu(I) flow in the vertical plane (x along the bed, z up), after
// Lagree, Staron & Popinet (JFM 2011): a granular phase (c = 1) with the viscosity of
// granular_viscosity.h under a light, weakly viscous ambient phase (c = 0); c is a conservative
// level set (Olsson & Kreiss, JCP 2005) advected by the flow. Taylor-Hood Q2/Q1 for (u, p), Q2
// for c, parallel::distributed::Triangulation with adaptive refinement on the interface and the
// flowing layer. See docs/mu_i_2d.md for the equations and the discretisation.
//
// One time step (step()):
//  1. Oseen/Stokes solve with the viscosity lagged from the previous iterate (Picard):
//     rho (u^{n+1} - u^n)/dt + rho (u^n . grad) u^{n+1} - div(2 eta^n D(u^{n+1})) + grad p = rho g,
//     or with the stress linearised in (u, p) about it (Newton), repeated to a tolerance;
//     div u^{n+1} = 0; sparse direct solve (MUMPS through Trilinos Amesos), or FGMRES with a
//     block upper-triangular preconditioner (ML AMG on the velocity block, pressure mass matrix
//     weighted by 1/eta for the Schur complement). dt = 0: steady Stokes (no inertia), repeated
//     as a Picard iteration by solve_steady().
//  2. Conservative Galerkin advection of c by u^{n+1}, Crank-Nicolson.
//  3. reinit_steps pseudo-time steps of the conservative re-initialisation
//     dc/dtau + div(c (1 - c) n) = div(eps (grad c . n) n), n = grad c / |grad c|.
// Steps 2 and 3 keep the integral of c exactly (up to the linear solver tolerance).

#include "continuum/mu_i_2d/granular_viscosity.h"
#include "coupling/collapse/metrics.h"
#include "coupling/rheology/range_monitor.h"
#include "coupling/rheology/rheology_law.h"

#include <deal.II/base/function.h>
#include <deal.II/base/index_set.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace viscol::mu_i_2d
{
/// How surface_profile() reads h(x) off the phase field (docs/mu_i_2d.md, "Surface profile").
enum class ProfileMethod
{
  thickness,       // h = eps ln(exp(m/eps) - 1), m = int c dz: the sharp layer whose
                   // equilibrium profile on the bed holds m (0 where m <= eps ln 2)
  depth_integral,  // h(x) = m = integral of c dz over the column at x
  contour          // h(x) = the highest z where c = 1/2
};

enum class BottomCondition
{
  no_slip,
  coulomb_friction  // tau = mu_w p u/|u| (regularised), no penetration
};

struct FlowConfig
{
  // Domain [0, length] x [0, height]; boundary ids 0 x = 0, 1 x = length, 2 bottom, 3 top.
  double length = 0.2, height = 0.05;  // m
  unsigned int coarse_nx = 20, coarse_nz = 5;
  // Or a coarse mesh from a file (channel_mesh.h: ids 0/1 walls, 2 bed, 3 open top), refined
  // globally until no cell side exceeds mesh_max_cell; its top sets `height`.
  std::string mesh_file;
  double mesh_max_cell = 0.01, mesh_min_height = 0.04;  // m
  unsigned int adaptive_levels = 2;    // refinement levels above the coarse mesh
  bool periodic_x = false;             // periodic in x (incline layer) instead of side walls
  bool side_walls_free_slip = false;
  double gx = 0, gz = -9.81;           // m/s^2
  BottomCondition bottom = BottomCondition::no_slip;
  double wall_friction = 0.4;          // -, mu_w of the friction law
  double friction_slip_velocity = 1e-4;  // m/s, regularisation of the friction law

  rheology::RheologyLaw law = rheology::RheologyLaw::paper_default();
  GranularConstants granular;
  double rho_granular = 1600;  // kg/m^3, bulk density of the granular phase
  double rho_ambient = 1.2;    // kg/m^3
  double eta_ambient = 1e-3;   // Pa s

  bool track_phase = true;     // false: c = 1 everywhere, frozen (incline layer tests)
  double interface_width_cells = 0.6;  // eps of the conservative level set, in finest cells
  unsigned int reinit_steps = 2;
  // Nonlinear iterates per time step: at most nonlinear_iterations, fewer once the relative
  // change of the velocity falls below nonlinear_tolerance. Picard (lagged eta) unless newton:
  // the stress 2 eta(|gamma_dot|, p) D linearised in u and p (consistent tangent) with a
  // backtracking line search on the momentum residual. Newton is for steady flows
  // (solve_steady: the Bagnold layer in 7 iterates against Picard's 245); on a collapse the
  // iterates cross the cap's kink at many points and Newton costs more than iterated Picard
  // (docs/mu_i_2d.md "Nonlinear iteration and the viscosity cap"), so the collapse driver does
  // not offer it.
  bool newton = false;
  // Anderson acceleration of the Picard iterates (Walker & Ni, SINUM 2011): the next iterate is
  // the combination of the last anderson_depth + 1 Picard solves whose residuals g - x combine to
  // the smallest velocity norm. 0: plain Picard. Not with newton.
  unsigned int anderson_depth = 0;
  unsigned int nonlinear_iterations = 1;
  double nonlinear_tolerance = 0;
  std::string direct_solver = "Amesos_Mumps";  // Trilinos Amesos solver of the flow system
  bool iterative_solver = false;  // true: FGMRES + block preconditioner (AMG, 1/eta mass matrix)
  double flowing_shear_rate = 1.0;  // 1/s, cells of the granular phase above it are refined
};

struct StepInfo
{
  double picard_change = 0;   // relative change of the velocity in the last nonlinear iterate
  unsigned int iterations = 0;  // nonlinear iterates done in this step
  double max_speed = 0;       // m/s, in the granular phase (c >= 0.5)
};

class TwoPhaseSolver
{
public:
  TwoPhaseSolver(const FlowConfig& config, MPI_Comm comm);
  ~TwoPhaseSolver();

  /// Coarse mesh, then `adaptive_levels` refinements around the interface of the initial phase
  /// c0 = 1/(1 + exp(-s/eps)), s(x, z) the signed distance (> 0 inside the granular phase).
  void setup(const std::function<double(double, double)>& signed_distance);

  /// Checkpoint (collective): the mesh and the fields u, p, c through deal.II's own
  /// serialization (parallel::distributed::Triangulation::save with SolutionTransfer data), into
  /// the files `prefix`, `prefix`.info and `prefix`_fixed.data.
  void save(const std::string& prefix) const;
  /// Instead of setup(): the coarse mesh, then the mesh and fields written by save() (any
  /// number of ranks; the same number gives the same partition).
  void load(const std::string& prefix);

  /// One time step of size dt (s); dt = 0: nonlinear iterates of the steady Stokes problem.
  StepInfo step(double dt);
  /// Nonlinear (Picard or Newton) iteration of the steady problem until the relative change < tol.
  /// Returns the number of iterations; throws std::runtime_error if max_iterations is reached.
  unsigned int solve_steady(double tol, unsigned int max_iterations);

  /// Largest stable step for the advection of c: cfl * min over cells h_K / |u|_K (s).
  double advective_time_step(double cfl) const;
  /// Refines the interface band and the flowing layer, coarsens the rest (keeps u, p, c).
  void adapt_mesh();

  double phase_volume() const;        // m^2: integral of c
  double max_granular_speed() const;  // m/s, max |u| where c >= 0.5
  bool finite() const;                // false if u, p or c hold NaN / Inf
  /// For each of n columns (x_j = (j + 1/2) L/n): the sharp thickness of the depth integral
  /// (thickness), the integral of c dz over the column (depth_integral) or the largest z where
  /// c = 0.5 (contour).
  SurfaceProfile surface_profile(unsigned int n_columns, double time,
                                 ProfileMethod method = ProfileMethod::thickness) const;
  /// || u_x - exact(z) ||_L2 / || exact ||_L2 over the domain (incline tests).
  double relative_l2_error_ux(const std::function<double(double)>& exact) const;
  /// u_x at the point (x, z) (any rank may own it; every rank gets the value).
  double velocity_x_at(double x, double z) const;

  /// VTU/PVTU of velocity, pressure, phase, viscosity, I_c, I_v; returns the .pvtu file name.
  std::string write_vtu(const std::string& directory, unsigned int index) const;

  /// Wall seconds spent so far in: flow assembly, flow solve, phase (advection + reinit), mesh
  /// adaptation (this rank).
  struct Timings
  {
    double assemble = 0, solve = 0, phase = 0, adapt = 0;
  };
  const Timings& timings() const { return time_spent; }
  /// Iterative flow solves so far and their outer FGMRES iterations (0 with the direct solver);
  /// flow steps and their nonlinear iterates.
  struct SolverStats
  {
    unsigned long solves = 0, iterations = 0, max_iterations = 0;
    // every flow step (direct or iterative): steps, their nonlinear iterates, the most in one
    unsigned long steps = 0, nonlinear_iterations = 0;
    unsigned int max_nonlinear_iterations = 0;
    unsigned long halvings = 0, newton_fallbacks = 0;  // Newton line search: step halvings, Picard fallbacks
  };
  const SolverStats& solver_stats() const { return stats; }

  /// From now on each time step (dt > 0, phase tracked) adds the granular phase's flowing
  /// quadrature points (|gamma_dot| > flowing_shear_rate) of its first Picard assembly, i.e. the
  /// state at the start of the step, to `tally` with the measure c JxW dt (m^2 s per unit width);
  /// points with p <= 0 count as unconfined. This rank's points only; null: off.
  void set_range_tally(rheology::RangeTally* tally) { range_tally = tally; }

  double finest_cell_size() const { return h_fine; }
  unsigned long n_cells() const;
  unsigned long n_flow_dofs() const { return dof_flow.n_dofs(); }
  double interface_eps() const { return eps; }
  MPI_Comm communicator() const { return comm; }

private:
  void make_coarse_mesh();
  void setup_dofs();
  /// The flow system at the current iterate: Picard (lagged eta), or with newton_terms the
  /// Newton linearisation (the solve then gives the next iterate).
  void assemble_flow(double dt, bool newton_terms);
  /// || b(x) - A(x) x ||, A and b the Picard system assembled at x (= the current solution).
  double flow_residual_norm(double dt, const dealii::TrilinosWrappers::MPI::Vector& x);
  void solve_flow();
  /// step(): at most max_iterations nonlinear iterates, fewer below the relative change tol.
  StepInfo iterate_step(double dt, unsigned int max_iterations, double tol);
  /// Anderson step: g (the Picard solve from the current iterate) and f = g - x (its change)
  /// enter the history; `solution` (and g) become the mixed next iterate.
  void anderson_mix(dealii::TrilinosWrappers::MPI::Vector& g,
                    const dealii::TrilinosWrappers::MPI::Vector& f,
                    std::vector<dealii::TrilinosWrappers::MPI::Vector>& g_history,
                    std::vector<dealii::TrilinosWrappers::MPI::Vector>& f_history);
  void solve_flow_iterative(dealii::TrilinosWrappers::MPI::Vector& x);
  /// Euclidean norm of the velocity coefficients of an owned (non-ghosted) flow vector.
  double velocity_norm(const dealii::TrilinosWrappers::MPI::Vector& v) const;
  /// Dot product of the velocity coefficients of two owned flow vectors.
  double velocity_dot(const dealii::TrilinosWrappers::MPI::Vector& a,
                      const dealii::TrilinosWrappers::MPI::Vector& b) const;
  void setup_block_preconditioner_matrices();
  void advect_phase(double dt);
  void reinitialise_phase();
  void flag_cells();

  FlowConfig cfg;
  MPI_Comm comm;
  double h_fine = 0, eps = 0;
  bool have_iterate = false;  // false until the first flow solve
  double residual_scale = 0;  // || b || of the last flow_residual_norm (its round-off scale)
  rheology::RangeTally* range_tally = nullptr;
  double tally_weight = 0;    // dt of the assembly that feeds range_tally (0: none)
  Timings time_spent;
  SolverStats stats;

  dealii::parallel::distributed::Triangulation<2> tria;
  dealii::FESystem<2> fe_flow;
  dealii::FE_Q<2> fe_phase;
  dealii::DoFHandler<2> dof_flow, dof_phase;
  dealii::IndexSet flow_owned, flow_relevant, phase_owned, phase_relevant;
  dealii::AffineConstraints<double> flow_constraints, phase_constraints;

  dealii::TrilinosWrappers::SparseMatrix flow_matrix, phase_matrix;
  // Block preconditioner (iterative_solver): the flow dofs are numbered velocity first
  // ([0, n_velocity)), then pressure; the velocity block and the 1/eta-weighted pressure mass
  // matrix are assembled apart, in their own index spaces (pressure shifted by -n_velocity).
  dealii::types::global_dof_index n_velocity = 0;
  dealii::IndexSet velocity_owned, velocity_relevant, pressure_owned, pressure_relevant;
  dealii::AffineConstraints<double> velocity_constraints, pressure_constraints;
  dealii::TrilinosWrappers::SparseMatrix velocity_matrix, pressure_mass, pressure_laplace;
  double schur_inv_dt = 0;  // 1/dt of the last assembly (0: steady, no Laplacian term)
  dealii::TrilinosWrappers::MPI::Vector flow_rhs, phase_rhs;
  dealii::TrilinosWrappers::MPI::Vector solution, old_solution;  // ghosted: iterate, time n
  dealii::TrilinosWrappers::MPI::Vector phase;                    // ghosted
  std::function<double(double, double)> initial_distance;
};

}  // namespace viscol::mu_i_2d
