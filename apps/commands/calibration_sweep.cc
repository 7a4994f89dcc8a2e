#include "apps/commands/calibration_sweep.h"

#include "coupling/common/interrupt.h"
#include "coupling/common/material.h"
#include "dem/io/checkpoint.h"
#include "dem/scenes/shear_cell.h"

#include <mpi.h>
#include <omp.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

namespace viscol::app
{
using Json = nlohmann::ordered_json;

void declare_calibration_sweep(Parameters& prm)
{
  prm.declare("sweep/mode", "targets", Pattern::choice({"targets", "grid"}), "",
              "targets: one shear cell per I_c:I_v pair of sweep/targets at shear_cell/sigma; "
              "grid: one per (sigma, U_w, eta_f) of the sweep/grid_* lists");
  prm.declare("sweep/targets",
              "0.01:0.02, 0.01:0.05, 0.02:0, 0.06:0, 0.2:0, 0.5:0, 0.06:0.01, 0.1:0.02, 0.2:0.03, "
              "0.1:0.05, 0.2:0.1",
              Pattern::text(),
              "-",
              "Comma-separated I_c:I_v targets (dry, visco-collisional and viscous regimes of the "
              "collapse). Run in this order: the slow viscous cells (St = "
              "I_c^2/I_v ~ 0.001-0.005, exact lubrication by dem/lubrication_integration = auto) "
              "come first so that they start at once");
  prm.declare("sweep/grid_sigma", "100", Pattern::text(), "Pa",
              "Grid mode: comma-separated normal stresses");
  prm.declare("sweep/grid_wall_velocity", "0.05, 0.2", Pattern::text(), "m/s",
              "Grid mode: comma-separated wall velocities U_w");
  prm.declare("sweep/grid_eta_f", "0, 0.01", Pattern::text(), "Pa s",
              "Grid mode: comma-separated fluid viscosities");
  prm.declare("sweep/parallel_points", "0", Pattern::integer(0, 4096), "-",
              "Points run at once on this process (0: --threads); each gets --threads / this "
              "OpenMP threads");
  prm.declare("sweep/require_steady", "true", Pattern::boolean(), "",
              "Fit only points whose steady state was detected (the others stay in the table)");
  prm.declare("sweep/max_normal_stress_error", "0.1", Pattern::real(0, 1e9), "-",
              "Fit only points whose walls' mean normal stress is within this fraction of the "
              "imposed sigma, |sigma_wall / sigma - 1| (a cell not in homogeneous steady shear, "
              "e.g. a granular gas, misses it; the others stay in the table); a large value "
              "fits every point");
  prm.declare("sweep/resume", "true", Pattern::boolean(), "",
              "Keep finished points found in OUTPUT/points/ that have the same settings");
  // Each point's cell checkpoints into OUTPUT/points/<label>/checkpoint.h5.
  dem::CheckpointSettings::declare(prm);
  // The cells of a calibration: small and soft, so that the default sweep fits in minutes.
  dem::ShearCellSettings::declare(prm);
  prm.set_default("shear_cell/n_particles", "800");
  prm.set_default("shear_cell/lateral_size", "9");
  prm.set_default("shear_cell/stiffness_number", "1e3");
  prm.set_default("shear_cell/min_stiffness_number", "1e3");
  prm.set_default("shear_cell/strain_budget", "12");
  prm.set_default("shear_cell/min_steady_strain", "2");
  prm.set_default("shear_cell/tolerance_mu", "0.015");
  prm.set_default("shear_cell/tolerance_phi", "0.003");
  prm.set_default("shear_cell/check_strain", "0.5");
  // The start-up ramp by rule (0.6 I_c^1.5 h/d strains): cells from I_c ~0.3, dry or wet, start
  // from rest, where a dense start at the full wall speed dilates faster than sigma holds the bed
  // and blows up (docs/calibration.md); at small I_c it is short (0.005 strains at I_c 0.01, h 9 d).
  prm.set_default("shear_cell/ramp_coefficient", "0.6");
}

namespace
{
std::vector<double> number_list(const Parameters& prm, const std::string& path, double lo, double hi)
{
  std::vector<double> v;
  std::stringstream ss(prm.get(path));
  std::string cell;
  while (std::getline(ss, cell, ','))
  {
    const auto b = cell.find_first_not_of(" \t");
    if (b == std::string::npos)
      continue;
    char* end = nullptr;
    const double x = std::strtod(cell.c_str() + b, &end);
    if (end == cell.c_str() + b || cell.find_first_not_of(" \t", end - cell.c_str()) != std::string::npos ||
        !std::isfinite(x) || x < lo || x > hi)
      throw InputError(path + ": '" + printable(cell) + "' is not a number in [" + std::to_string(lo) +
                       ", " + std::to_string(hi) + "]; allowed: comma-separated numbers [" +
                       prm.unit(path) + "]");
    v.push_back(x);
  }
  if (v.empty())
    throw InputError(path + ": empty; allowed: comma-separated numbers [" + prm.unit(path) + "]");
  return v;
}

std::string short_number(double x)
{
  std::ostringstream o;
  o << std::setprecision(4) << x;
  return o.str();
}

struct SweepPoint
{
  std::string label, key;
  dem::ShearCellSettings cell;
  Material material;
};

/// The points of the sweep, each with a label (its folder) and a key: every setting that
/// changes its result and the shear cell's measurement version, so that a resumed sweep never
/// keeps a point run with other settings or measured by other rules.
std::vector<SweepPoint> sweep_points(const Parameters& prm, const std::string& extra_targets = "")
{
  const Material material = Material::parse(prm);
  const dem::ShearCellSettings base = dem::ShearCellSettings::parse(prm);
  std::string common = std::string("measurement=") + dem::shear_cell_measurement_version + ";";
  // Keys added later, at the value that runs the cell as before they existed: left out of the
  // key there, so that the points a sweep finished before keep their keys.
  const auto as_before = [&](const std::string& path) {
    return (path == "shear_cell/ramp_strain" || path == "shear_cell/ramp_coefficient") &&
           prm.get_double(path) == 0;
  };
  for (const auto& path : prm.paths())
    if ((path.rfind("material/", 0) == 0 || path.rfind("dem/", 0) == 0 ||
         (path.rfind("shear_cell/", 0) == 0 && path != "shear_cell/max_wall_time" &&
          path != "shear_cell/vtk_every_strain")) &&
        !as_before(path) && !is_run_time_only(path))
      common += path + "=" + prm.get(path) + ";";
  std::vector<SweepPoint> points;
  if (prm.get("sweep/mode") == "targets")
  {
    std::stringstream ss(prm.get("sweep/targets") + (extra_targets.empty() ? "" : "," + extra_targets));
    std::string cell;
    while (std::getline(ss, cell, ','))
    {
      const auto b = cell.find_first_not_of(" \t");
      if (b == std::string::npos)
        continue;
      const auto colon = cell.find(':');
      const auto bad = [&] {
        throw InputError("sweep/targets: '" + printable(cell) +
                         "' is not I_c:I_v; allowed: comma-separated pairs like 0.05:0.001 with "
                         "I_c in [1e-5, 5] and I_v in [0, 100]");
      };
      if (colon == std::string::npos)
        bad();
      char* e1 = nullptr;
      char* e2 = nullptr;
      const double Ic = std::strtod(cell.c_str() + b, &e1);
      const double Iv = std::strtod(cell.c_str() + colon + 1, &e2);
      if (e1 != cell.c_str() + colon || e2 == cell.c_str() + colon + 1 ||
          cell.find_first_not_of(" \t", e2 - cell.c_str()) != std::string::npos ||
          !(Ic >= 1e-5 && Ic <= 5) || !(Iv >= 0 && Iv <= 100))
        bad();
      SweepPoint p{"Ic_" + short_number(Ic) + "_Iv_" + short_number(Iv), "", base, material};
      p.cell.control = dem::ShearCellSettings::Control::dimensionless;
      p.cell.inertial_number = Ic;
      p.cell.viscous_number = Iv;
      points.push_back(p);
    }
    if (points.empty())
      throw InputError("sweep/targets: empty; allowed: comma-separated pairs like 0.05:0.001");
  }
  else
  {
    for (double sigma : number_list(prm, "sweep/grid_sigma", 1, 1e7))
      for (double U : number_list(prm, "sweep/grid_wall_velocity", 1e-9, 100))
        for (double eta : number_list(prm, "sweep/grid_eta_f", 0, 1e4))
        {
          SweepPoint p{"sigma_" + short_number(sigma) + "_Uw_" + short_number(U) + "_eta_" +
                           short_number(eta),
                       "", base, material};
          p.cell.control = dem::ShearCellSettings::Control::dimensional;
          p.cell.sigma = sigma;
          p.cell.wall_velocity = U;
          p.material.eta_f = eta;
          points.push_back(p);
        }
  }
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    for (std::size_t j = 0; j < i; ++j)
      if (points[j].label == points[i].label)
        throw InputError("sweep/" + std::string(prm.get("sweep/mode") == "targets" ? "targets" : "grid_*") +
                         ": point " + points[i].label + " is listed twice; allowed: distinct points");
    points[i].key = common + "point=" + points[i].label;
    points[i].cell.validate();
    points[i].cell.validate_box(points[i].material,
                                points[i].cell.control == dem::ShearCellSettings::Control::dimensionless
                                    ? points[i].cell.viscous_number > 0
                                    : points[i].material.eta_f > 0);
  }
  return points;
}

/// The result file of a finished point, if it exists and was run with the same key.
bool read_finished(const std::string& file, const std::string& key, Json& result)
{
  std::ifstream in(file);
  if (!in)
    return false;
  try
  {
    Json j = Json::parse(in);
    // Keys written while run-time-only settings were part of them match without those entries.
    std::string stored = j.value("key", "");
    for (const std::string& path : run_time_only_parameters())
      for (std::size_t at; (at = stored.find(path + "=")) != std::string::npos;)
      {
        const std::size_t end = stored.find(';', at);
        stored.erase(at, end == std::string::npos ? std::string::npos : end - at + 1);
      }
    if (stored != key || !j.contains("result"))
      return false;
    result = j["result"];
    return true;
  }
  catch (const std::exception&)
  {
    return false;  // a damaged record is run again
  }
}

/// MPI only when launched by mpirun (or already initialised): a plain `viscol calibrate` never
/// touches MPI. Finalises only what it initialised.
struct SweepMpi
{
  bool active = false, owns = false;
  int rank = 0, size = 1;
  SweepMpi()
  {
    int initialised = 0;
    MPI_Initialized(&initialised);
    const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") ||
                          std::getenv("PMIX_RANK");
    if (!initialised && launched)
    {
      int provided = 0;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
      owns = true;
      initialised = 1;
    }
    if (initialised)
    {
      int finalized = 0;
      MPI_Finalized(&finalized);
      active = !finalized;
    }
    if (active)
    {
      MPI_Comm_rank(MPI_COMM_WORLD, &rank);
      MPI_Comm_size(MPI_COMM_WORLD, &size);
    }
  }
  ~SweepMpi()
  {
    if (owns)
      MPI_Finalize();
  }
  /// Rank 0's string to everyone.
  std::string broadcast(std::string s) const
  {
    if (size == 1)
      return s;
    long n = static_cast<long>(s.size());
    MPI_Bcast(&n, 1, MPI_LONG, 0, MPI_COMM_WORLD);
    s.resize(n);
    MPI_Bcast(s.data(), static_cast<int>(n), MPI_CHAR, 0, MPI_COMM_WORLD);
    return s;
  }
  /// Every rank's string, on rank 0 (empty elsewhere).
  std::vector<std::string> gather(const std::string& s) const
  {
    if (size == 1)
      return {s};
    int n = static_cast<int>(s.size());
    std::vector<int> counts(size), displs(size);
    MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::string all;
    if (rank == 0)
    {
      int total = 0;
      for (int r = 0; r < size; ++r)
        displs[r] = total, total += counts[r];
      all.resize(total);
    }
    MPI_Gatherv(s.data(), n, MPI_CHAR, all.data(), counts.data(), displs.data(), MPI_CHAR, 0,
                MPI_COMM_WORLD);
    std::vector<std::string> out;
    if (rank == 0)
      for (int r = 0; r < size; ++r)
        out.push_back(all.substr(displs[r], counts[r]));
    return out;
  }
};

double value(const Json& m) { return m.is_number() ? m.get<double>() : calibration::missing; }
calibration::Measured measured(const Json& j, const char* name)
{
  if (!j.contains(name))
    return {};
  const Json& m = j[name];
  return {value(m.value("value", Json())), value(m.value("error", Json()))};
}
}  // namespace

void check_calibration_sweep(const Parameters& prm) { sweep_points(prm); }

std::vector<calibration::ShearPoint> sweep_target_points(const Parameters& prm,
                                                         const std::string& points_folder)
{
  std::vector<calibration::ShearPoint> v;
  if (prm.get("sweep/mode") != "targets")
    return v;
  for (const SweepPoint& p : sweep_points(prm))
  {
    const double Ic = p.cell.inertial_number, Iv = p.cell.viscous_number;
    Json result;
    if (!points_folder.empty() &&
        read_finished(points_folder + "/" + p.label + "/result.json", p.key, result) &&
        result.contains("measured"))
    {
      const calibration::Measured mIc = measured(result["measured"], "I_c"),
                                  mIv = measured(result["measured"], "I_v");
      if (mIc.has() && mIc.value > 0 && (Iv == 0 || (mIv.has() && mIv.value > 0)))
      {
        v.push_back({mIc.value, Iv == 0 ? 0.0 : mIv.value, Ic, Iv});
        continue;
      }
    }
    v.push_back({Ic, Iv});
  }
  return v;
}

calibration::CalibrationPoint point_from_shear_cell_json(const Json& r)
{
  calibration::CalibrationPoint p;
  const Json& c = r.at("controls");
  p.sigma = value(c.value("sigma", Json()));
  p.U_w = value(c.value("U_w", Json()));
  p.eta_f = value(c.value("eta_f", Json()));
  const Json& m = r.at("measured");
  p.I_c = measured(m, "I_c");
  p.I_v = measured(m, "I_v");
  p.mu_eff = measured(m, "mu_eff");
  p.phi_s = measured(m, "phi_s");
  p.St = measured(m, "St");
  p.G = measured(m, "G");
  p.A = measured(m, "A");
  p.tau_c = measured(m, "tau_c");
  p.tau_v = measured(m, "tau_v");
  p.Z_c = measured(m, "Z_c");
  p.phi_NR = measured(m, "phi_NR");
  p.T_g = measured(m, "T_g");
  p.tau = measured(m, "tau");
  p.sigma_wall = measured(m, "sigma_wall");
  p.shear_rate = measured(m, "shear_rate");
  const Json& run = r.at("run");
  p.steady = run.value("steady", false) ? 1 : 0;
  p.strain = value(run.value("total_strain", Json()));
  p.wall_time = value(run.value("wall_time", Json()));
  return p;
}

/// The result.json record of a finished point (written by the rank that ran it, and again by rank 0
/// where it lacks one): the point's key (controls and settings), label, provenance and result.
Json point_record(const SweepPoint& p, const Json& result)
{
  return Json{{"key", p.key}, {"label", p.label}, {"revision", git_revision()},
              {"created", utc_timestamp()}, {"result", result}};
}

namespace
{
/// The point indices of a "i j k " list.
std::vector<std::size_t> index_list(const std::string& text)
{
  std::vector<std::size_t> v;
  std::stringstream ss(text);
  for (std::size_t i; ss >> i;)
    v.push_back(i);
  return v;
}

/// Runs one point's shear cell into FOLDER/<label> (continuing from its checkpoint where one is
/// left; a point without one starts afresh), writes its result.json record, removes the
/// checkpoint, and returns the cell's result.
Json run_point(const SweepPoint& p, const std::string& folder, const std::string& command_line,
               const dem::CheckpointSettings& cks, const std::function<void(const std::string&)>& say)
{
  RunOutput out(folder + "/" + p.label, command_line);
  dem::ShearCellHooks hooks;
  hooks.output = &out;
  hooks.log = [&out](const std::string& line) { out.log(line); };
  dem::Checkpointer checkpoint(cks, out.path("checkpoint.h5"), p.key,
                               "continue with --set checkpoint/restart=true", false);
  checkpoint.log = hooks.log;
  hooks.checkpoint = &checkpoint;
  if (checkpoint.restarting())
    say("sweep: " + p.label + " continues from " + checkpoint.path());
  const dem::ShearCellResult r = dem::run_shear_cell(p.cell, p.material, hooks);
  const Json record = point_record(p, r.to_json());
  out.write("result.json", record.dump(1) + "\n");
  std::error_code ec;
  std::filesystem::remove(checkpoint.path(), ec);
  return record["result"];
}

/// "<wall> s): mu_eff ..., phi_s ..., I_c ..., I_v ..." of a finished point's result.
std::string done_summary(const Json& result)
{
  const Json& m = result["measured"];
  const Json& run = result["run"];
  const auto v = [&](const char* k, const char* f) { return m[k].value(f, 0.0); };
  std::ostringstream o;
  o << std::setprecision(4) << run.value("wall_time", 0.0) << " s): mu_eff " << v("mu_eff", "value")
    << " +- " << v("mu_eff", "error") << ", phi_s " << v("phi_s", "value") << " +- "
    << v("phi_s", "error") << ", I_c " << v("I_c", "value") << ", I_v " << v("I_v", "value")
    << (run.value("steady", false) ? "" : "  NOT STEADY (" + run.value("stop_reason", "") + ")");
  return o.str();
}

/// The summary's entry of a finished point.
Json point_entry(const std::string& label, bool kept, const Json& run, const std::string& folder)
{
  return Json{{"label", label},
              {"status", kept ? "kept" : "run"},
              {"steady", run.value("steady", false)},
              {"converged", run.value("converged", false)},
              {"stop_reason", run.value("stop_reason", "")},
              {"total_strain", run.value("total_strain", 0.0)},
              {"steps", run.value("steps", 0L)},
              {"wall_time_s", run.value("wall_time", 0.0)},
              {"folder", folder + "/" + label}};
}

/// One rank's results (JSON lines: index with result or failure), filed on rank 0: a result
/// lacking its result.json here is written, so that a resume on rank 0's disk keeps it.
void file_gathered(const std::string& chunk, const std::vector<SweepPoint>& points,
                   const std::string& folder, std::vector<Json>& results,
                   std::map<std::size_t, std::string>& failed)
{
  std::stringstream ss(chunk);
  for (std::string line; std::getline(ss, line);)
  {
    const Json j = Json::parse(line);
    const std::size_t i = j["index"].get<std::size_t>();
    if (j.contains("failure"))
    {
      failed[i] = j["failure"].get<std::string>();
      continue;
    }
    results[i] = j["result"];
    Json dummy;
    const std::string file = folder + "/" + points[i].label + "/result.json";
    if (!read_finished(file, points[i].key, dummy))
    {
      std::filesystem::create_directories(folder + "/" + points[i].label);
      write_file_atomically(file, point_record(points[i], results[i]).dump(1) + "\n");
    }
  }
}
}  // namespace

SweepOutcome run_calibration_sweep(RunContext& ctx, const std::string& extra_targets)
{
  const std::vector<SweepPoint> points = sweep_points(ctx.prm, extra_targets);
  SweepMpi mpi;
  const std::string folder = ctx.out.path("points");
  std::filesystem::create_directories(folder);
  const auto result_file = [&](std::size_t i) { return folder + "/" + points[i].label + "/result.json"; };

  // Rank 0 decides what is already done; everyone runs its share of the rest.
  std::vector<Json> results(points.size());
  std::vector<bool> kept(points.size(), false);
  std::string todo_list;
  if (mpi.rank == 0)
    for (std::size_t i = 0; i < points.size(); ++i)
    {
      if (ctx.prm.get_bool("sweep/resume") && read_finished(result_file(i), points[i].key, results[i]))
        kept[i] = true;
      else
        todo_list += std::to_string(i) + " ";
    }
  const std::vector<std::size_t> todo = index_list(mpi.broadcast(todo_list));
  std::vector<std::size_t> mine;  // round robin over the ranks
  for (std::size_t k = 0; k < todo.size(); ++k)
    if (static_cast<int>(k % mpi.size) == mpi.rank)
      mine.push_back(todo[k]);

  std::mutex io;
  const auto say = [&](const std::string& line) {
    std::lock_guard<std::mutex> lock(io);
    if (mpi.rank == 0 || mpi.size == 1)
      ctx.out.log(line);
    std::cout << (mpi.size > 1 ? "[rank " + std::to_string(mpi.rank) + "] " : "") << line << std::endl;
  };
  if (mpi.rank == 0)
  {
    say("sweep: " + std::to_string(points.size()) + " points (" +
        std::to_string(points.size() - todo.size()) + " kept from an earlier run, " +
        std::to_string(todo.size()) + " to run" +
        (mpi.size > 1 ? " over " + std::to_string(mpi.size) + " ranks" : std::string()) + ")");
    for (std::size_t i = 0; i < points.size(); ++i)
      if (kept[i])
        say("sweep: " + points[i].label + " kept (" + result_file(i) + ")");
  }

  long parallel = ctx.prm.get_integer("sweep/parallel_points");
  if (parallel == 0)
    parallel = std::max(1, ctx.threads);
  const std::size_t workers = std::max<std::size_t>(1, std::min<std::size_t>(parallel, mine.size()));
  const int threads_per_point = std::max(1, ctx.threads / static_cast<int>(workers));
  std::atomic<std::size_t> next{0}, finished{0};
  std::map<std::size_t, std::string> failed;  // point index -> why it failed
  const dem::CheckpointSettings cks = dem::CheckpointSettings::parse(ctx.prm);
  int interrupted = 0;  // signal that stopped points (their checkpoints are written)
  std::size_t n_interrupted = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const auto work = [&] {
    omp_set_num_threads(threads_per_point);
    for (std::size_t k; (k = next++) < mine.size();)
    {
      const std::size_t i = mine[k];
      const SweepPoint& p = points[i];
      try
      {
        results[i] = run_point(p, folder, ctx.out.command_line(), cks, say);
        std::ostringstream o;
        o << std::setprecision(4) << "sweep: " << p.label << " done (" << ++finished << "/"
          << mine.size() << (mpi.size > 1 ? " on this rank" : "") << ", "
          << done_summary(results[i]);
        say(o.str());
      }
      catch (const Interrupted& e)
      {
        std::lock_guard<std::mutex> lock(io);
        interrupted = e.signal();
        ++n_interrupted;
      }
      catch (const std::exception& e)
      {
        std::lock_guard<std::mutex> lock(io);
        failed[i] = e.what();
      }
    }
  };
  {
    std::vector<std::thread> pool;
    for (std::size_t w = 1; w < workers; ++w)
      pool.emplace_back(work);
    // The calling thread is a worker too: give its OpenMP thread count back afterwards (it
    // leaked into the demo's next stages, whose DEM collapse then ran on one thread).
    const int caller_threads = omp_get_max_threads();
    work();
    omp_set_num_threads(caller_threads);
    for (auto& t : pool)
      t.join();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (interrupted)
    throw Interrupted((interrupt_signal() ? "interrupted by " + signal_name(interrupt_signal())
                                          : std::string("stopped at checkpoint/stop_at_step")) +
                          ": " + std::to_string(n_interrupted) + " running point(s) checkpointed in " +
                          folder + "/*/checkpoint.h5, finished points are kept; continue with the "
                          "same command and --set checkpoint/restart=true",
                      interrupted);

  // Results of the other ranks to rank 0 (which also files them, so that a resume on rank 0's
  // disk keeps them even where the ranks do not share a file system).
  std::string mine_json;
  for (std::size_t i : mine)
    if (!results[i].is_null())
      mine_json += Json{{"index", i}, {"result", results[i]}}.dump() + "\n";
  for (const auto& [i, why] : failed)
    mine_json += Json{{"index", i}, {"failure", why}}.dump() + "\n";
  const std::vector<std::string> gathered = mpi.gather(mine_json);
  SweepOutcome outcome;
  outcome.root = mpi.rank == 0;
  if (!outcome.root)
    return outcome;
  for (const std::string& chunk : gathered)
    file_gathered(chunk, points, folder, results, failed);
  // A failed point (blow-up, bad controls) is reported and left out; the others are fitted.
  // It leaves no result.json, so a rerun into the same folder tries it again.
  if (failed.size() == points.size())
    throw std::runtime_error("sweep: every point failed; the first (" + points[failed.begin()->first].label +
                             "): " + failed.begin()->second);
  for (const auto& [i, why] : failed)
    say("sweep: " + points[i].label + " FAILED and is not fitted: " + why);
  Json list = Json::array();
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    if (failed.count(i))
    {
      list.push_back(Json{{"label", points[i].label}, {"status", "failed"}, {"steady", false},
                          {"message", failed[i]}, {"folder", folder + "/" + points[i].label}});
      continue;
    }
    outcome.labels.push_back(points[i].label);
    outcome.points.push_back(point_from_shear_cell_json(results[i]));
    list.push_back(point_entry(points[i].label, kept[i], results[i]["run"], folder));
  }
  outcome.summary = Json{{"points", list},
                         {"n_points", points.size()},
                         {"n_kept", points.size() - todo.size()},
                         {"n_run", todo.size()},
                         {"n_failed", failed.size()},
                         {"ranks", mpi.size},
                         {"parallel_points", workers},
                         {"threads_per_point", threads_per_point},
                         {"wall_time_s", wall}};
  return outcome;
}
}  // namespace viscol::app
