#include "continuum/mu_i_2d/collapse.h"

#include "continuum/mu_i_2d/checkpoint.h"
#include "continuum/mu_i_2d/two_phase_solver.h"
#include "coupling/common/interrupt.h"
#include "coupling/common/parameters.h"

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace viscol::mu_i_2d
{
namespace
{
constexpr double standard_gravity = 9.81;  // m/s^2
constexpr double pi = 3.14159265358979323846;

/// Signed distance to the free faces (x = L0, z = H0) of the column [0, L0] x [0, H0]; > 0 inside.
double column_distance(double x, double z, double L0, double H0)
{
  if (x <= L0 && z <= H0)
    return std::min(L0 - x, H0 - z);
  return -std::hypot(std::max(x - L0, 0.0), std::max(z - H0, 0.0));
}
}  // namespace

void validate(const Settings& s, const ColumnGeometry& column, const Material& material)
{
  column.validate();
  material.validate();
  const double h_fine = column.height / s.cells_per_height;
  const double h_coarse = h_fine * std::pow(2.0, s.adaptive_levels);
  if (s.mesh_file.empty() && h_coarse > column.height * s.domain_height_factor)
    throw InputError("mu_i_2d/adaptive_levels: the coarse cells (" + std::to_string(h_coarse) +
                     " m) would exceed the domain height; lower it or raise cells_per_height");
  if (h_fine < 0.25 * material.d_mean())
    throw InputError("mu_i_2d/cells_per_height: finest cells below d/4 leave the continuum "
                     "limit; lower it");
  if (s.cfl > 1.0 && !s.allow_large_cfl)
    throw InputError("mu_i_2d/cfl: the explicit level-set transport is unstable above 1");
}

namespace
{
/// Bulk density of the granular phase: phi rho_p + (1 - phi) rho_f with phi = phi_s(0, 0).
double granular_bulk_density(const Settings& s, const Material& material,
                             const rheology::RheologyLaw& law)
{
  const double phi = law.phi(0, 0).value;
  return phi * material.rho_p + (1 - phi) * s.fluid_density;
}
}  // namespace

std::string viscosity_cap_warning(const Settings& s, const Material& material,
                                  const ColumnGeometry& column, const rheology::RheologyLaw& law)
{
  // Below yield the capped viscosity lets a layer of depth H0 at the yield stress mu_s p move
  // its surface at mu_s rho_g g H0^2 / (2 eta_max): an upper bound of the deposit's creep.
  const double rho_g = granular_bulk_density(s, material, law);
  const double creep = law.mu_static() * rho_g * standard_gravity * column.height * column.height /
                       (2 * s.viscosity_cap);
  if (!(creep > s.rest_speed))
    return "";
  std::ostringstream m;
  m << std::setprecision(3) << "warning: mu_i_2d/viscosity_cap = " << s.viscosity_cap
    << " Pa s lets the deposit creep at up to " << creep << " m/s, above mu_i_2d/rest_speed = "
    << s.rest_speed << " m/s: it may not come to rest before end_time (a cap >= "
    << creep / s.rest_speed * s.viscosity_cap << " Pa s holds it)";
  return m.str();
}

CollapseRun run_collapse(const Settings& s, const Material& material, const ColumnGeometry& column,
                         const rheology::RheologyLaw& law, MPI_Comm comm, const CollapseIO& io)
{
  validate(s, column, material);
  const auto start = std::chrono::steady_clock::now();
  const auto log = [&](const std::string& line) {
    if (io.log)
      io.log(line);
  };

  FlowConfig cfg;
  const double h_fine = column.height / s.cells_per_height;
  const double h_coarse = h_fine * std::pow(2.0, s.adaptive_levels);
  cfg.length = column.channel_length;
  cfg.height = column.height * s.domain_height_factor;
  cfg.coarse_nx = static_cast<unsigned int>(std::ceil(cfg.length / h_coarse - 1e-9));
  cfg.coarse_nz = static_cast<unsigned int>(std::ceil(cfg.height / h_coarse - 1e-9));
  cfg.adaptive_levels = s.adaptive_levels;
  cfg.mesh_file = s.mesh_file;
  cfg.mesh_max_cell = h_coarse;
  cfg.mesh_min_height = column.height;
  const double slope = column.slope_deg * pi / 180;
  cfg.gx = standard_gravity * std::sin(slope);
  cfg.gz = -standard_gravity * std::cos(slope);
  cfg.bottom = s.bottom == "coulomb" ? BottomCondition::coulomb_friction : BottomCondition::no_slip;
  cfg.wall_friction = s.wall_friction;
  cfg.friction_slip_velocity = s.friction_slip_velocity;
  cfg.side_walls_free_slip = s.side_walls_free_slip;
  cfg.law = law;
  cfg.granular.d = material.d_mean();
  cfg.granular.rho_p = material.rho_p;
  cfg.granular.eta_f = material.eta_f;
  cfg.granular.eta_max = s.viscosity_cap;
  cfg.rho_granular = granular_bulk_density(s, material, law);
  cfg.rho_ambient = s.ambient_density;
  cfg.eta_ambient = s.ambient_viscosity;
  cfg.track_phase = true;
  cfg.interface_width_cells = s.interface_width;
  cfg.reinit_steps = s.reinit_steps;
  cfg.nonlinear_iterations = s.nonlinear_iterations;
  cfg.nonlinear_tolerance = s.nonlinear_tolerance;
  cfg.anderson_depth = s.anderson_depth;
  cfg.direct_solver = s.direct_solver == "mumps" ? "Amesos_Mumps" : "Amesos_Klu";
  cfg.iterative_solver = s.linear_solver == "iterative";
  cfg.flowing_shear_rate = s.flowing_shear_rate;

  TwoPhaseSolver solver(cfg, comm);
  const CheckpointControl& ck = io.checkpoint;
  const bool checkpoints = !ck.directory.empty();
  if (checkpoints)
    install_interrupt_handlers();
  const bool root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
  rheology::RangeTally local_range(law.validity());
  if (io.monitor_range)
    solver.set_range_tally(&local_range);
  const double L0 = column.length, H0 = column.height;

  CollapseRun run;
  run.range = rheology::RangeTally(law.validity());
  LoopState loop;
  loop.next_profile = s.profile_interval;
  loop.next_vtu = s.vtu_interval;
  std::string restart_from;
  if (checkpoints && ck.restart)
  {
    // Every rank reads the (small) state file; the mesh and fields come through deal.II.
    restart_from = checkpoint_to_read(ck);
    read_checkpoint_state(restart_from, ck, run, loop);
    try
    {
      solver.load(restart_from + "/mesh");
    }
    catch (const std::exception&)
    {
      // deal.II's own message is many lines; the file set is what the user must know about.
      throw InputError("checkpoint/restart: " + restart_from +
                       "/mesh is not a usable checkpoint (damaged or missing mesh/field files)");
    }
    if (root)
      local_range = run.range;  // the summed tally so far, carried on by rank 0
  }
  else
    solver.setup([L0, H0](double x, double z) { return column_distance(x, z, L0, H0); });

  run.h_fine = solver.finest_cell_size();
  if (run.h_fine < 0.25 * material.d_mean())  // a mesh file may be finer than cells_per_height
    throw InputError("mu_i_2d/mesh_file: its finest cells (" + std::to_string(run.h_fine) +
                     " m after adaptive_levels) are below d/4; use a coarser mesh");
  run.interface_eps = solver.interface_eps();
  run.bulk_density = cfg.rho_granular;
  run.ranks = dealii::Utilities::MPI::n_mpi_processes(comm);
  const unsigned int n_columns =
      static_cast<unsigned int>(std::ceil(column.channel_length / (0.5 * run.h_fine) - 1e-9));
  const std::pair<const char*, ProfileMethod> methods[] = {
      {"thickness", ProfileMethod::thickness},
      {"depth-integral", ProfileMethod::depth_integral},
      {"contour", ProfileMethod::contour}};
  ProfileMethod method = ProfileMethod::thickness;
  for (const auto& [name, m] : methods)
    if (s.surface_profile == name)
      method = m;
  auto record = [&](double t) {
    run.history.push_back(solver.surface_profile(n_columns, t, method));
    const double V = solver.phase_volume();
    run.phase_volume.push_back(V);
    run.max_phase_volume_error =
        std::max(run.max_phase_volume_error, std::abs(V - loop.V0) / loop.V0);
  };
  auto write_fields = [&](double t) {
    if (io.vtu_directory.empty() || s.vtu_interval <= 0)
      return;
    run.vtu_files.emplace_back(t, solver.write_vtu(io.vtu_directory, loop.vtu_index++));
  };
  if (restart_from.empty())
  {
    loop.V0 = solver.phase_volume();
    record(0);
    write_fields(0);
    run.max_cells = solver.n_cells();
    run.max_flow_dofs = solver.n_flow_dofs();
  }
  {
    std::ostringstream m;
    m << "mu_i_2d: " << solver.n_cells() << " cells, " << solver.n_flow_dofs()
      << " flow dofs, finest h " << run.h_fine << " m, eps " << run.interface_eps << " m, rho "
      << cfg.rho_granular << " kg/m^3, " << run.ranks << " rank(s)";
    if (!restart_from.empty())
      m << "; restart from " << restart_from << " at step " << run.steps << ", t " << loop.t << " s";
    log(m.str());
  }

  // Wall-clock checkpoints (rank 0's clock), signals (any rank's) and the stop step, agreed by
  // one reduction per step so that every rank writes and stops together.
  auto last_checkpoint = std::chrono::steady_clock::now();
  auto poll_checkpoint = [&] {
    int want[2] = {interrupt_signal(), 0};
    if (root && ck.interval > 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint).count() >=
            ck.interval)
      want[1] = 1;
    if (ck.stop_at_step >= 0 && long(run.steps) >= ck.stop_at_step)
      want[1] = 1;
    MPI_Allreduce(MPI_IN_PLACE, want, 2, MPI_INT, MPI_MAX, comm);
    if (!want[0] && !want[1])
      return;
    const auto t0 = std::chrono::steady_clock::now();
    run.range = reduce_tally(local_range, comm);
    LoopState saved = loop;
    saved.wall_before += std::chrono::duration<double>(t0 - start).count();
    saved.time_assemble += solver.timings().assemble;
    saved.time_solve += solver.timings().solve;
    saved.time_phase += solver.timings().phase;
    saved.time_adapt += solver.timings().adapt;
    saved.flow_solves += solver.solver_stats().solves;
    saved.flow_iterations += solver.solver_stats().iterations;
    saved.flow_max_iterations = std::max(saved.flow_max_iterations, solver.solver_stats().max_iterations);
    saved.nonlinear_iterations += solver.solver_stats().nonlinear_iterations;
    saved.nonlinear_max_iterations = std::max<unsigned long>(
        saved.nonlinear_max_iterations, solver.solver_stats().max_nonlinear_iterations);
    const unsigned long bytes = write_checkpoint(solver, run, saved, ck, comm);
    last_checkpoint = std::chrono::steady_clock::now();
    {
      std::ostringstream m;
      m << std::setprecision(3) << "checkpoint: " << ck.directory << " at step " << run.steps
        << ", t " << loop.t << " s (" << bytes / 1e6 << " MB, "
        << std::chrono::duration<double>(last_checkpoint - t0).count() << " s)";
      log(m.str());
    }
    const bool stop_step = ck.stop_at_step >= 0 && long(run.steps) >= ck.stop_at_step;
    if (want[0] || stop_step)
    {
      const int sig = want[0] ? want[0] : SIGTERM;
      const std::string why =
          want[0] ? "interrupted by " + signal_name(sig) : "stopped at checkpoint/stop_at_step";
      throw Interrupted(why + " at step " + std::to_string(run.steps) + ": checkpoint written to " +
                            ck.directory + "; " + ck.hint,
                        sig);
    }
  };

  // Free-fall time of the column: the deposit is not declared at rest before a few of these.
  const double t_fall = std::sqrt(H0 / standard_gravity);
  double& t = loop.t;
  while (t < s.end_time - 1e-12)
  {
    const double dt = std::min({s.max_time_step, solver.advective_time_step(s.cfl), s.end_time - t});
    const StepInfo info = solver.step(dt);
    t += dt;
    ++run.steps;
    if (!solver.finite())
      throw std::runtime_error("mu_i_2d: NaN at t = " + std::to_string(t) +
                               " s; lower mu_i_2d/cfl or mu_i_2d/max_time_step");
    loop.peak_speed = std::max(loop.peak_speed, info.max_speed);
    if (run.steps % s.refine_interval == 0)
    {
      solver.adapt_mesh();
      run.max_cells = std::max(run.max_cells, solver.n_cells());
      run.max_flow_dofs = std::max(run.max_flow_dofs, solver.n_flow_dofs());
    }
    if (t >= loop.next_profile - 1e-12)
    {
      record(t);
      loop.next_profile += s.profile_interval;
    }
    if (s.vtu_interval > 0 && t >= loop.next_vtu - 1e-12)
    {
      write_fields(t);
      loop.next_vtu += s.vtu_interval;
    }
    if (io.progress)
      io.progress(t, s.end_time);
    if (run.steps % 50 == 0)
    {
      std::ostringstream m;
      m << "mu_i_2d: step " << run.steps << " t " << t << " s dt " << dt << " s, max speed "
        << info.max_speed << " m/s, " << solver.n_cells() << " cells";
      log(m.str());
    }
    if (t > 3 * t_fall && loop.peak_speed > 10 * s.rest_speed && info.max_speed < s.rest_speed)
    {
      run.reached_rest = true;
      break;
    }
    if (checkpoints && t < s.end_time - 1e-12)
      poll_checkpoint();
  }
  if (run.history.back().time < t)
    record(t);
  run.final_profiles.emplace_back(s.surface_profile, run.history.back());
  for (const auto& [name, m] : methods)
    if (m != method)
      run.final_profiles.emplace_back(name, solver.surface_profile(n_columns, t, m));
  if (loop.vtu_index == 0 || run.vtu_files.back().first < t)
    write_fields(t);
  // Sum the ranks' tallies (deal.II MPI sums; every rank gets the same numbers).
  run.range = reduce_tally(local_range, comm);
  if (checkpoints)
  {
    // A finished run needs no checkpoint (as the DEM runs).
    MPI_Barrier(comm);
    if (root)
      for (const std::string& d : {ck.directory, ck.directory + ".old", ck.directory + ".tmp"})
        std::filesystem::remove_all(d);
  }
  run.final_time = t;
  run.final_cells = solver.n_cells();
  run.time_assemble = loop.time_assemble + solver.timings().assemble;
  run.time_solve = loop.time_solve + solver.timings().solve;
  run.time_phase = loop.time_phase + solver.timings().phase;
  run.time_adapt = loop.time_adapt + solver.timings().adapt;
  run.flow_solves = loop.flow_solves + solver.solver_stats().solves;
  run.flow_iterations = loop.flow_iterations + solver.solver_stats().iterations;
  run.flow_max_iterations = std::max(loop.flow_max_iterations, solver.solver_stats().max_iterations);
  run.nonlinear_iterations = loop.nonlinear_iterations + solver.solver_stats().nonlinear_iterations;
  run.nonlinear_max_iterations = std::max<unsigned long>(
      loop.nonlinear_max_iterations, solver.solver_stats().max_nonlinear_iterations);
  run.wall_seconds = loop.wall_before +
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.wall_seconds = dealii::Utilities::MPI::max(run.wall_seconds, comm);
  return run;
}

rheology::RangeReport range_report(const CollapseRun& run, const Settings& s,
                                   const rheology::RangeSettings& policy)
{
  rheology::RangeReport r;
  r.tally = run.range;
  r.settings = policy;
  std::ostringstream w;
  w << "granular volume c dA dt at quadrature points with |gamma_dot| > mu_i_2d/flowing_shear_rate = "
    << s.flowing_shear_rate << " 1/s, state at the start of each step; local I_c, I_v";
  r.weighting = w.str();
  r.measure_unit = "m^2 s";
  return r;
}

namespace
{
/// The process's MPI state when the solver initialised it: kept until static destruction at exit.
struct ProcessMpi
{
  int argc = 1;
  char name[8] = "viscol";
  char* argv_storage[2] = {name, nullptr};
  char** argv = argv_storage;
  std::unique_ptr<dealii::Utilities::MPI::MPI_InitFinalize> init;
};
}  // namespace

MpiSession::MpiSession()
{
  static ProcessMpi process;
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised)
    process.init =
        std::make_unique<dealii::Utilities::MPI::MPI_InitFinalize>(process.argc, process.argv, 1);
}

unsigned int MpiSession::rank() const { return dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD); }
unsigned int MpiSession::size() const { return dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD); }

}  // namespace viscol::mu_i_2d
