#include "dem/io/checkpoint.h"

#include "coupling/common/interrupt.h"

#include <omp.h>

#include <filesystem>
#include <iomanip>
#include <sstream>

namespace viscol::dem
{
void CheckpointSettings::declare(Parameters& prm, const std::string& s)
{
  prm.declare(s + "/interval", "300", Pattern::real(0, 1e9), "s",
              "Wall-clock time between checkpoints (OUTPUT/checkpoint.h5; mu-i-2d: the folder "
              "OUTPUT/checkpoint; written atomically); "
              "0: only on SIGINT/SIGTERM (and where a shear cell stops at its strain budget or wall-time limit)");
  prm.declare(s + "/restart", "false", Pattern::boolean(), "",
              "Continue from OUTPUT/checkpoint.h5 (mu-i-2d: OUTPUT/checkpoint; the parameters must be "
              "those of the "
              "interrupted run)");
  prm.declare(s + "/stop_at_step", "-1", Pattern::integer(-1, 4000000000000000000L), "-",
              "Testing: write a checkpoint at the first consistent point at or after this step "
              "and stop as on SIGTERM (-1: never)");
}

CheckpointSettings CheckpointSettings::parse(const Parameters& prm, const std::string& s)
{
  CheckpointSettings c;
  c.interval = prm.get_double(s + "/interval");
  c.restart = prm.get_bool(s + "/restart");
  c.stop_at_step = prm.get_integer(s + "/stop_at_step");
  return c;
}

Checkpointer::Checkpointer(const CheckpointSettings& settings, std::string path,
                           std::string fingerprint_, std::string restart_hint,
                           bool missing_is_error, std::vector<std::string> may_differ)
    : s(settings), file(std::move(path)), fingerprint(std::move(fingerprint_)),
      hint(std::move(restart_hint)), last(std::chrono::steady_clock::now()), born(last)
{
  install_interrupt_handlers();
  if (!s.restart)
    return;
  if (!std::filesystem::exists(file))
  {
    if (missing_is_error)
      throw InputError("checkpoint/restart: no checkpoint " + file +
                       " (run without checkpoint/restart to start afresh)");
    return;
  }
  data = read_scene_data(file);
  if (!data.has_text("fingerprint"))
    throw InputError(file + ": not a usable checkpoint: no parameter fingerprint");
  const std::string diff = fingerprint_difference(data.text("fingerprint"), fingerprint, may_differ);
  if (!diff.empty())
    throw InputError("checkpoint/restart: " + file +
                     " was written with other parameters (" + diff + ")");
  resuming = true;
  if (data.reals.count("run_wall_time"))
    earlier_wall = data.real("run_wall_time");
}

void Checkpointer::write(Simulation* sim, SceneData scene, long step)
{
  const auto t0 = std::chrono::steady_clock::now();
  scene.texts["fingerprint"] = fingerprint;
  scene.set_integer("threads", omp_get_max_threads());
  scene.set("run_wall_time",
            earlier_wall + std::chrono::duration<double>(t0 - born).count());
  write_checkpoint(sim, file, scene);
  last = std::chrono::steady_clock::now();
  last_write_seconds = std::chrono::duration<double>(last - t0).count();
  std::error_code ec;
  last_size = std::filesystem::file_size(file, ec);
  ++writes;
  if (log)
  {
    std::ostringstream o;
    o << std::setprecision(3) << "checkpoint: " << file << " at step "
      << (step >= 0 ? step : sim ? sim->step_count() : 0) << " (" << last_size / 1e6 << " MB, "
      << last_write_seconds
      << " s)";
    log(o.str());
  }
}

void Checkpointer::poll(Simulation* sim, long step, const std::function<void(SceneData&)>& fill)
{
  if (sim)
    sim->restart_point();  // every poll, written or not: a resumed run starts from the same state
  const int sig = interrupt_signal();
  const bool stop = s.stop_at_step >= 0 && step >= s.stop_at_step;
  const bool interval =
      s.interval > 0 &&
      std::chrono::duration<double>(std::chrono::steady_clock::now() - last).count() >= s.interval;
  if (!sig && !stop && !interval)
    return;
  SceneData d;
  fill(d);
  write(sim, std::move(d), step);
  if (sig || stop)
  {
    const std::string why = sig ? "interrupted by " + signal_name(sig)
                                : "stopped at checkpoint/stop_at_step";
    throw Interrupted(why + " at step " + std::to_string(step) + ": checkpoint written to " +
                          file + "; " + hint,
                      sig ? sig : 15);
  }
}

}  // namespace viscol::dem
