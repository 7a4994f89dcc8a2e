#include "continuum/mu_i_2d/checkpoint.h"

#include "continuum/mu_i_2d/two_phase_solver.h"
#include "coupling/common/parameters.h"

#include <deal.II/base/array_view.h>
#include <deal.II/base/mpi.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace viscol::mu_i_2d
{
namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace
{
constexpr const char* format_tag = "viscol.mu_i_2d.checkpoint/1";
}  // namespace

rheology::RangeTally reduce_tally(const rheology::RangeTally& local, MPI_Comm comm)
{
  namespace mpi = dealii::Utilities::MPI;
  rheology::RangeTally r = local;
  r.flowing = mpi::sum(local.flowing, comm);
  r.outside = mpi::sum(local.outside, comm);
  mpi::sum(local.by_bound, comm, r.by_bound);
  r.unconfined = mpi::sum(local.unconfined, comm);
  r.samples = static_cast<long>(mpi::sum(static_cast<double>(local.samples), comm));
  r.Ic_min = mpi::min(local.Ic_min, comm);
  r.Ic_max = mpi::max(local.Ic_max, comm);
  r.Iv_min = mpi::min(local.Iv_min, comm);
  r.Iv_max = mpi::max(local.Iv_max, comm);
  mpi::sum(local.Ic_hist, comm, r.Ic_hist);
  mpi::sum(local.Iv_hist, comm, r.Iv_hist);
  const std::size_t n_joint = local.joint.measure.size();
  mpi::sum(dealii::ArrayView<const double>(local.joint.measure.data(), n_joint), comm,
           dealii::ArrayView<double>(r.joint.measure.data(), n_joint));
  return r;
}

unsigned long write_checkpoint(const TwoPhaseSolver& solver, const CollapseRun& run,
                               const LoopState& loop, const CheckpointControl& control,
                               MPI_Comm comm)
{
  const bool root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
  const fs::path dir = control.directory, tmp = control.directory + ".tmp",
                 old = control.directory + ".old";
  if (root)
  {
    fs::remove_all(tmp);
    fs::create_directories(tmp);
  }
  MPI_Barrier(comm);
  solver.save((tmp / "mesh").string());
  unsigned long bytes = 0;
  if (root)
  {
    Json j;
    j["format"] = format_tag;
    j["fingerprint"] = control.fingerprint;
    j["ranks"] = run.ranks;
    j["time"] = loop.t;
    j["step"] = run.steps;
    j["next_profile"] = loop.next_profile;
    j["next_vtu"] = loop.next_vtu;
    j["peak_speed"] = loop.peak_speed;
    j["V0"] = loop.V0;
    j["vtu_index"] = loop.vtu_index;
    j["wall_seconds"] = loop.wall_before;  // the caller adds this run's share before writing
    j["timings"] = {loop.time_assemble, loop.time_solve, loop.time_phase, loop.time_adapt};
    j["flow_stats"] = {loop.flow_solves, loop.flow_iterations, loop.flow_max_iterations};
    j["nonlinear_stats"] = {loop.nonlinear_iterations, loop.nonlinear_max_iterations};
    j["max_cells"] = run.max_cells;
    j["max_flow_dofs"] = run.max_flow_dofs;
    j["max_phase_volume_error"] = run.max_phase_volume_error;
    j["phase_volume"] = run.phase_volume;
    Json history = Json::array();
    for (const auto& p : run.history)
      history.push_back({{"time", p.time}, {"x", p.x}, {"h", p.h}});
    j["history"] = history;
    Json vtu = Json::array();
    for (const auto& [t, name] : run.vtu_files)
      vtu.push_back({{"time", t}, {"file", name}});
    j["vtu_files"] = vtu;
    j["range"] = rheology::tally_state(run.range);
    {
      std::ofstream out(tmp / "state.json");
      out << j.dump();  // shortest round-trip doubles: the restart reads the same numbers
      if (!out)
        throw std::runtime_error("mu_i_2d: could not write " + (tmp / "state.json").string());
    }
    // Swap in: a kill between the two renames leaves checkpoint.old, which a restart reads.
    fs::remove_all(old);
    if (fs::exists(dir))
      fs::rename(dir, old);
    fs::rename(tmp, dir);
    fs::remove_all(old);
    for (const auto& e : fs::directory_iterator(dir))
      bytes += e.file_size();
  }
  MPI_Barrier(comm);
  return static_cast<unsigned long>(dealii::Utilities::MPI::max(double(bytes), comm));
}

std::string checkpoint_to_read(const CheckpointControl& control)
{
  for (const std::string& d : {control.directory, control.directory + ".old"})
    if (fs::exists(fs::path(d) / "state.json"))
      return d;
  throw InputError("checkpoint/restart: no checkpoint " + control.directory +
                   " (run without checkpoint/restart to start afresh)");
}

void read_checkpoint_state(const std::string& folder, const CheckpointControl& control,
                           CollapseRun& run, LoopState& loop)
{
  const std::string file = folder + "/state.json";
  Json j;
  try
  {
    std::ifstream in(file);
    j = Json::parse(in);
  }
  catch (const std::exception&)
  {
    throw InputError("checkpoint/restart: " + file + " is not a usable checkpoint (not JSON)");
  }
  try
  {
    if (j.at("format").get<std::string>() != format_tag)
      throw InputError("checkpoint/restart: " + file + " is of another format (" +
                       j.at("format").get<std::string>() + ")");
    const std::string diff = fingerprint_difference(j.at("fingerprint").get<std::string>(), control.fingerprint);
    if (!diff.empty())
      throw InputError("checkpoint/restart: " + folder + " was written with other parameters (" +
                       diff + ")");
    loop.t = j.at("time").get<double>();
    run.steps = j.at("step").get<unsigned long>();
    loop.next_profile = j.at("next_profile").get<double>();
    loop.next_vtu = j.at("next_vtu").get<double>();
    loop.peak_speed = j.at("peak_speed").get<double>();
    loop.V0 = j.at("V0").get<double>();
    loop.vtu_index = j.at("vtu_index").get<unsigned int>();
    loop.wall_before = j.at("wall_seconds").get<double>();
    const auto tm = j.at("timings").get<std::vector<double>>();
    const auto fl = j.at("flow_stats").get<std::vector<unsigned long>>();
    if (tm.size() != 4 || fl.size() != 3)
      throw std::runtime_error("timings");
    loop.time_assemble = tm[0];
    loop.time_solve = tm[1];
    loop.time_phase = tm[2];
    loop.time_adapt = tm[3];
    loop.flow_solves = fl[0];
    loop.flow_iterations = fl[1];
    loop.flow_max_iterations = fl[2];
    if (j.contains("nonlinear_stats"))  // absent in older checkpoints
    {
      const auto nl = j.at("nonlinear_stats").get<std::vector<unsigned long>>();
      if (nl.size() != 2)
        throw std::runtime_error("nonlinear_stats");
      loop.nonlinear_iterations = nl[0];
      loop.nonlinear_max_iterations = nl[1];
    }
    run.max_cells = j.at("max_cells").get<unsigned long>();
    run.max_flow_dofs = j.at("max_flow_dofs").get<unsigned long>();
    run.max_phase_volume_error = j.at("max_phase_volume_error").get<double>();
    run.phase_volume = j.at("phase_volume").get<std::vector<double>>();
    run.history.clear();
    for (const auto& p : j.at("history"))
    {
      SurfaceProfile s;
      s.time = p.at("time").get<double>();
      s.x = p.at("x").get<std::vector<double>>();
      s.h = p.at("h").get<std::vector<double>>();
      if (s.x.size() != s.h.size())
        throw std::runtime_error("profile");
      run.history.push_back(std::move(s));
    }
    run.vtu_files.clear();
    for (const auto& v : j.at("vtu_files"))
      run.vtu_files.emplace_back(v.at("time").get<double>(), v.at("file").get<std::string>());
    rheology::restore_tally_state(j.at("range"), run.range);
    if (run.history.empty() || run.history.size() != run.phase_volume.size() ||
        !std::isfinite(loop.t) || loop.t < 0 || loop.vtu_index != run.vtu_files.size())
      throw std::runtime_error("inconsistent");
  }
  catch (const InputError&)
  {
    throw;
  }
  catch (const std::exception&)
  {
    throw InputError("checkpoint/restart: " + file + " is not a usable checkpoint (damaged)");
  }
}

}  // namespace viscol::mu_i_2d
