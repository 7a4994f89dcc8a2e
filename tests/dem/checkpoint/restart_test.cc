// Checkpoint and restart end to end (docs/checkpoints.md): a small shear cell and a
// small DEM collapse, each interrupted (forced at a step by checkpoint/stop_at_step, and by
// SIGTERM from this test) and restarted, give the same results as the uninterrupted run, bit
// for bit at one thread; a restart with other parameters is refused with exit status 2.

#include "../../test_helpers.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

using viscol::testing::slurp;

namespace
{
namespace fs = std::filesystem;

const std::string shear_args =
    " shear-cell --threads 1 --set material/d_min=2e-3 --set material/d_max=3e-3"
    " --set material/mu_p=0.1 --set material/eta_f=0 --set shear_cell/n_particles=200"
    " --set shear_cell/lateral_size=6 --set shear_cell/strain_budget=0.3"
    " --set shear_cell/min_steady_strain=0.2 --set shear_cell/sample_strain=0.01"
    " --set shear_cell/check_strain=0.1 --set shear_cell/vtk_every_strain=0.1";

const std::string collapse_args =
    " collapse --model dem --threads 1 --set column/length=0.005 --set column/height=0.005"
    " --set column/channel_length=0.012 --set material/d_min=0.6e-3 --set material/d_max=1.2e-3"
    " --set material/eta_f=0 --set dem_collapse/max_time=0.05 --set dem_collapse/vtk_every=2"
    " --set dem_collapse/output_interval=0.005";

std::string scratch(const std::string& name)
{
  const fs::path d = fs::temp_directory_path() / ("viscol_checkpoint_" + name);
  fs::remove_all(d);
  return d.string();
}

/// Runs viscol with `args` into `dir`; returns the exit status (stderr kept in dir.err).
int run(const std::string& args, const std::string& dir, const std::string& extra = "")
{
  const std::string cmd = std::string(VISCOL_BINARY) + args + " --output " + dir + extra +
                          " > " + dir + ".out 2> " + dir + ".err";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// summary.json's results without the wall-clock entries.
nlohmann::json results(const std::string& dir)
{
  std::ifstream in(dir + "/summary.json");
  EXPECT_TRUE(in.good()) << dir;
  if (!in.good())
    return {};
  nlohmann::json r = nlohmann::json::parse(in)["results"];
  r.erase("wall_time");
  if (r.contains("run"))
    r["run"].erase("wall_time");
  return r;
}

/// Starts viscol in a child, sends SIGTERM `delay_ms` after log.txt holds `marker`, returns the
/// exit status.
int run_and_terminate(const std::string& args, const std::string& dir, const std::string& marker,
                      int delay_ms = 200)
{
  const std::string cmd = "exec " + std::string(VISCOL_BINARY) + args + " --output " + dir +
                          " > " + dir + ".out 2> " + dir + ".err";
  const pid_t pid = fork();
  if (pid == 0)
  {
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto start = std::chrono::steady_clock::now();
  while (slurp(dir + "/log.txt").find(marker) == std::string::npos &&
         std::chrono::steady_clock::now() - start < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));  // into the run
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Starts viscol in a child and kills it (SIGKILL) once `file` exists; true when it was killed.
bool run_and_kill(const std::string& args, const std::string& dir, const std::string& file)
{
  const std::string cmd = "exec " + std::string(VISCOL_BINARY) + args + " --output " + dir +
                          " > " + dir + ".out 2> " + dir + ".err";
  const pid_t pid = fork();
  if (pid == 0)
  {
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto start = std::chrono::steady_clock::now();
  while (!fs::exists(file) && std::chrono::steady_clock::now() - start < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
}

void expect_same_files(const std::string& a, const std::string& b, const std::string& name)
{
  EXPECT_EQ(slurp(a + "/" + name), slurp(b + "/" + name)) << name;
  EXPECT_FALSE(slurp(a + "/" + name).empty()) << name;
}
}  // namespace

// One reference run per scene, then the forced stop (with a refused mismatched restart) and
// the SIGTERM, each restarted and compared with the reference (one test per scene: ctest runs
// each test in its own process, so a shared fixture would redo the reference).
TEST(CheckpointRestart, ShearCellStoppedOrTerminatedRestartsBitForBit)
{
  const std::string ref = scratch("shear_reference");
  ASSERT_EQ(run(shear_args, ref), 0) << slurp(ref + ".err");

  // Steps count the whole run: the pre-compaction's, then those plus the shear's; stop 9000
  // steps into the shear.
  const long pre = results(ref)["model"].value("precompaction_steps", 0L);
  ASSERT_GT(pre, 0);
  const std::string dir = scratch("shear_stop");
  ASSERT_EQ(run(shear_args, dir, " --set checkpoint/stop_at_step=" + std::to_string(pre + 9000)),
            143)
      << slurp(dir + ".err");
  const std::string err = slurp(dir + ".err");
  EXPECT_NE(err.find("checkpoint/restart=true"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_TRUE(fs::exists(dir + "/checkpoint.h5"));
  EXPECT_FALSE(fs::exists(dir + "/summary.json"));  // no partial output
  EXPECT_FALSE(fs::exists(dir + "/time_series.csv"));
  // Other parameters: refused with one line naming the first difference.
  EXPECT_EQ(run(shear_args, dir, " --set checkpoint/restart=true --set shear_cell/sigma=120"), 2);
  const std::string refused = slurp(dir + ".err");
  EXPECT_NE(refused.find("shear_cell/sigma"), std::string::npos) << refused;
  EXPECT_EQ(std::count(refused.begin(), refused.end(), '\n'), 1) << refused;
  ASSERT_EQ(run(shear_args, dir, " --set checkpoint/restart=true"), 0) << slurp(dir + ".err");
  EXPECT_EQ(results(dir), results(ref));
  expect_same_files(dir, ref, "time_series.csv");
  expect_same_files(dir, ref, "profiles.csv");
  expect_same_files(dir, ref, "vtk/particles.pvd");
  EXPECT_FALSE(fs::exists(dir + "/checkpoint.h5"));  // removed once the run is complete

  const std::string term = scratch("shear_sigterm");
  ASSERT_EQ(run_and_terminate(shear_args, term, "shear cell:"), 143) << slurp(term + ".err");
  EXPECT_NE(slurp(term + ".err").find("interrupted by SIGTERM"), std::string::npos);
  ASSERT_EQ(run(shear_args, term, " --set checkpoint/restart=true"), 0) << slurp(term + ".err");
  EXPECT_EQ(results(term), results(ref));
  expect_same_files(term, ref, "time_series.csv");

  // SIGKILL: nothing is written on the signal; the last wall-clock checkpoint is used.
  const std::string killed = scratch("shear_sigkill");
  ASSERT_TRUE(run_and_kill(shear_args + " --set checkpoint/interval=0.3", killed,
                           killed + "/checkpoint.h5"));
  EXPECT_FALSE(fs::exists(killed + "/summary.json"));
  ASSERT_EQ(run(shear_args, killed, " --set checkpoint/restart=true"), 0) << slurp(killed + ".err");
  EXPECT_EQ(results(killed), results(ref));
  expect_same_files(killed, ref, "time_series.csv");
}

// A run stopped by its strain budget or wall-time limit is finished (summary written, exit 0)
// but keeps a checkpoint: rerun with restart and a larger limit, it ends as the run that had
// the larger limit from the start (the stopping keys may differ on restart, nothing else).
TEST(CheckpointRestart, ShearCellStoppedByALimitGoesOnWithALargerOne)
{
  const std::string ref = scratch("limit_reference");
  ASSERT_EQ(run(shear_args, ref), 0) << slurp(ref + ".err");
  ASSERT_TRUE(results(ref)["run"].value("converged", false));  // at strain 0.3

  const std::string dir = scratch("limit_budget");
  ASSERT_EQ(run(shear_args, dir, " --set shear_cell/strain_budget=0.25"
                                     " --set shear_cell/tolerance_mu=1e-5"),
            0)
      << slurp(dir + ".err");
  const nlohmann::json first = results(dir);
  EXPECT_EQ(first["run"].value("stop_reason", ""), "strain budget spent");
  EXPECT_FALSE(first["run"].value("converged", true));
  EXPECT_TRUE(first["run"].value("continuable", false));
  EXPECT_LT(first["run"].value("total_strain", 1.0), 0.27);
  EXPECT_TRUE(fs::exists(dir + "/checkpoint.h5"));
  EXPECT_NE(slurp(dir + "/log.txt").find("a larger shear_cell/strain_budget"), std::string::npos);
  // Other keys than the stopping ones are still refused.
  EXPECT_EQ(run(shear_args, dir, " --set checkpoint/restart=true --set shear_cell/seed=2"), 2);
  ASSERT_EQ(run(shear_args, dir, " --set checkpoint/restart=true"), 0) << slurp(dir + ".err");
  EXPECT_EQ(results(dir), results(ref));
  expect_same_files(dir, ref, "time_series.csv");
  expect_same_files(dir, ref, "profiles.csv");
  EXPECT_FALSE(fs::exists(dir + "/checkpoint.h5"));  // converged: nothing to go on from

  const std::string timed = scratch("limit_wall_time");
  ASSERT_EQ(run(shear_args, timed, " --set shear_cell/max_wall_time=0.5"), 0)
      << slurp(timed + ".err");
  EXPECT_EQ(results(timed)["run"].value("stop_reason", ""), "wall-time limit");
  EXPECT_TRUE(fs::exists(timed + "/checkpoint.h5"));
  ASSERT_EQ(run(shear_args, timed, " --set checkpoint/restart=true"), 0) << slurp(timed + ".err");
  EXPECT_EQ(results(timed), results(ref));
  expect_same_files(timed, ref, "time_series.csv");
}

// A ramped start (shear_cell/ramp_strain): the ramp runs on the shear's clock and raises the
// grains' profile with the wall; stopped inside the ramp and after it, each restart ends as the
// uninterrupted run, bit for bit.
TEST(CheckpointRestart, RampedShearCellStoppedInAndAfterTheRampRestartsBitForBit)
{
  const std::string ramped = shear_args + " --set shear_cell/ramp_strain=0.2"
                                          " --set shear_cell/strain_budget=0.5";
  const std::string ref = scratch("ramp_reference");
  ASSERT_EQ(run(ramped, ref), 0) << slurp(ref + ".err");
  const nlohmann::json r = results(ref);
  const long pre = r["model"].value("precompaction_steps", 0L);
  const long steps = r["run"].value("steps", 0L);
  ASSERT_GT(pre, 0);
  ASSERT_GT(r["run"].value("ramp_end_strain", 0.0), 0.15);
  ASSERT_GE(r["run"].value("steady_start_strain", 0.0), r["run"].value("ramp_end_strain", 1.0));
  // The ramp takes 0.2 of the 0.5 strain's wall travel in twice its time at full speed (about
  // 0.57 of the shear's steps): stop at 0.25 (inside it) and 0.8 (after it) of the steps.
  for (const double f : {0.25, 0.8})
  {
    const std::string dir = scratch("ramp_stop_" + std::to_string(static_cast<int>(100 * f)));
    const long at = pre + static_cast<long>(f * static_cast<double>(steps));
    ASSERT_EQ(run(ramped, dir, " --set checkpoint/stop_at_step=" + std::to_string(at)), 143)
        << slurp(dir + ".err");
    ASSERT_EQ(run(ramped, dir, " --set checkpoint/restart=true"), 0) << slurp(dir + ".err");
    EXPECT_EQ(results(dir), results(ref)) << f;
    expect_same_files(dir, ref, "time_series.csv");
    expect_same_files(dir, ref, "profiles.csv");
  }
}

// A lubricated 200-grain cell with a dry shear after the pressing (precompact_shear_strain):
// stopped inside the pressing and inside the dry shear, each restart continues the
// pre-compaction from its checkpoint (stage "precompacting") and ends as the uninterrupted run.
const std::string precompact_args =
    " shear-cell --threads 1 --set material/d_min=2e-3 --set material/d_max=3e-3"
    " --set material/mu_p=0.1 --set shear_cell/viscous_number=0.01 --set shear_cell/n_particles=200"
    " --set shear_cell/lateral_size=7 --set shear_cell/bulk_exclusion=1"
    " --set shear_cell/precompact_shear_strain=0.3 --set shear_cell/strain_budget=0.1"
    " --set shear_cell/min_steady_strain=0.05 --set shear_cell/sample_strain=0.0025"
    " --set shear_cell/check_strain=0.05";

TEST(CheckpointRestart, ShearCellStoppedInThePrecompactionRestartsBitForBit)
{
  const std::string ref = scratch("precompact_reference");
  ASSERT_EQ(run(precompact_args, ref), 0) << slurp(ref + ".err");
  const long pre = results(ref)["model"].value("precompaction_steps", 0L);
  ASSERT_GT(pre, 0);

  // Stop at the first poll: one inertial time of pressing (its step count is `per`).
  const std::string press = scratch("precompact_press");
  ASSERT_EQ(run(precompact_args, press, " --set checkpoint/stop_at_step=1"), 143)
      << slurp(press + ".err");
  const std::string err = slurp(press + ".err");
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  const std::string tag = "stopped at checkpoint/stop_at_step at step ";
  const auto at = err.find(tag);
  ASSERT_NE(at, std::string::npos) << err;
  const long per = std::stol(err.substr(at + tag.size()));
  ASSERT_GT(per, 1);
  ASSERT_LT(3 * per, pre);
  EXPECT_NE(err.find("checkpoint/restart=true"), std::string::npos) << err;
  EXPECT_TRUE(fs::exists(press + "/checkpoint.h5"));
  EXPECT_FALSE(fs::exists(press + "/summary.json"));
  EXPECT_FALSE(fs::exists(press + "/time_series.csv"));
  // Other parameters are refused as in the shear stage.
  EXPECT_EQ(run(precompact_args, press,
                " --set checkpoint/restart=true --set shear_cell/precompact_shear_strain=0.2"),
            2);
  const std::string refused = slurp(press + ".err");
  EXPECT_NE(refused.find("shear_cell/precompact_shear_strain"), std::string::npos) << refused;
  EXPECT_EQ(std::count(refused.begin(), refused.end(), '\n'), 1) << refused;
  ASSERT_EQ(run(precompact_args, press, " --set checkpoint/restart=true"), 0)
      << slurp(press + ".err");
  EXPECT_NE(slurp(press + "/log.txt").find("in the pre-compaction at step " + std::to_string(per) +
                                           " (pressing, 1 inertial times done)"),
            std::string::npos);
  EXPECT_EQ(results(press), results(ref));
  expect_same_files(press, ref, "time_series.csv");
  expect_same_files(press, ref, "profiles.csv");
  // This cell ends on its strain budget: it keeps a checkpoint to go on from, as the reference.
  EXPECT_EQ(results(ref)["run"].value("stop_reason", ""), "strain budget spent");
  EXPECT_TRUE(fs::exists(press + "/checkpoint.h5"));
  EXPECT_TRUE(fs::exists(ref + "/checkpoint.h5"));

  // Inside the dry shear (0.3 strain, about 3 inertial times, polled once per inertial time;
  // none at its end): pre - per lies after its first poll and at or before its last.
  const std::string shear = scratch("precompact_dry_shear");
  ASSERT_EQ(run(precompact_args, shear, " --set checkpoint/stop_at_step=" + std::to_string(pre - per)),
            143)
      << slurp(shear + ".err");
  EXPECT_TRUE(fs::exists(shear + "/checkpoint.h5"));
  EXPECT_FALSE(fs::exists(shear + "/summary.json"));
  ASSERT_EQ(run(precompact_args, shear, " --set checkpoint/restart=true"), 0)
      << slurp(shear + ".err");
  EXPECT_NE(slurp(shear + "/log.txt").find("in the pre-compaction at step "), std::string::npos);
  EXPECT_NE(slurp(shear + "/log.txt").find(" (dry shear, "), std::string::npos);
  EXPECT_EQ(results(shear), results(ref));
  expect_same_files(shear, ref, "time_series.csv");
  expect_same_files(shear, ref, "profiles.csv");

  // SIGTERM 0.3 s after the start (the pressing takes about 2.5 s): checkpoint at the next
  // inertial time, exit 143, restart identical.
  const std::string term = scratch("precompact_sigterm");
  ASSERT_EQ(run_and_terminate(precompact_args, term, "# viscol", 300), 143) << slurp(term + ".err");
  const std::string said = slurp(term + ".err");
  const std::string by = "interrupted by SIGTERM at step ";
  ASSERT_NE(said.find(by), std::string::npos) << said;
  EXPECT_LT(std::stol(said.substr(said.find(by) + by.size())), pre) << said;  // in the pre-compaction
  EXPECT_EQ(std::count(said.begin(), said.end(), '\n'), 1) << said;
  EXPECT_FALSE(fs::exists(term + "/summary.json"));
  ASSERT_EQ(run(precompact_args, term, " --set checkpoint/restart=true"), 0) << slurp(term + ".err");
  EXPECT_EQ(results(term), results(ref));
  expect_same_files(term, ref, "time_series.csv");
}

// A viscous cell with exact lubrication: its sweep holds the pairs' impulse factors for up to
// dem/lubrication_far_interval steps (checkpointed with the held pairs), so a stop inside a
// hold restarts bit for bit too.
TEST(CheckpointRestart, ExactLubricationCellStoppedRestartsBitForBit)
{
  const std::string args =
      " shear-cell --threads 1 --set material/d_min=2e-3 --set material/d_max=3e-3"
      " --set material/mu_p=0.1 --set shear_cell/inertial_number=0.05"
      " --set shear_cell/viscous_number=0.05 --set dem/lubrication_integration=exact"
      " --set shear_cell/n_particles=200 --set shear_cell/lateral_size=7"
      " --set shear_cell/bulk_exclusion=1 --set shear_cell/strain_budget=0.1"
      " --set shear_cell/min_steady_strain=0.05 --set shear_cell/sample_strain=0.0025"
      " --set shear_cell/check_strain=0.02";
  const std::string ref = scratch("exact_reference");
  ASSERT_EQ(run(args, ref), 0) << slurp(ref + ".err");
  const long pre = results(ref)["model"].value("precompaction_steps", 0L);
  ASSERT_GT(pre, 0);
  const std::string dir = scratch("exact_stop");
  ASSERT_EQ(run(args, dir, " --set checkpoint/stop_at_step=" + std::to_string(pre + 7777)), 143)
      << slurp(dir + ".err");
  EXPECT_TRUE(fs::exists(dir + "/checkpoint.h5"));
  ASSERT_EQ(run(args, dir, " --set checkpoint/restart=true"), 0) << slurp(dir + ".err");
  EXPECT_EQ(results(dir), results(ref));
  expect_same_files(dir, ref, "time_series.csv");
}

TEST(CheckpointRestart, RestartWithoutCheckpointIsRefused)
{
  const std::string dir = scratch("shear_none");
  EXPECT_EQ(run(shear_args, dir, " --set checkpoint/restart=true"), 2);
  EXPECT_NE(slurp(dir + ".err").find("no checkpoint"), std::string::npos);
}

TEST(CheckpointRestart, CollapseStoppedOrTerminatedRestartsBitForBit)
{
  const std::string ref = scratch("collapse_reference");
  ASSERT_EQ(run(collapse_args, ref), 0) << slurp(ref + ".err");
  // dem_collapse/plots (default true): settling.png, logged; not part of the fingerprint.
  if (std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") == 0)
  {
    ASSERT_TRUE(fs::exists(ref + "/settling.png")) << slurp(ref + "/log.txt");
    EXPECT_GT(fs::file_size(ref + "/settling.png"), 20000u);
    EXPECT_NE(slurp(ref + "/log.txt").find("plots: "), std::string::npos);
  }

  // Steps count the whole run: 3000 lies in the deposition (18590 steps), deposition + 3000 in
  // the collapse stage.
  const long deposition_steps = results(ref).value("deposition_steps", 0L);
  ASSERT_GT(deposition_steps, 3000);
  const std::string dep = scratch("collapse_stop_deposition");
  ASSERT_EQ(run(collapse_args, dep, " --set checkpoint/stop_at_step=3000"), 143)
      << slurp(dep + ".err");
  EXPECT_TRUE(fs::exists(dep + "/checkpoint.h5"));
  EXPECT_FALSE(fs::exists(dep + "/summary.json"));
  ASSERT_EQ(run(collapse_args, dep, " --set checkpoint/restart=true"), 0) << slurp(dep + ".err");
  EXPECT_NE(slurp(dep + "/log.txt").find("in the deposition at step 3"), std::string::npos);
  EXPECT_EQ(results(dep), results(ref));
  expect_same_files(dep, ref, "surface.csv");
  expect_same_files(dep, ref, "particles.pvd");

  const std::string dir = scratch("collapse_stop");
  ASSERT_EQ(run(collapse_args, dir,
                " --set checkpoint/stop_at_step=" + std::to_string(deposition_steps + 3000)),
            143)
      << slurp(dir + ".err");
  EXPECT_TRUE(fs::exists(dir + "/checkpoint.h5"));
  EXPECT_FALSE(fs::exists(dir + "/summary.json"));
  EXPECT_EQ(run(collapse_args, dir, " --set checkpoint/restart=true --set dem_collapse/seed=2"), 2);
  EXPECT_NE(slurp(dir + ".err").find("dem_collapse/seed"), std::string::npos);
  ASSERT_EQ(run(collapse_args, dir, " --set checkpoint/restart=true"), 0) << slurp(dir + ".err");
  EXPECT_EQ(results(dir), results(ref));
  expect_same_files(dir, ref, "surface.csv");
  expect_same_files(dir, ref, "surface.pvd");
  expect_same_files(dir, ref, "particles.pvd");

  const std::string term = scratch("collapse_sigterm");
  // At once: on an idle machine the whole collapse stage (7150 steps) takes about 0.25 s.
  ASSERT_EQ(run_and_terminate(collapse_args, term, "collapse:", 0), 143) << slurp(term + ".err");
  ASSERT_EQ(run(collapse_args, term, " --set checkpoint/restart=true"), 0) << slurp(term + ".err");
  EXPECT_EQ(results(term), results(ref));
  expect_same_files(term, ref, "surface.csv");
}

// Lubricated: the far pairs' geometry is held between refreshes (not in the checkpoint); every
// poll is a restart point, so a stopped and restarted run is still the same bit for bit. The
// stopping keys max_time and min_time may change on restart (a run given more time goes on).
TEST(CheckpointRestart, LubricatedCollapseWithHeldFarGeometryRestartsBitForBit)
{
  std::string wet = collapse_args;
  const std::string dry = "material/eta_f=0 ";
  wet.replace(wet.find(dry), dry.size(), "material/eta_f=0.12 ");
  const std::string ref = scratch("wet_collapse_reference");
  ASSERT_EQ(run(wet, ref), 0) << slurp(ref + ".err");
  const long deposition_steps = results(ref).value("deposition_steps", 0L);
  EXPECT_GT(results(ref).value("far_geometry_interval_steps", 0L), 1);

  const std::string dir = scratch("wet_collapse_stop");
  const std::string stop = " --set checkpoint/stop_at_step=" + std::to_string(deposition_steps + 3000);
  ASSERT_EQ(run(wet, dir, stop), 143) << slurp(dir + ".err");
  ASSERT_EQ(run(wet, dir, " --set checkpoint/restart=true"), 0) << slurp(dir + ".err");
  EXPECT_EQ(results(dir), results(ref));
  expect_same_files(dir, ref, "surface.csv");

  const std::string longer = scratch("wet_collapse_longer");
  ASSERT_EQ(run(wet, longer, stop), 143) << slurp(longer + ".err");
  EXPECT_EQ(run(wet, longer, " --set checkpoint/restart=true --set dem/lubrication_far_geometry_accuracy=0"), 2);
  EXPECT_NE(slurp(longer + ".err").find("dem/lubrication_far_geometry_accuracy"), std::string::npos);
  // Output-only keys may change too (dem_collapse/plots is not in the fingerprint).
  ASSERT_EQ(run(wet, longer,
                " --set checkpoint/restart=true --set dem_collapse/max_time=0.07"
                " --set dem_collapse/plots=false"),
            0)
      << slurp(longer + ".err");
  EXPECT_GT(results(longer).value("collapse_time_s", 0.0), 0.0501);  // past the first max_time
  EXPECT_FALSE(fs::exists(longer + "/settling.png"));
}

// A collapse stopped by max_time before rest is finished (summary with at_rest false, exit 0)
// but keeps a checkpoint at the stop: a restart with a larger max_time goes on and ends as the
// run that had the larger max_time from the start; without a larger one it is refused.
TEST(CheckpointRestart, CollapseStoppedByMaxTimeGoesOnWithALargerOne)
{
  // max_time 0.035 s with min_time 1 sqrt(H0/g) = 0.023 s (max_time must exceed it): the rest
  // window of 0.05 s cannot have passed. min_time, like max_time, may differ on restart.
  const std::string ref = scratch("collapse_max_time_reference");
  ASSERT_EQ(run(collapse_args, ref), 0) << slurp(ref + ".err");  // max_time 0.05
  const std::string dir = scratch("collapse_max_time");
  const std::string shorter = " --set dem_collapse/max_time=0.035 --set dem_collapse/min_time=1";
  ASSERT_EQ(run(collapse_args, dir, shorter), 0) << slurp(dir + ".err");
  const nlohmann::json first = results(dir);
  EXPECT_FALSE(first.value("at_rest", true));
  EXPECT_TRUE(first.value("continuable", false));
  EXPECT_LT(first.value("collapse_time_s", 1.0), 0.0401);
  EXPECT_TRUE(fs::exists(dir + "/checkpoint.h5"));
  EXPECT_NE(slurp(dir + "/log.txt").find("a larger dem_collapse/max_time"), std::string::npos);
  EXPECT_NE(slurp(dir + ".out").find("checkpoint kept"), std::string::npos) << slurp(dir + ".out");

  // The same max_time again: refused with one line, the first run's summary untouched.
  const std::string summary = slurp(dir + "/summary.json");
  EXPECT_EQ(run(collapse_args, dir, shorter + " --set checkpoint/restart=true"), 2);
  const std::string refused = slurp(dir + ".err");
  EXPECT_NE(refused.find("dem_collapse/max_time"), std::string::npos) << refused;
  EXPECT_EQ(std::count(refused.begin(), refused.end(), '\n'), 1) << refused;
  EXPECT_EQ(slurp(dir + "/summary.json"), summary);

  ASSERT_EQ(run(collapse_args, dir, " --set checkpoint/restart=true"), 0) << slurp(dir + ".err");
  EXPECT_EQ(results(dir), results(ref));
  expect_same_files(dir, ref, "surface.csv");
  expect_same_files(dir, ref, "surface.pvd");
  expect_same_files(dir, ref, "particles.pvd");
  EXPECT_EQ(fs::exists(dir + "/checkpoint.h5"), fs::exists(ref + "/checkpoint.h5"));
  EXPECT_EQ(fs::exists(ref + "/checkpoint.h5"), results(ref).value("continuable", false));
}
