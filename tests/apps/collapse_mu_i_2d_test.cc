// viscol collapse --model mu-i-2d as a user runs it: the same tiny collapse on one process and
// under `mpirun -np 2` gives the same runout (issue #7).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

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
  std::ifstream in(capture);
  std::stringstream s;
  s << in.rdbuf();
  r.output = s.str();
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

/// The smallest meaningful collapse: 4 finest cells per H0 (10 mm), one adaptive level, 0.04 s
/// (20 steps), no field output.
const std::string tiny =
    "collapse --model mu-i-2d --set mu_i_2d/cells_per_height=4 --set mu_i_2d/adaptive_levels=1 "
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
  EXPECT_GT(ra, 0.042);  // the column (L0 = 0.04 m) has started to spread (0.0436 m)
  EXPECT_NEAR(rb, ra, 0.01 * ra);
  EXPECT_NEAR(b["metrics"]["final_height_m"].get<double>(), a["metrics"]["final_height_m"].get<double>(),
              0.01 * a["metrics"]["final_height_m"].get<double>());
  EXPECT_NEAR(b["solver"]["phase_volume_error"].get<double>(),
              a["solver"]["phase_volume_error"].get<double>(), 1e-6);
  // Only rank 0 writes: one log line per run, not two.
  std::ifstream log(dir / "np2" / "log.txt");
  std::stringstream text;
  text << log.rdbuf();
  const std::string l = text.str();
  const auto first = l.find("mu-i-2d: runout");
  ASSERT_NE(first, std::string::npos) << l;
  EXPECT_EQ(l.find("mu-i-2d: runout", first + 1), std::string::npos) << l;
  fs::remove_all(dir);
}
