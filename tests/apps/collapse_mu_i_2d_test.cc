// viscol collapse --model mu-i-2d as a user runs it: the same tiny collapse on one process and
// under `mpirun -np 2` gives the same runout.
#include "../test_helpers.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

using viscol::testing::slurp;

namespace fs = std::filesystem;

namespace
{
struct Result
{
  int code = -1;
  std::string output;  // stdout and stderr
};

/// Runs `launcher viscol args` (launcher empty: one process), output captured in dir.
Result run(const std::string& launcher, const std::string& args, const fs::path& dir)
{
  fs::create_directories(dir);
  const fs::path capture = dir / "console.txt";
  const std::string cmd = launcher + (launcher.empty() ? "" : " ") + std::string(VISCOL_BINARY) +
                          " " + args + " > " + capture.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.output = slurp(capture);
  return r;
}

nlohmann::json summary(const fs::path& dir)
{
  std::ifstream in(dir / "summary.json");
  return nlohmann::json::parse(in);
}

fs::path temp(const std::string& tag)
{
  const fs::path d = fs::temp_directory_path() / ("viscol_mu_i_2d_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

/// The smallest meaningful collapse: the 40 mm column (the `column` default before it became
/// 25 mm), 4 finest cells per H0 (10 mm), one adaptive level, 0.04 s (20 steps), no field output.
const std::string tiny =
    "collapse --model mu-i-2d --set column/length=0.04 --set column/height=0.04 "
    "--set column/channel_length=0.2 --set mu_i_2d/cells_per_height=4 --set mu_i_2d/adaptive_levels=1 "
    "--set mu_i_2d/end_time=0.04 --set mu_i_2d/vtu_interval=0 ";
}  // namespace

TEST(MuI2dMpi, TwoRanksGiveTheRunoutOfOne)
{
  const std::string mpiexec = VISCOL_MPIEXEC;
  if (mpiexec.empty() || !fs::exists(mpiexec))
    GTEST_SKIP() << "no mpiexec found by CMake (FindMPI's MPIEXEC_EXECUTABLE): install openmpi-bin";
  const fs::path dir = temp("mpi");
  const Result one = run("", tiny + "--output " + (dir / "np1").string(), dir / "np1");
  ASSERT_EQ(one.code, 0) << one.output;
  // --oversubscribe: the test machine may have fewer free cores than ranks. (mpi_yield_when_idle
  // made this run 6 times slower on a loaded 2-core machine: 31 s against 4.8 s wall.)
  const std::string launcher = mpiexec + " --allow-run-as-root --oversubscribe -np 2";
  const Result two = run(launcher, tiny + "--output " + (dir / "np2").string(), dir / "np2");
  ASSERT_EQ(two.code, 0) << two.output;  // mpiexec fails if any rank fails

  const auto a = summary(dir / "np1")["results"], b = summary(dir / "np2")["results"];
  EXPECT_EQ(a["solver"]["ranks"].get<int>(), 1);
  EXPECT_EQ(b["solver"]["ranks"].get<int>(), 2);
  EXPECT_EQ(a["solver"]["steps"].get<long>(), b["solver"]["steps"].get<long>());
  const double ra = a["metrics"]["runout_m"].get<double>(), rb = b["metrics"]["runout_m"].get<double>();
  std::printf("runout: 1 rank %.12g m, 2 ranks %.12g m, relative difference %.2e\n", ra, rb,
              std::abs(ra - rb) / ra);
  // The column (L0 = 0.04 m) has started to spread: the c = 1/2 contour's front is 0.0436 m (the
  // default thickness profile's 0.0548 m includes the diffuse halo of the face, eps = 5 mm here).
  const auto& by_a = a["solver"]["final_profile_by_method"];
  const auto& by_b = b["solver"]["final_profile_by_method"];
  EXPECT_GT(by_a["contour"]["runout_m"].get<double>(), 0.042);
  EXPECT_GE(ra, by_a["contour"]["runout_m"].get<double>());
  for (const char* m : {"thickness", "depth-integral", "contour"})
    EXPECT_NEAR(by_b[m]["runout_m"].get<double>(), by_a[m]["runout_m"].get<double>(),
                1e-6 * by_a[m]["runout_m"].get<double>()) << m;
  EXPECT_NEAR(rb, ra, 0.01 * ra);
  EXPECT_NEAR(b["metrics"]["final_height_m"].get<double>(), a["metrics"]["final_height_m"].get<double>(),
              0.01 * a["metrics"]["final_height_m"].get<double>());
  EXPECT_NEAR(b["solver"]["phase_volume_error"].get<double>(),
              a["solver"]["phase_volume_error"].get<double>(), 1e-6);
  // The joint (I_c, I_v) histogram is summed over the ranks: both hold the whole flowing
  // measure, spread over the same bins (a state near a bin edge may cross it by round-off).
  const auto& ha = a["rheology_range"]["joint_histogram"]["measure"];
  const auto& hb = b["rheology_range"]["joint_histogram"]["measure"];
  const double fa = a["rheology_range"]["flowing_measure"].get<double>();
  const double fb = b["rheology_range"]["flowing_measure"].get<double>();
  ASSERT_GT(fa, 0.0);
  double sum_a = 0, sum_b = 0, l1 = 0;
  for (std::size_t i = 0; i < ha.size(); ++i)
    for (std::size_t j = 0; j < ha[i].size(); ++j)
    {
      sum_a += ha[i][j].get<double>();
      sum_b += hb[i][j].get<double>();
      l1 += std::abs(ha[i][j].get<double>() / fa - hb[i][j].get<double>() / fb);
    }
  EXPECT_NEAR(sum_a, fa, 1e-12 * fa);
  EXPECT_NEAR(sum_b, fb, 1e-12 * fb);
  EXPECT_NEAR(fb, fa, 1e-6 * fa);
  EXPECT_LT(l1, 1e-3);
  // Only rank 0 writes: one log line per run, not two.
  const std::string l = slurp(dir / "np2" / "log.txt");
  const auto first = l.find("mu-i-2d: runout");
  ASSERT_NE(first, std::string::npos) << l;
  EXPECT_EQ(l.find("mu-i-2d: runout", first + 1), std::string::npos) << l;
  fs::remove_all(dir);
}

namespace
{
/// Compares two JSON values: numbers to a relative `tol`, everything else exactly.
void expect_close(const nlohmann::json& a, const nlohmann::json& b, double tol, const std::string& where)
{
  if (a.is_number() && b.is_number())
  {
    const double x = a.get<double>(), y = b.get<double>();
    EXPECT_NEAR(x, y, tol * std::max(std::abs(x), 1e-12)) << where;
    return;
  }
  ASSERT_EQ(a.type(), b.type()) << where;
  if (a.is_array())
  {
    ASSERT_EQ(a.size(), b.size()) << where;
    for (std::size_t i = 0; i < a.size(); ++i)
      expect_close(a[i], b[i], tol, where + "[" + std::to_string(i) + "]");
  }
  else if (a.is_object())
  {
    ASSERT_EQ(a.size(), b.size()) << where;
    for (auto it = a.begin(); it != a.end(); ++it)
    {
      ASSERT_TRUE(b.contains(it.key())) << where << "/" << it.key();
      expect_close(it.value(), b[it.key()], tol, where + "/" + it.key());
    }
  }
  else
    EXPECT_EQ(a, b) << where;
}

/// Every line of a one-line error ends the output: exactly one line.
int lines(const std::string& s)
{
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}
}  // namespace

TEST(MuI2dCheckpoint, StoppedRunRestartsToTheSameResult)
{
  const fs::path dir = temp("ckpt");
  // 0.06 s, 30 steps, fields every 0.02 s (the .pvd series is rebuilt from the checkpoint).
  const std::string args = tiny + "--set mu_i_2d/end_time=0.06 --set mu_i_2d/vtu_interval=0.02 ";
  const Result ref = run("", args + "--output " + (dir / "ref").string(), dir / "ref");
  ASSERT_EQ(ref.code, 0) << ref.output;

  const fs::path out = dir / "cut";
  const Result stop = run("", args + "--set checkpoint/stop_at_step=13 --output " + out.string(), out);
  EXPECT_EQ(stop.code, 143) << stop.output;
  EXPECT_NE(stop.output.find("stopped at checkpoint/stop_at_step at step 13: checkpoint written to"),
            std::string::npos) << stop.output;
  EXPECT_EQ(lines(stop.output), 1) << stop.output;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  EXPECT_TRUE(fs::exists(out / "checkpoint" / "state.json"));
  EXPECT_TRUE(fs::exists(out / "checkpoint" / "mesh"));

  // Other physics: refused with one line naming the parameter; the checkpoint stays.
  const Result other = run("", args + "--set material/eta_f=0.2 --set checkpoint/restart=true --output " +
                                   out.string(), out);
  EXPECT_EQ(other.code, 2) << other.output;
  EXPECT_NE(other.output.find("material/eta_f = '0.12' there, '0.2' here"), std::string::npos)
      << other.output;
  EXPECT_EQ(lines(other.output), 1) << other.output;

  const Result again = run("", args + "--set checkpoint/restart=true --output " + out.string(), out);
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_FALSE(fs::exists(out / "checkpoint"));  // a finished run removes its checkpoint
  auto a = summary(dir / "ref")["results"], b = summary(out)["results"];
  EXPECT_EQ(a["solver"]["steps"], b["solver"]["steps"]);
  for (auto* j : {&a, &b})
  {
    (*j)["solver"].erase("wall_seconds");
    (*j)["solver"].erase("wall_seconds_split");
  }
  // The same mesh, fields and history: the continuation reproduces the uninterrupted run to
  // round-off (the restarted mesh's cell order, hence the assembly order, may differ).
  expect_close(a, b, 1e-9, "results");
  std::printf("runout: uninterrupted %.15g m, restarted %.15g m\n",
              a["metrics"]["runout_m"].get<double>(), b["metrics"]["runout_m"].get<double>());
  EXPECT_EQ(slurp(dir / "ref" / "mu_i_2d.pvd"), slurp(out / "mu_i_2d.pvd"));
  fs::remove_all(dir);
}

TEST(MuI2dCheckpoint, RestartWithoutCheckpointIsRefused)
{
  const fs::path dir = temp("nockpt");
  const Result r = run("", tiny + "--set checkpoint/restart=true --output " + dir.string(), dir);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("no checkpoint"), std::string::npos) << r.output;
  EXPECT_EQ(lines(r.output), 1) << r.output;
  fs::remove_all(dir);
}

namespace
{
/// Starts `viscol args` in the background (output to dir/console.txt); returns its pid.
pid_t start(const std::string& args, const fs::path& dir)
{
  fs::create_directories(dir);
  const std::string cmd = "exec " + std::string(VISCOL_BINARY) + " " + args + " > " +
                          (dir / "console.txt").string() + " 2>&1";
  const pid_t pid = ::fork();
  if (pid == 0)
  {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

/// Waits (up to 120 s) until `file` holds `count` occurrences of `text`.
bool wait_for(const fs::path& file, const std::string& text, int count)
{
  for (int k = 0; k < 12000; ++k)
  {
    const std::string s = slurp(file);
    int n = 0;
    for (auto p = s.find(text); p != std::string::npos; p = s.find(text, p + 1))
      ++n;
    if (n >= count)
      return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

int wait_exit(pid_t pid)
{
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
}
}  // namespace

TEST(MuI2dCheckpoint, TerminatedOrKilledRunRestartsToTheSameResult)
{
  const fs::path dir = temp("signal");
  // 0.3 s: 150 steps, long enough to be signalled while it runs.
  const std::string args = tiny + "--set mu_i_2d/end_time=0.3 ";
  const Result ref = run("", args + "--output " + (dir / "ref").string(), dir / "ref");
  ASSERT_EQ(ref.code, 0) << ref.output;
  auto a = summary(dir / "ref")["results"];
  a["solver"].erase("wall_seconds");
  a["solver"].erase("wall_seconds_split");
  const auto same_as_ref = [&](const fs::path& out) {
    auto b = summary(out)["results"];
    b["solver"].erase("wall_seconds");
    b["solver"].erase("wall_seconds_split");
    expect_close(a, b, 1e-9, "results");
    EXPECT_FALSE(fs::exists(out / "checkpoint"));
  };

  // SIGTERM once the run is under way: a checkpoint, exit 143, one line; the restart finishes it.
  const fs::path term = dir / "term";
  pid_t pid = start(args + "--output " + term.string(), term);
  ASSERT_TRUE(wait_for(term / "log.txt", "mu_i_2d: step 50 ", 1));
  ::kill(pid, SIGTERM);
  EXPECT_EQ(wait_exit(pid), 143);
  const std::string said = slurp(term / "console.txt");
  EXPECT_NE(said.find("interrupted by SIGTERM at step "), std::string::npos) << said;
  EXPECT_EQ(lines(said), 1) << said;
  ASSERT_TRUE(fs::exists(term / "checkpoint" / "state.json"));
  const Result t2 = run("", args + "--set checkpoint/restart=true --output " + term.string(), term);
  ASSERT_EQ(t2.code, 0) << t2.output;
  same_as_ref(term);

  // Wall-clock checkpoints (every 0.05 s), then SIGKILL: the restart starts from the last one.
  const fs::path kill = dir / "kill";
  pid = start(args + "--set checkpoint/interval=0.05 --output " + kill.string(), kill);
  ASSERT_TRUE(wait_for(kill / "log.txt", "checkpoint: ", 2));
  ::kill(pid, SIGKILL);
  EXPECT_EQ(wait_exit(pid), 128 + SIGKILL);
  EXPECT_FALSE(fs::exists(kill / "summary.json"));
  const Result k2 = run("", args + "--set checkpoint/restart=true --output " + kill.string(), kill);
  ASSERT_EQ(k2.code, 0) << k2.output;
  same_as_ref(kill);
  fs::remove_all(dir);
}
