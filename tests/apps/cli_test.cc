// The command-line contract: --print-parameters round-trips, bad input gives exit
// code 2 and one line naming the key or file, failed runs leave no summary.json.

#include "../test_helpers.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <utility>
#include <sys/wait.h>

using viscol::testing::slurp;

namespace fs = std::filesystem;

namespace
{
struct Result
{
  int code;
  std::string out, err;
};

class Cli : public ::testing::Test
{
protected:
  fs::path dir;
  void SetUp() override
  {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir = fs::temp_directory_path() / (std::string("viscol_cli_") + info->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }

  Result run(const std::string& args)
  {
    const std::string cmd = std::string(VISCOL_BINARY) + " " + args + " >" + (dir / "o").string() +
                            " 2>" + (dir / "e").string() + " </dev/null";
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(dir / "o"), slurp(dir / "e")};
  }
  static int lines(const std::string& s)
  {
    int n = 0;
    for (char c : s)
      n += c == '\n';
    return n;
  }
};
}  // namespace

TEST_F(Cli, PrintParametersRoundTrips)
{
  for (const std::string cmd : {"collapse", "demo", "compare", "shear-cell", "calibrate", "bench"})
  {
    const auto first = run(cmd + " --print-parameters");
    ASSERT_EQ(first.code, 0) << cmd << ": " << first.err;
    EXPECT_NE(first.out.find("# unit:"), std::string::npos) << cmd;
    std::ofstream(dir / "p.prm") << first.out;
    const auto second = run(cmd + " " + (dir / "p.prm").string() + " --print-parameters");
    ASSERT_EQ(second.code, 0) << cmd << ": " << second.err;
    EXPECT_EQ(first.out, second.out) << cmd;
  }
}

TEST_F(Cli, ChangedValueSurvivesRoundTrip)
{
  const auto a = run("collapse --set material/eta_f=0.5 --set column/height=0.08 --print-parameters");
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_NE(a.out.find("set eta_f = 0.5\n"), std::string::npos);
  std::ofstream(dir / "p.prm") << a.out;
  const auto b = run("collapse " + (dir / "p.prm").string() + " --print-parameters");
  EXPECT_EQ(a.out, b.out);
}

TEST_F(Cli, JsonParameterFile)
{
  std::ofstream(dir / "p.json") << R"({"material": {"eta_f": 0.25, "mu_p": 0.4}, "collapse": {"model": "dem"}})";
  const auto r = run("collapse " + (dir / "p.json").string() + " --print-parameters");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("set eta_f = 0.25\n"), std::string::npos);
  EXPECT_NE(r.out.find("set model = dem\n"), std::string::npos);
}

TEST_F(Cli, BadValueIsOneLineAndExitTwo)
{
  const auto r = run("collapse --set material/eta_f=abc --output " + (dir / "out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("material/eta_f"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("[0, 1000]"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out")) << "bad input must not create the output folder";
}

TEST_F(Cli, OutOfRangeAndCrossFieldChecks)
{
  auto r = run("collapse --set material/poisson_ratio=0.7");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("out of range"), std::string::npos) << r.err;
  r = run("collapse --set material/d_min=2e-3 --set material/d_max=1e-3");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("material/d_max"), std::string::npos) << r.err;
  r = run("collapse --set collapse/model=fluid");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("depth-averaged | mu-i-2d | dem"), std::string::npos) << r.err;
}

TEST_F(Cli, UnknownKeyInFileNamesFileLineAndKey)
{
  std::ofstream(dir / "p.prm") << "subsection material\n  set eta_f = 0.1\n  set etaf = 0.2\nend\n";
  const auto r = run("collapse " + (dir / "p.prm").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("p.prm:3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("material/etaf"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unknown parameter"), std::string::npos) << r.err;
}

TEST_F(Cli, MalformedFileAndMissingFile)
{
  std::ofstream(dir / "p.prm") << "subsection material\n  set eta_f = 0.1\n";
  auto r = run("collapse " + (dir / "p.prm").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("not closed"), std::string::npos) << r.err;
  std::ofstream(dir / "p.json") << "{\"material\": {\"eta_f\": }";
  r = run("collapse " + (dir / "p.json").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  r = run("collapse " + (dir / "missing.prm").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("missing.prm"), std::string::npos) << r.err;
}

TEST_F(Cli, UnknownCommandAndOption)
{
  auto r = run("frobnicate");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("frobnicate"), std::string::npos);
  EXPECT_NE(r.err.find("shear-cell"), std::string::npos);
  r = run("collapse --frob");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  r = run("collapse --set nonsense");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("section/key=value"), std::string::npos) << r.err;
}

TEST_F(Cli, HelpDescribesCommands)
{
  auto r = run("--help");
  EXPECT_EQ(r.code, 0);
  for (const char* c : {"shear-cell", "calibrate", "collapse", "compare", "demo", "bench"})
    EXPECT_NE(r.out.find(c), std::string::npos) << c;
  r = run("collapse --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--print-parameters"), std::string::npos);
  EXPECT_NE(r.out.find("--model"), std::string::npos);
}

TEST_F(Cli, SuccessfulRunWritesProvenance)
{
  const auto out = dir / "demo";
  const auto r = run("demo --quick --threads 2 --output " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  // The DEM collapse after the sweep runs on the demo's threads (the sweep's one thread per
  // point did not leak into the next stages).
  EXPECT_EQ(nlohmann::json::parse(slurp(out / "collapse-dem" / "summary.json"))["results"]["threads"], 2);
  ASSERT_TRUE(fs::exists(out / "summary.json"));
  ASSERT_TRUE(fs::exists(out / "used_parameters.prm"));
  ASSERT_TRUE(fs::exists(out / "log.txt"));
  const auto j = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_FALSE(j["viscol"]["revision"].get<std::string>().empty());
  EXPECT_EQ(j["parameters"]["demo"]["size"], "quick");
  EXPECT_NE(slurp(out / "used_parameters.prm").find("set size = quick"), std::string::npos);
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
  // The whole chain ran: its own calibration feeds the continuum collapses.
  for (const auto& stage : j["results"]["stages"])
    EXPECT_EQ(stage["status"], "done") << stage.dump();
  // calibrate, two continuum collapses, one round of the calibration loop (its calibration and
  // both collapses again), the DEM collapse, compare.
  EXPECT_EQ(j["results"]["stages"].size(), 8u);
  EXPECT_NE(j["results"]["rheology"].get<std::string>().find("calibrate-round1/rheology.json"),
            std::string::npos);
  const auto& loop = j["results"]["calibration_loop"];
  ASSERT_EQ(loop["rounds"].size(), 2u) << loop.dump();
  EXPECT_EQ(loop["rounds"][1]["cells_added"], 2);  // quick: at most two cells
  EXPECT_GT(loop["rounds"][1]["cells_wall_time_s"].get<double>(), 0.0);
  for (const char* model : {"depth-averaged", "mu-i-2d"})
  {
    const auto& c = loop["rounds"][1]["collapses"][model];
    EXPECT_TRUE(fs::exists(fs::path(c["folder"].get<std::string>()) / "summary.json")) << model;
    EXPECT_GE(c["fraction_outside"].get<double>(), 0.0);
    EXPECT_LE(c["fraction_outside"].get<double>(), 1.0);
  }
  // The round's calibration kept the sweep's four points and ran only its two new cells.
  const auto cal = nlohmann::json::parse(slurp(out / "calibrate-round1" / "summary.json"));
  EXPECT_EQ(cal["results"]["sweep"]["n_kept"], 4);
  EXPECT_EQ(cal["results"]["sweep"]["n_run"], 2);
  const std::string report = slurp(out / "report.md");
  EXPECT_NE(report.find("## Calibration"), std::string::npos);
  EXPECT_NE(report.find("| Ic_0.05_Iv_0 |"), std::string::npos);
  EXPECT_NE(report.find("## Agreement targets"), std::string::npos);
  EXPECT_NE(report.find("## Calibration loop"), std::string::npos);
  // Every fitted friction law, each in a depth-averaged run of the same column (the dry quick
  // sweep fits at least Jop and Eq. 3.1a).
  EXPECT_NE(report.find("## Which fitted law?"), std::string::npos);
  EXPECT_NE(report.find("| jop_mu | "), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "laws" / "jop_mu" / "summary.json"));

  // Continuing the finished demo keeps every stage that ran with the same settings (an
  // interrupted one would continue from its checkpoint); compare and the report are redone.
  const auto again =
      run("demo --quick --threads 2 --output " + out.string() + " --set checkpoint/restart=true");
  ASSERT_EQ(again.code, 0) << again.err;
  const auto k = nlohmann::json::parse(slurp(out / "summary.json"));
  ASSERT_EQ(k["results"]["stages"].size(), 8u);
  for (const auto& stage : k["results"]["stages"])
  {
    EXPECT_EQ(stage["status"], "done") << stage.dump();
    if (stage["stage"] != "compare")
    {
      EXPECT_EQ(stage["message"], "kept: finished in an earlier run of this demo") << stage.dump();
    }
  }
  EXPECT_NE(again.out.find("[collapse-dem] viscol collapse ... kept"), std::string::npos) << again.out;
}

TEST_F(Cli, OneHdf5Library)
{
  // deal.II links the OpenMPI HDF5; a second (serial) HDF5 in the same process is a bug.
  const std::string cmd = "ldd " + std::string(VISCOL_BINARY) + " > " + (dir / "ldd").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string ldd = slurp(dir / "ldd");
  EXPECT_EQ(ldd.find("libhdf5_serial"), std::string::npos) << ldd;
  EXPECT_EQ(ldd.find("libhdf5.so"), std::string::npos) << ldd;
}

TEST_F(Cli, ThreadedRunChoosesHowThreadsWaitAndRecordsIt)
{
  // Two threads and no variable set: viscol measures the idle cores, sets GOMP_SPINCOUNT (free
  // cores) or OMP_WAIT_POLICY=passive (busy ones) and re-executes itself (docs/dem.md); a
  // variable set by the user is kept. The run's result does not depend on the choice.
  const std::string args = "collapse --model depth-averaged --threads 2 --set "
                           "depth_averaged/n_cells=50 --set depth_averaged/vtu=false --output ";
  const std::string clean = "env -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT -u VISCOL_OMP_WAIT_REASON ";
  const auto chosen = dir / "chosen", user = dir / "user";
  std::string cmd = clean + VISCOL_BINARY + " " + args + chosen.string() + " >/dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  cmd = clean + "OMP_WAIT_POLICY=passive " + VISCOL_BINARY + " " + args + user.string() +
        " >/dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const auto a = nlohmann::json::parse(slurp(chosen / "summary.json"));
  const auto b = nlohmann::json::parse(slurp(user / "summary.json"));
  const std::string wa = a["viscol"]["openmp_wait"], wb = b["viscol"]["openmp_wait"];
  EXPECT_NE(wa.find("chosen by viscol: 2 threads on this node"), std::string::npos) << wa;
  EXPECT_TRUE(wa.rfind("GOMP_SPINCOUNT=100000", 0) == 0 || wa.rfind("OMP_WAIT_POLICY=passive", 0) == 0)
      << wa;
  EXPECT_EQ(wb, "OMP_WAIT_POLICY=passive (set by the user)");
  EXPECT_NE(slurp(chosen / "log.txt").find("# OpenMP waiting: "), std::string::npos);
  EXPECT_EQ(a["results"]["metrics"]["runout_m"], b["results"]["metrics"]["runout_m"]);
}

TEST_F(Cli, EveryExampleFileIsAcceptedByItsCommand)
{
  // examples/*.prm: each read by the command its header names, with every key known and in range.
  const fs::path examples = fs::path(VISCOL_SOURCE_DIR) / "examples";
  const std::pair<const char*, const char*> files[] = {
      {"calibrate_paper.prm", "calibrate"},
      {"calibrate_paper_reduced.prm", "calibrate"},
      {"calibrate_viscous.prm", "calibrate"},
      {"collapse_dem_stiff.prm", "collapse"},
      {"paper_granite_wet_point.prm", "shear-cell"}};
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(examples))
    n += e.path().extension() == ".prm";
  EXPECT_EQ(n, std::size(files)) << "an example file without a command in this test";
  for (const auto& [file, command] : files)
  {
    const auto r = run(std::string(command) + " " + (examples / file).string() + " --print-parameters");
    EXPECT_EQ(r.code, 0) << file << ": " << r.err;
  }
  const auto wet = run("shear-cell " + (examples / "paper_granite_wet_point.prm").string() +
                       " --print-parameters");
  EXPECT_NE(wet.out.find("set tangential_G_f = true"), std::string::npos);
}
