// viscol calibrate --set calibrate/target_runs=DIR: the flow histogram of a (synthetic) continuum
// run chooses the new shear cell, which runs after sweep/targets; run again into the same folder
// every point is kept. Bad run folders and a grid sweep are one-line input errors (exit 2).
#include "coupling/rheology/flow_histogram.h"
#include "../test_helpers.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <sys/wait.h>

using viscol::testing::read_json;
using viscol::testing::slurp;

namespace fs = std::filesystem;
using nlohmann::json;

namespace
{
/// A continuum run's folder whose whole flow lies in the dry bin of I_c 0.12 (centre 0.133).
fs::path synthetic_run(const fs::path& dir)
{
  using namespace viscol::rheology;
  FlowHistogram h;
  h.at(flow_class(0.12), flow_class_zero) = 2e-4;
  const fs::path run = dir / "collapse";
  fs::create_directories(run);
  const json summary = {
      {"results",
       {{"rheology_range",
         {{"calibrated", true},
          {"validity", {{"Ic_min", 0.3}, {"Ic_max", 0.5}, {"Iv_min", 0}, {"Iv_max", nullptr}}},
          {"joint_histogram", h.to_json("m^2 s")}}}}}};
  std::ofstream(run / "summary.json") << summary.dump(2);
  return run;
}

int run(const std::string& args, const fs::path& log)
{
  const int status = std::system((std::string(VISCOL_BINARY) + " " + args + " > " + log.string() + " 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
}  // namespace

TEST(CalibrateTargets, FlowOfARunChoosesTheNewCellAndKeptPointsAreReused)
{
  const fs::path dir = fs::temp_directory_path() / ("viscol_targets_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path collapse = synthetic_run(dir), out = dir / "cal";
  const std::string cell =
      "calibrate --threads 1 --set sweep/parallel_points=1 --set sweep/targets=0.4:0"
      " --set shear_cell/n_particles=200 --set shear_cell/lateral_size=6"
      " --set shear_cell/strain_budget=3 --set shear_cell/min_steady_strain=1"
      " --set calibrate/plots=false --set calibrate/fit=false --output " + out.string();
  // The calibration the runs used: one cell at target I_c 0.4.
  ASSERT_EQ(run(cell, dir / "log0"), 0) << slurp(dir / "log0");
  const double measured_Ic = read_json(out / "points" / "Ic_0.4_Iv_0" / "result.json")["result"]
                                 ["measured"]["I_c"]["value"].get<double>();
  // Its measured I_c is a factor ~3 from the flow (I_c centre 0.133): it does not cover it, but
  // it corrects the new cell, run at 0.13 x 0.4 / measured (two digits) to measure near 0.13.
  const double scale = std::pow(10.0, std::floor(std::log10(0.13 * 0.4 / measured_Ic)) - 1);
  const double corrected = std::round(0.13 * 0.4 / measured_Ic / scale) * scale;
  std::ostringstream chosen;
  chosen << std::setprecision(2) << corrected << ":0";
  const std::string args = cell + " --set calibrate/target_budget=3 --set calibrate/target_runs=" +
                           collapse.string();
  ASSERT_EQ(run(args, dir / "log1"), 0) << slurp(dir / "log1");
  EXPECT_NE(slurp(dir / "log1").find("calibrate: 1 target(s) from the flow of 1 run(s): " + chosen.str()),
            std::string::npos) << slurp(dir / "log1");
  json s = read_json(out / "summary.json")["results"];
  const json& t = s["targets_from_runs"];
  ASSERT_EQ(t["targets"].size(), 1u);  // one bin: one cell covers it, the budget is not spent
  EXPECT_DOUBLE_EQ(t["targets"][0]["expected_I_c"].get<double>(), 0.13);
  EXPECT_TRUE(t["targets"][0]["corrected"].get<bool>());
  EXPECT_NEAR(t["targets"][0]["ratio_I_c"].get<double>(), 0.4 / measured_Ic, 1e-12);
  EXPECT_NEAR(t["targets"][0]["I_c"].get<double>(), corrected, 1e-12);
  EXPECT_DOUBLE_EQ(t["targets"][0]["I_v"].get<double>(), 0.0);
  EXPECT_TRUE(t["targets"][0]["St"].is_null());
  EXPECT_DOUBLE_EQ(t["fraction_uncovered_before"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(t["fraction_uncovered_after"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(t["fraction_outside_box_before"].get<double>(), 1.0);  // below the box
  EXPECT_DOUBLE_EQ(t["fraction_outside_box_after"].get<double>(), 0.0);
  EXPECT_EQ(t["chosen"], chosen.str());
  EXPECT_EQ(s["sweep"]["n_points"], 2);
  EXPECT_EQ(s["sweep"]["n_kept"], 1);
  EXPECT_EQ(s["sweep"]["n_run"], 1);
  EXPECT_EQ(s["n_points"], 2);

  // The same command again: the same choice, both points kept, none run.
  ASSERT_EQ(run(args, dir / "log2"), 0) << slurp(dir / "log2");
  s = read_json(out / "summary.json")["results"];
  EXPECT_EQ(s["targets_from_runs"]["chosen"], chosen.str());
  EXPECT_EQ(s["sweep"]["n_kept"], 2);
  EXPECT_EQ(s["sweep"]["n_run"], 0);
  fs::remove_all(dir);
}

TEST(CalibrateTargets, BadRunsAndAGridSweepAreOneLineInputErrors)
{
  const fs::path dir = fs::temp_directory_path() / ("viscol_targets_bad_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path good = synthetic_run(dir), empty = dir / "empty", old = dir / "old";
  fs::create_directories(empty);
  fs::create_directories(old);
  std::ofstream(old / "summary.json") << R"({"results": {"rheology_range": {"calibrated": false}}})";
  const fs::path out = dir / "cal";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--set calibrate/target_runs=" + empty.string(), "cannot be read"},
      {"--set calibrate/target_runs=" + good.string() + "," + old.string(), "joint_histogram: missing"},
      {"--set calibrate/target_runs=" + good.string() + " --set sweep/mode=grid", "sweep/mode = targets"}};
  for (const auto& [set, why] : cases)
  {
    EXPECT_EQ(run("calibrate " + set + " --output " + out.string(), dir / "log"), 2) << set;
    const std::string log = slurp(dir / "log");
    EXPECT_NE(log.find("calibrate/target_runs: "), std::string::npos) << log;
    EXPECT_NE(log.find(why), std::string::npos) << log;
    EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1) << log;
    EXPECT_FALSE(fs::exists(out)) << set;
  }
  fs::remove_all(dir);
}
