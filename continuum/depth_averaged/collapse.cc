#include "continuum/depth_averaged/collapse.h"

#include "continuum/depth_averaged/checkpoint.h"
#include "coupling/common/interrupt.h"
#include "coupling/common/progress.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace viscol::depth_averaged
{
namespace
{
constexpr double pi = 3.141592653589793238462643383279502884;
/// Steps between two samples of the calibrated-range monitor (each weighs stride x dt): the CFL
/// step changes by well under 1 % over 8 steps, and the monitor costs < 2 % of a run.
constexpr long range_stride = 8;

Friction friction_from(const std::string& s)
{
  if (s == "coulomb")
    return Friction::coulomb;
  if (s == "mu_i")
    return Friction::mu_i;
  if (s == "none")
    return Friction::none;
  return Friction::full;
}

std::string friction_name(Friction f)
{
  switch (f)
  {
    case Friction::full:
      return "full";
    case Friction::mu_i:
      return "mu_i";
    case Friction::coulomb:
      return "coulomb";
    case Friction::none:
      return "none";
  }
  return "unknown";
}

std::string vtu_name(int counter)
{
  std::ostringstream s;
  s << "depth_averaged_" << std::setw(4) << std::setfill('0') << counter << ".vtu";
  return s.str();
}
}  // namespace

void DepthAveragedSettings::declare(Parameters& prm, const std::string& s)
{
  prm.declare(s + "/n_cells", "400", Pattern::integer(2, 1000000), "-",
              "Cells of the initial uniform mesh over the channel (default: 80 per H0 of the default "
              "column, the coarsest mesh of the convergence study within 1 % / 2 % of the runout at "
              "h = 1e-2 / 1e-3 H0 and 2 % of the stopping time, docs/depth_averaged.md)");
  prm.declare(s + "/mesh_file", "", Pattern::text(), "",
              "A 1-D channel mesh read with deal.II GridIn (e.g. meshes/channel_1d.msh); empty: uniform");
  prm.declare(s + "/reconstruction", "muscl", Pattern::choice({"muscl", "first_order"}), "",
              "Piecewise-linear (minmod) or piecewise-constant reconstruction of h and u");
  prm.declare(s + "/limiter", "mc", Pattern::choice({"minmod", "mc"}), "",
              "Slope limiter of the muscl reconstruction of h and u: monotonised central or minmod");
  prm.declare(s + "/one_sided_front", "true", Pattern::boolean(), "",
              "Velocity slope of a wet cell next to a dry one from its wet side only (muscl)");
  prm.declare(s + "/cfl", "0.45", Pattern::real(0.01, 0.5), "-",
              "Courant number of each SSP-RK2 stage (0.5: positivity limit of the MUSCL-HLL stage)");
  prm.declare(s + "/max_time_step", "1", Pattern::real(1e-9, 1e3), "s",
              "Upper bound on the time step; the CFL step is taken when it is smaller");
  prm.declare(s + "/dry_depth", "1e-10", Pattern::real(1e-16, 1e-3), "m",
              "Depth below which a cell carries no momentum (wet/dry tolerance)");
  prm.declare(s + "/friction", "full", Pattern::choice({"full", "mu_i", "coulomb", "none"}), "",
              "Basal friction: mu(I_c, I_v) of the law, its inertial part mu(I_c), its static value, none");
  prm.declare(s + "/earth_pressure", "1", Pattern::real(0.01, 100), "-",
              "Earth-pressure coefficient k in the depth-averaged pressure k g cos(theta) h^2 / 2");
  prm.declare(s + "/gravity", "9.81", Pattern::real(1e-3, 1e3), "m/s^2", "Gravitational acceleration");
  prm.declare(s + "/right_boundary", "wall", Pattern::choice({"wall", "outflow"}), "",
              "Channel end at x = column/channel_length: reflective wall or free outflow");
  prm.declare(s + "/end_time", "5", Pattern::real(1e-6, 1e6), "s", "Cap on the simulated time");
  prm.declare(s + "/stop_velocity", "1e-3", Pattern::real(0, 100), "m/s",
              "The flow has stopped when max |u| over wet cells stays below this ...");
  prm.declare(s + "/stop_duration", "0.1", Pattern::real(0, 1e3), "s", "... for this long");
  prm.declare(s + "/output_interval", "0.01", Pattern::real(1e-6, 1e3), "s",
              "Interval of the h(x) profiles that give the front x_f(t)");
  prm.declare(s + "/vtu", "true", Pattern::boolean(), "", "Write VTU/PVD fields (h, u, q, mu_eff, I_c, I_v)");
  prm.declare(s + "/vtu_interval", "0.05", Pattern::real(1e-6, 1e3), "s", "Interval of the VTU files");
  prm.declare(s + "/adaptive", "false", Pattern::boolean(), "",
              "Refine near fronts and steep gradients, coarsen elsewhere (measured slower in 1-D)");
  prm.declare(s + "/max_refinement", "2", Pattern::integer(0, 12), "-",
              "Refinement levels above the initial mesh (adaptive)");
  prm.declare(s + "/adapt_interval", "5", Pattern::integer(1, 100000), "steps",
              "Steps between mesh adaptations (adaptive)");
  prm.declare(s + "/benchmark", "false", Pattern::boolean(), "",
              "Also run the resolution benchmark (run time against runout/profile error): benchmark.csv");
  prm.add_check([s](const Parameters& p) {
    const DepthAveragedSettings d = parse(p, s);
    d.scheme.validate();
    if (d.vtu_interval < d.output_interval)
      throw InputError(s + "/vtu_interval: must be at least " + s + "/output_interval");
    if (p.has("column/length") && d.mesh_file.empty())
    {
      const double dx = p.get_double("column/channel_length") / d.n_cells;
      if (p.get_double("column/length") < 2 * dx)
        throw InputError(s + "/n_cells: the column (column/length) spans fewer than 2 cells");
    }
  });
}

DepthAveragedSettings DepthAveragedSettings::parse(const Parameters& prm, const std::string& s)
{
  DepthAveragedSettings d;
  d.n_cells = static_cast<int>(prm.get_integer(s + "/n_cells"));
  d.mesh_file = prm.get(s + "/mesh_file");
  d.scheme.reconstruction =
      prm.get(s + "/reconstruction") == "muscl" ? Reconstruction::muscl : Reconstruction::first_order;
  d.scheme.limiter = prm.get(s + "/limiter") == "mc" ? Limiter::mc : Limiter::minmod;
  d.scheme.one_sided_front = prm.get_bool(s + "/one_sided_front");
  d.scheme.cfl = prm.get_double(s + "/cfl");
  d.scheme.max_dt = prm.get_double(s + "/max_time_step");
  d.scheme.dry_depth = prm.get_double(s + "/dry_depth");
  d.scheme.adaptive = prm.get_bool(s + "/adaptive");
  d.scheme.max_refinement = static_cast<int>(prm.get_integer(s + "/max_refinement"));
  d.scheme.adapt_interval = static_cast<int>(prm.get_integer(s + "/adapt_interval"));
  d.friction = friction_from(prm.get(s + "/friction"));
  d.earth_pressure = prm.get_double(s + "/earth_pressure");
  d.gravity = prm.get_double(s + "/gravity");
  d.right = prm.get(s + "/right_boundary") == "outflow" ? Boundary::outflow : Boundary::wall;
  d.end_time = prm.get_double(s + "/end_time");
  d.stop_velocity = prm.get_double(s + "/stop_velocity");
  d.stop_duration = prm.get_double(s + "/stop_duration");
  d.output_interval = prm.get_double(s + "/output_interval");
  d.vtu = prm.get_bool(s + "/vtu");
  d.vtu_interval = prm.get_double(s + "/vtu_interval");
  d.benchmark = prm.get_bool(s + "/benchmark");
  return d;
}

ShallowProblem collapse_problem(const DepthAveragedSettings& s, const ColumnGeometry& column,
                                const Material& material, const rheology::RheologyLaw& law)
{
  ShallowProblem p;
  p.x_min = 0;
  p.x_max = column.channel_length;
  p.n_cells = s.n_cells;
  p.mesh_file = s.mesh_file;
  p.gravity = s.gravity;
  p.slope_rad = column.slope_deg * pi / 180;
  p.earth_pressure = s.earth_pressure;
  p.left = Boundary::wall;  // the back wall of the column
  p.right = s.right;
  p.friction.mode = s.friction;
  p.friction.law = law;
  p.friction.d = material.d_mean();
  p.friction.rho_p = material.rho_p;
  p.friction.eta_f = material.eta_f;
  const double L0 = column.length, H0 = column.height;
  // Exact cell averages of the step h = H0 on [0, L0].
  p.initial_depth = [L0, H0](double a, double b) {
    return H0 * std::max(0.0, std::min(b, L0) - std::max(a, 0.0)) / (b - a);
  };
  return p;
}

CollapseRun run_collapse(const DepthAveragedSettings& s, const ColumnGeometry& column,
                         const Material& material, const rheology::RheologyLaw& law,
                         const MetricsSettings& metrics, RunOutput* out,
                         const CheckpointControl& checkpoint)
{
  const auto start = std::chrono::steady_clock::now();
  Solver solver(collapse_problem(s, column, material, law), s.scheme);
  if (!s.mesh_file.empty() && !(solver.x().front() - 0.5 * solver.dx().front() <= 0 &&
                                solver.x().back() + 0.5 * solver.dx().back() > column.length))
    throw InputError("depth_averaged/mesh_file: the mesh must span [0, x] with x > column/length");
  CollapseRun run;
  run.range = rheology::RangeTally(law.validity());
  const bool monitor = s.friction == Friction::full || s.friction == Friction::mu_i;
  const bool write_vtu = out && s.vtu;
  const bool checkpoints = !checkpoint.path.empty();
  if (checkpoints)
    install_interrupt_handlers();
  LoopState loop;
  auto vtu_now = [&] {
    const std::string name = vtu_name(static_cast<int>(loop.vtu_records.size()));
    out->write(name, solver.vtu());
    loop.vtu_records.emplace_back(solver.time(), name);
  };
  if (checkpoints && checkpoint.restart)
  {
    // The same problem (the fingerprint), its state from the file; the VTU files written
    // before the checkpoint are on disk already (later ones are rewritten, the same bytes).
    Solver::State state;
    read_checkpoint(checkpoint, state, run, loop);
    if (!solver.restore(state))
      throw InputError("checkpoint/restart: " + checkpoint.path +
                       " is not a usable checkpoint (its cells or arrays do not fit this mesh)");
    if (out)
    {
      std::ostringstream o;
      o << std::setprecision(6) << "restart from " << checkpoint.path << " at step "
        << solver.n_steps() << ", t = " << solver.time() << " s";
      out->log(o.str());
    }
  }
  else
  {
    loop.m0 = solver.mass();
    loop.next_profile = s.output_interval;
    loop.next_vtu = s.vtu_interval;
    run.history.push_back(solver.profile());
    if (write_vtu)
      vtu_now();
  }
  const double m0 = loop.m0;
  double& next_profile = loop.next_profile;
  double& next_vtu = loop.next_vtu;
  double& slow_since = loop.slow_since;
  const auto seconds_since = [](std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  auto last_checkpoint = start;
  Progress progress("depth-averaged collapse");
  while (solver.time() < s.end_time)
  {
    const double dt = solver.step(std::min(s.end_time, next_profile));
    // The range monitor samples every range_stride-th step with the measure of the steps since
    // the previous sample (stride x dt): the time integral of the flowing measure, off the hot path.
    if (monitor && solver.n_steps() % range_stride == 0)
    {
      const auto m0_time = std::chrono::steady_clock::now();
      solver.tally_range(run.range, range_stride * dt, s.stop_velocity);
      run.range_wall_time += seconds_since(m0_time);
    }
    const double t = solver.time();
    if (t >= next_profile)
    {
      run.history.push_back(solver.profile());
      next_profile += s.output_interval;
      progress.update(t / s.end_time, t, static_cast<double>(solver.n_steps()));
    }
    if (write_vtu && t >= next_vtu)
    {
      vtu_now();
      next_vtu += s.vtu_interval;
    }
    // Stopped: max |u| below stop_velocity over wet cells for stop_duration.
    if (solver.max_velocity(s.scheme.dry_depth) < s.stop_velocity)
    {
      if (slow_since < 0)
        slow_since = t;
      if (t - slow_since >= s.stop_duration)
      {
        run.stopped = true;
        break;
      }
    }
    else
      slow_since = -1;
    // Between two steps the loop's state is consistent: poll the clock, the signal flag and
    // the stop step (a clock read per step; a step costs 10-100 us at the default sizes).
    const int sig = interrupt_signal();
    if (!checkpoints)
    {
      if (sig)  // a run without checkpoints (the resolution benchmark's): stop at once
        throw Interrupted("interrupted by " + signal_name(sig) + " at step " +
                              std::to_string(solver.n_steps()) +
                              " of a run without checkpoints (e.g. the resolution benchmark's);"
                              " rerun the same command",
                          sig);
      continue;
    }
    const bool stop = checkpoint.stop_at_step >= 0 && solver.n_steps() >= checkpoint.stop_at_step;
    const bool due =
        checkpoint.interval > 0 && seconds_since(last_checkpoint) >= checkpoint.interval;
    if (!sig && !stop && !due)
      continue;
    const auto t0 = std::chrono::steady_clock::now();
    LoopState saved = loop;
    saved.wall_before = loop.wall_before + seconds_since(start);
    const std::uintmax_t bytes = write_checkpoint(checkpoint, solver.state(), run, saved);
    last_checkpoint = std::chrono::steady_clock::now();
    if (out)
    {
      std::ostringstream o;
      o << std::setprecision(3) << "checkpoint: " << checkpoint.path << " at step "
        << solver.n_steps() << " (" << bytes / 1e6 << " MB, " << seconds_since(t0) << " s)";
      out->log(o.str());
    }
    if (sig || stop)
    {
      const std::string why =
          sig ? "interrupted by " + signal_name(sig) : "stopped at checkpoint/stop_at_step";
      throw Interrupted(why + " at step " + std::to_string(solver.n_steps()) +
                            ": checkpoint written to " + checkpoint.path + "; " + checkpoint.hint,
                        sig ? sig : 15);
    }
  }
  progress.finish();
  if (run.history.back().time < solver.time())
    run.history.push_back(solver.profile());
  if (write_vtu)
  {
    if (loop.vtu_records.back().first < solver.time())
      vtu_now();
    out->write("depth_averaged.pvd", Mesh1D::pvd(loop.vtu_records));
  }
  run.n_cells = solver.n_cells();
  run.n_steps = solver.n_steps();
  run.retries = solver.n_retries();
  run.stop_time = solver.time();
  run.mass_error = std::abs(solver.mass() + solver.mass_out() - m0) / m0;
  run.metrics = measure_collapse(column, run.history, metrics);
  const double last_dx = solver.dx().back();
  run.reached_channel_end = run.metrics.runout >= column.channel_length - 2 * last_dx;
  run.wall_time = loop.wall_before + seconds_since(start);
  if (out)
  {
    std::ostringstream log;
    log << "depth-averaged collapse: " << (run.stopped ? "stopped" : "end-time cap") << " at t = "
        << run.stop_time << " s after " << run.n_steps << " steps on " << run.n_cells
        << " cells; runout " << run.metrics.runout << " m, repose " << run.metrics.repose_angle_deg
        << " deg, mass error " << run.mass_error << ", wall " << run.wall_time << " s";
    out->log(log.str());
    if (run.reached_channel_end)
      out->log("warning: the deposit reaches the channel end; lengthen column/channel_length");
  }
  return run;
}

rheology::RangeReport range_report(const CollapseRun& run, const DepthAveragedSettings& s,
                                   const rheology::RangeSettings& policy)
{
  rheology::RangeReport r;
  r.tally = run.range;
  r.settings = policy;
  std::ostringstream w;
  w << "h dx dt of cells with |u| > depth_averaged/stop_velocity = " << s.stop_velocity
    << " m/s; basal I_c, I_v of the Bagnold closure";
  r.weighting = w.str();
  r.measure_unit = "m^2 s";
  if (s.friction == Friction::coulomb || s.friction == Friction::none)
    r.not_checked = "depth_averaged/friction = " + friction_name(s.friction) + " uses no I_c, I_v";
  return r;
}

nlohmann::ordered_json CollapseRun::to_json(const DepthAveragedSettings& s,
                                            const rheology::RheologyLaw& law) const
{
  nlohmann::ordered_json j;
  j["model"] = "depth-averaged";
  j["metrics"] = metrics.to_json();
  j["solver"] = {{"n_cells", n_cells},
                 {"n_steps", n_steps},
                 {"end_time_s", stop_time},
                 {"stopped", stopped},
                 {"stop_criterion", {{"max_velocity_m_per_s", s.stop_velocity}, {"duration_s", s.stop_duration}}},
                 {"mass_error", mass_error},
                 {"reached_channel_end", reached_channel_end},
                 {"friction", friction_name(s.friction)},
                 {"rheology", law.name()},
                 {"wall_time_s", wall_time},
                 {"range_monitor_wall_time_s", range_wall_time}};
  return j;
}

nlohmann::ordered_json benchmark_collapse(const DepthAveragedSettings& s, const ColumnGeometry& column,
                                          const Material& material, const rheology::RheologyLaw& law,
                                          const MetricsSettings& metrics, RunOutput& out,
                                          const std::vector<int>& resolutions)
{
  std::vector<CollapseRun> runs;
  for (const int n : resolutions)
  {
    DepthAveragedSettings b = s;
    b.n_cells = n;
    b.mesh_file.clear();
    b.scheme.adaptive = false;
    b.vtu = false;
    runs.push_back(run_collapse(b, column, material, law, metrics, nullptr));
  }
  const CollapseRun& ref = runs.back();
  const SurfaceProfile& rp = ref.metrics.final_profile;
  const double ref_volume = profile_volume(rp);
  // Profile error: L1 distance of the final deposit (linear interpolation of the reference at
  // the coarse centres, integrated with the coarse widths) relative to the deposit volume.
  auto profile_error = [&](const SurfaceProfile& p) {
    double e = 0;
    const double dx = column.channel_length / p.x.size();
    for (std::size_t i = 0; i < p.x.size(); ++i)
    {
      const auto it = std::lower_bound(rp.x.begin(), rp.x.end(), p.x[i]);
      const std::size_t k = std::clamp<std::size_t>(it - rp.x.begin(), 1, rp.x.size() - 1);
      const double w = (p.x[i] - rp.x[k - 1]) / (rp.x[k] - rp.x[k - 1]);
      e += std::abs(p.h[i] - ((1 - w) * rp.h[k - 1] + w * rp.h[k])) * dx;
    }
    return e / ref_volume;
  };
  nlohmann::ordered_json table = nlohmann::ordered_json::array();
  std::ostringstream csv;
  csv << std::setprecision(8)
      << "n_cells,dx_m,wall_time_s,n_steps,end_time_s,runout_m,runout_error,profile_error,"
         "repose_angle_deg,final_height_m,mass_error\n";
  // The cheapest resolution whose runout, and that of every finer one, is within 1 % of the
  // reference (the finest).
  std::vector<double> runout_errors;
  for (const CollapseRun& r : runs)
    runout_errors.push_back(std::abs(r.metrics.runout - ref.metrics.runout) / ref.metrics.runout);
  int cheapest = -1;
  for (std::size_t i = runs.size() - 1; i-- > 0;)
  {
    if (runout_errors[i] > 0.01)
      break;
    cheapest = resolutions[i];
  }
  for (std::size_t i = 0; i < runs.size(); ++i)
  {
    const CollapseRun& r = runs[i];
    const double runout_error = runout_errors[i];
    const double perr = profile_error(r.metrics.final_profile);
    const double dx = column.channel_length / resolutions[i];
    csv << resolutions[i] << "," << dx << "," << r.wall_time << "," << r.n_steps << "," << r.stop_time
        << "," << r.metrics.runout << "," << runout_error << "," << perr << ","
        << r.metrics.repose_angle_deg << "," << r.metrics.final_height << "," << r.mass_error << "\n";
    table.push_back({{"n_cells", resolutions[i]},
                     {"dx_m", dx},
                     {"wall_time_s", r.wall_time},
                     {"n_steps", r.n_steps},
                     {"runout_m", r.metrics.runout},
                     {"runout_error", runout_error},
                     {"profile_error", perr},
                     {"repose_angle_deg", r.metrics.repose_angle_deg},
                     {"final_height_m", r.metrics.final_height},
                     {"mass_error", r.mass_error}});
  }
  out.write("benchmark.csv", csv.str());
  nlohmann::ordered_json j;
  j["reference_n_cells"] = resolutions.back();
  j["cheapest_within_1_percent_runout"] = cheapest;
  j["table"] = table;
  out.write("benchmark.json", j.dump(2) + "\n");
  return j;
}

}  // namespace viscol::depth_averaged
