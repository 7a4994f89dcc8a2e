// App-level run: viscol collapse --model depth-averaged with the defaults (FAM column, paper law).
#include "../test_helpers.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>

using viscol::testing::slurp;

namespace fs = std::filesystem;

namespace
{
int run(const std::string& args)
{
  const std::string cmd = std::string(VISCOL_BINARY) + " " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
}  // namespace

TEST(CollapseDepthAveraged, DefaultRunWritesSummaryAndFields)
{
  const fs::path dir = fs::temp_directory_path() / ("viscol_da_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  ASSERT_EQ(run("collapse --model depth-averaged --output " + dir.string()), 0);
  std::ifstream in(dir / "summary.json");
  ASSERT_TRUE(in.good());
  const nlohmann::json j = nlohmann::json::parse(in);
  const auto& r = j["results"];
  EXPECT_EQ(r["model"], "depth-averaged");
  const auto& m = r["metrics"];
  // Measured with the defaults (the 25 mm column, 400 cells, MC reconstruction): runout
  // 0.06251 m, (L - L0)/L0 = 1.500, H_inf 0.01812 m, repose 14.89 deg. The run stops at the stop
  // speed while the flank still creeps (a rate-dependent law never stops exactly), just above the
  // law's static angle atan(0.265) = 14.84 deg (the finest meshes of docs/depth_averaged.md give
  // 14.94 deg).
  EXPECT_NEAR(m["runout_m"].get<double>(), 0.0625, 0.0006);
  EXPECT_NEAR(m["relative_runout"].get<double>(), (m["runout_m"].get<double>() - 0.025) / 0.025, 1e-12);
  EXPECT_NEAR(m["final_height_m"].get<double>(), 0.0181, 0.0003);
  EXPECT_NEAR(m["repose_angle_deg"].get<double>(), 14.89, 0.1);
  EXPECT_LT(m["max_volume_error"].get<double>(), 1e-12);
  EXPECT_GT(m["front"]["x_f_m"].size(), 10u);
  EXPECT_TRUE(r["solver"]["stopped"].get<bool>());
  EXPECT_LT(r["solver"]["mass_error"].get<double>(), 1e-12);
  EXPECT_FALSE(r["solver"]["reached_channel_end"].get<bool>());
  EXPECT_TRUE(fs::exists(dir / "depth_averaged.pvd"));
  EXPECT_TRUE(fs::exists(dir / "depth_averaged_0000.vtu"));
  EXPECT_TRUE(fs::exists(dir / "rheology.json"));
  // An impossible setting is bad input (exit 2): a step beyond the positivity limit.
  EXPECT_EQ(run("collapse --model depth-averaged --set depth_averaged/cfl=0.9 --output " +
                (dir / "bad").string()),
            2);
  EXPECT_EQ(run("collapse --model depth-averaged --set collapse/rheology=/nonexistent.json --output " +
                (dir / "bad").string()),
            2);
  fs::remove_all(dir);
}

TEST(CollapseDepthAveraged, PicksAnotherFittedLawFromTheRheologyFile)
{
  // A rheology.json as calibrate writes it, with the Jop pair fitted beside the chosen law.
  const fs::path dir = fs::temp_directory_path() / ("viscol_da_pick_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string file = (dir / "rheology.json").string();
  std::ofstream(file) << R"({"schema": "viscol.rheology/1", "law": "coulomb", "parameters": {"mu_1c": 0.4},
    "other_laws": {
      "jop_mu": {"status": "ok", "parameters": {"mu_1c": {"value": 0.3, "se": 0.01},
                 "delta_mu_c": {"value": 0.3, "se": 0.05}, "I_c0": {"value": 0.4, "se": 0.1}}},
      "jop_phi": {"status": "ok", "parameters": {"phi_m": {"value": 0.6, "se": 0.001},
                  "beta_c": {"value": 0.3, "se": 0.01}}},
      "boyer_mu": {"status": "not identifiable", "parameters": {}}}})";
  const std::string base = "collapse --model depth-averaged --set depth_averaged/vtu=false --set collapse/rheology=" + file;
  ASSERT_EQ(run(base + " --set collapse/rheology_law=jop_mu --output " + (dir / "jop").string()), 0);
  ASSERT_EQ(run(base + " --output " + (dir / "chosen").string()), 0);
  std::ifstream used(dir / "jop" / "rheology.json");
  const nlohmann::json law = nlohmann::json::parse(used);
  EXPECT_EQ(law["law"], "jop_mu");
  EXPECT_EQ(law["phi_law"], "jop_phi");
  EXPECT_EQ(law["parameters"]["I_c0"], 0.4);
  const auto angle = [&](const char* run_name) {
    std::ifstream in(dir / run_name / "summary.json");
    return nlohmann::json::parse(in)["results"]["metrics"]["repose_angle_deg"].get<double>();
  };
  // Coulomb 0.4 stops at its angle; the rate-dependent Jop law relaxes to just below atan(0.3).
  EXPECT_LT(angle("chosen"), 21.81);
  EXPECT_GT(angle("chosen"), angle("jop"));
  EXPECT_LT(angle("jop"), 16.7);
  // A law that was not fitted, or a pick without a file: one-line input error, nothing written.
  EXPECT_EQ(run(base + " --set collapse/rheology_law=boyer_mu --output " + (dir / "boyer").string()), 2);
  EXPECT_FALSE(fs::exists(dir / "boyer"));
  EXPECT_EQ(run("collapse --model depth-averaged --set collapse/rheology_law=jop_mu --output " +
                (dir / "nofile").string()), 2);
  EXPECT_FALSE(fs::exists(dir / "nofile"));
  fs::remove_all(dir);
}

// Checkpoints of the depth-averaged collapse (docs/checkpoints.md): stopped at a step, signalled
// or killed, the restarted run's summary equals the uninterrupted one's bit for bit (every
// number of results except the two wall times; the .pvd series and the VTU files byte for byte
// but for deal.II's clock stamp).
namespace
{
/// Runs viscol with `args` into `dir`; the console output (stdout and stderr) goes to dir.err.
int run_into(const std::string& args, const fs::path& dir)
{
  const std::string cmd = std::string(VISCOL_BINARY) + " " + args + " --output " + dir.string() +
                          " > /dev/null 2> " + dir.string() + ".err";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// A VTU or PVD file without deal.II's clock line ("#This file was generated by the deal.II
/// library on <clock>").
std::string without_stamp(std::string s)
{
  const auto at = s.find("#This file was generated");
  if (at != std::string::npos)
    s.erase(at, s.find('\n', at) - at);
  return s;
}

int count_lines(const std::string& s)
{
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

/// summary.json's results without the wall times.
nlohmann::json results_of(const fs::path& dir)
{
  std::ifstream in(dir / "summary.json");
  EXPECT_TRUE(in.good()) << dir;
  if (!in.good())
    return {};
  nlohmann::json r = nlohmann::json::parse(in)["results"];
  r["solver"].erase("wall_time_s");
  r["solver"].erase("range_monitor_wall_time_s");
  return r;
}

/// Starts viscol in a child; once `file` exists sends `sig`; returns the exit status (128 +
/// signal when the signal killed it).
int run_and_signal(const std::string& args, const fs::path& dir, const fs::path& file, int sig)
{
  const std::string cmd = "exec " + std::string(VISCOL_BINARY) + " " + args + " --output " +
                          dir.string() + " > /dev/null 2> " + dir.string() + ".err";
  const pid_t pid = ::fork();
  if (pid == 0)
  {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const auto begin = std::chrono::steady_clock::now();
  while (!fs::exists(file) && std::chrono::steady_clock::now() - begin < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ::kill(pid, sig);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
}

fs::path scratch_dir(const std::string& name)
{
  const fs::path d = fs::temp_directory_path() / ("viscol_da_ckpt_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
}  // namespace

TEST(DepthAveragedCheckpoint, StoppedRunRestartsBitForBit)
{
  const fs::path dir = scratch_dir("stop");
  // The default collapse (the 25 mm column, 400 cells, 6966 steps), fields every 0.2 s.
  const std::string args = "collapse --model depth-averaged --set depth_averaged/vtu_interval=0.2";
  ASSERT_EQ(run_into(args, dir / "ref"), 0) << slurp(dir / "ref.err");

  const fs::path cut = dir / "cut";
  ASSERT_EQ(run_into(args + " --set checkpoint/stop_at_step=600", cut), 143) << slurp(dir / "cut.err");
  const std::string err = slurp(dir / "cut.err");
  EXPECT_NE(err.find("stopped at checkpoint/stop_at_step at step 600: checkpoint written to"),
            std::string::npos) << err;
  EXPECT_NE(err.find("checkpoint/restart=true"), std::string::npos) << err;
  EXPECT_EQ(count_lines(err), 1) << err;
  EXPECT_TRUE(fs::exists(cut / "checkpoint.json"));
  EXPECT_FALSE(fs::exists(cut / "summary.json"));  // no partial output
  EXPECT_FALSE(fs::exists(cut / "depth_averaged.pvd"));

  // Other parameters: refused with one line naming the first difference; the checkpoint stays.
  EXPECT_EQ(run_into(args + " --set checkpoint/restart=true --set depth_averaged/cfl=0.4", cut), 2);
  const std::string other = slurp(dir / "cut.err");
  EXPECT_NE(other.find("depth_averaged/cfl = '0.45' there, '0.4' here"), std::string::npos) << other;
  EXPECT_EQ(count_lines(other), 1) << other;
  // A damaged file (one digit changed): refused by the checksum, one line.
  const std::string good = slurp(cut / "checkpoint.json");
  std::string bad = good;
  const auto digit = bad.find_first_of("123456789", bad.size() / 2);
  ASSERT_NE(digit, std::string::npos);
  bad[digit] = bad[digit] == '9' ? '1' : static_cast<char>(bad[digit] + 1);
  std::ofstream(cut / "checkpoint.json", std::ios::binary) << bad;
  EXPECT_EQ(run_into(args + " --set checkpoint/restart=true", cut), 2);
  const std::string damaged = slurp(dir / "cut.err");
  EXPECT_NE(damaged.find("damaged: checksum"), std::string::npos) << damaged;
  EXPECT_EQ(count_lines(damaged), 1) << damaged;
  std::ofstream(cut / "checkpoint.json", std::ios::binary) << good.substr(0, good.size() / 2);
  EXPECT_EQ(run_into(args + " --set checkpoint/restart=true", cut), 2);
  EXPECT_EQ(count_lines(slurp(dir / "cut.err")), 1) << slurp(dir / "cut.err");
  std::ofstream(cut / "checkpoint.json", std::ios::binary) << good;

  // An output-only key (collapse_fingerprint_excluded, declared for every model) may change.
  ASSERT_EQ(run_into(args + " --set checkpoint/restart=true --set dem_collapse/plots=false", cut), 0)
      << slurp(dir / "cut.err");
  EXPECT_NE(slurp(cut / "log.txt").find("restart from " + (cut / "checkpoint.json").string() +
                                        " at step 600"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(cut / "checkpoint.json"));  // removed once the run is complete
  const nlohmann::json a = results_of(dir / "ref"), b = results_of(cut);
  EXPECT_EQ(a, b);  // every number bit for bit
  EXPECT_EQ(a["solver"]["n_steps"], 6966);
  std::printf("runout: uninterrupted %.17g m, restarted %.17g m\n",
              a["metrics"]["runout_m"].get<double>(), b["metrics"]["runout_m"].get<double>());
  EXPECT_EQ(without_stamp(slurp(dir / "ref" / "depth_averaged.pvd")),
            without_stamp(slurp(cut / "depth_averaged.pvd")));
  int vtu = 0;
  for (const auto& e : fs::directory_iterator(dir / "ref"))
    if (e.path().extension() == ".vtu")
    {
      ++vtu;
      EXPECT_EQ(without_stamp(slurp(e.path())), without_stamp(slurp(cut / e.path().filename())))
          << e.path().filename();
    }
  EXPECT_GE(vtu, 10);
  fs::remove_all(dir);
}

TEST(DepthAveragedCheckpoint, AdaptiveMeshRestartsBitForBit)
{
  // 50 cells + 2 levels, adapted every 5 steps: the checkpoint at step 301 holds an adapted
  // mesh, which the restart rebuilds from the initial mesh.
  const fs::path dir = scratch_dir("adaptive");
  const std::string args = "collapse --model depth-averaged --set depth_averaged/vtu=false"
                           " --set depth_averaged/n_cells=50 --set depth_averaged/adaptive=true";
  ASSERT_EQ(run_into(args, dir / "ref"), 0) << slurp(dir / "ref.err");
  ASSERT_EQ(run_into(args + " --set checkpoint/stop_at_step=301", dir / "cut"), 143)
      << slurp(dir / "cut.err");
  ASSERT_EQ(run_into(args + " --set checkpoint/restart=true", dir / "cut"), 0) << slurp(dir / "cut.err");
  const nlohmann::json a = results_of(dir / "ref"), b = results_of(dir / "cut");
  EXPECT_EQ(a, b);
  EXPECT_GT(a["solver"]["n_steps"].get<long>(), 301);
  fs::remove_all(dir);
}

TEST(DepthAveragedCheckpoint, TerminatedOrKilledRunRestartsBitForBit)
{
  // 1600 cells (a few seconds on the 25 mm default): long enough to be signalled well after
  // its first wall-clock checkpoint (every 0.2 s), so that the signal never arrives after the end.
  const fs::path dir = scratch_dir("signal");
  const std::string args = "collapse --model depth-averaged --set depth_averaged/vtu=false"
                           " --set depth_averaged/n_cells=1600";
  ASSERT_EQ(run_into(args, dir / "ref"), 0) << slurp(dir / "ref.err");
  const nlohmann::json a = results_of(dir / "ref");
  const std::string ticking = args + " --set checkpoint/interval=0.2";

  const fs::path term = dir / "term";
  ASSERT_EQ(run_and_signal(ticking, term, term / "checkpoint.json", SIGTERM), 143)
      << slurp(dir / "term.err");
  const std::string err = slurp(dir / "term.err");
  EXPECT_NE(err.find("interrupted by SIGTERM at step "), std::string::npos) << err;
  EXPECT_EQ(count_lines(err), 1) << err;
  EXPECT_FALSE(fs::exists(term / "summary.json"));
  ASSERT_EQ(run_into(ticking + " --set checkpoint/restart=true", term), 0) << slurp(dir / "term.err");
  EXPECT_EQ(results_of(term), a);

  // SIGKILL: nothing is written on the signal; the restart continues from the last
  // wall-clock checkpoint.
  const fs::path killed = dir / "killed";
  ASSERT_EQ(run_and_signal(ticking, killed, killed / "checkpoint.json", SIGKILL), 128 + SIGKILL);
  EXPECT_FALSE(fs::exists(killed / "summary.json"));
  ASSERT_EQ(run_into(ticking + " --set checkpoint/restart=true", killed), 0)
      << slurp(dir / "killed.err");
  EXPECT_EQ(results_of(killed), a);
  fs::remove_all(dir);
}

TEST(DepthAveragedCheckpoint, RestartWithoutCheckpointIsRefused)
{
  const fs::path dir = scratch_dir("none");
  EXPECT_EQ(run_into("collapse --model depth-averaged --set checkpoint/restart=true", dir / "out"), 2);
  const std::string err = slurp(dir / "out.err");
  EXPECT_NE(err.find("no checkpoint"), std::string::npos) << err;
  EXPECT_EQ(count_lines(err), 1) << err;
  fs::remove_all(dir);
}
