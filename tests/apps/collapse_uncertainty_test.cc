// End to end: a small depth-averaged calibration ensemble (collapse/ensemble_size) in
// summary.json, and compare.json's uncertainty entries from it; bad values are one-line input
// errors (docs/closed_loop.md, "Calibration uncertainty").
#include "../test_helpers.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

using viscol::testing::slurp;

namespace fs = std::filesystem;

namespace
{
int run(const std::string& args, const fs::path& err)
{
  const std::string cmd = std::string(VISCOL_BINARY) + " " + args + " > /dev/null 2> " + err.string();
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A demo's calibrated law (fitted to tests/coupling/calibration/data's points) rounded,
// with its covariance of the inertial part (mu_2c, I_c0 correlated 0.997) and mu_3v, I_v0.
constexpr const char* calibrated = R"({"schema": "viscol.rheology/1", "law": "paper_eq_3_1a",
  "parameters": {"mu_1c": 0.347, "mu_2c": 1.32, "I_c0": 1.52, "mu_3v": 0.956, "I_v0": 0.0212,
                 "phi_m": 0.609, "beta_c": 0.367, "beta_v": 1.61},
  "errors": {"mu_1c": 0.00564, "mu_2c": 0.503, "I_c0": 1.025, "mu_3v": 0.0694, "I_v0": 0.00359},
  "covariance": {"parameters": ["mu_1c", "mu_2c", "I_c0", "mu_3v", "I_v0"],
    "matrix": [[3.18e-05, 0.001936, 0.004132, 0, 0],
               [0.001936, 0.2533, 0.5144, 0, 0],
               [0.004132, 0.5144, 1.0501, 0, 0],
               [0, 0, 0, 0.004822, 0.000236],
               [0, 0, 0, 0.000236, 1.287e-05]]}})";

const std::string column = " --set column/length=0.01 --set column/height=0.01 --set column/channel_length=0.05"
                           " --set depth_averaged/vtu=false --set collapse/flow_histogram_plot=false";
}  // namespace

TEST(CollapseUncertainty, SmallEnsembleGivesBandsInSummaryAndCompare)
{
  const fs::path dir = fs::temp_directory_path() / ("viscol_unc_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path law = dir / "rheology.json";
  std::ofstream(law) << calibrated;
  const std::string common = "collapse --model depth-averaged --set collapse/rheology=" + law.string() + column;
  ASSERT_EQ(run(common + " --set collapse/ensemble_size=16 --output " + (dir / "da").string(), dir / "err"), 0)
      << slurp(dir / "err");
  // The reference: the same collapse with the paper's law, no ensemble.
  ASSERT_EQ(run("collapse --model depth-averaged" + column + " --output " + (dir / "ref").string(), dir / "err"), 0)
      << slurp(dir / "err");

  const auto s = nlohmann::json::parse(slurp(dir / "da" / "summary.json"));
  const auto& u = s["results"]["uncertainty"];
  ASSERT_EQ(u["method"], "calibration ensemble") << u.dump();
  EXPECT_EQ(u["n"], 16);
  EXPECT_EQ(u["n_failed"], 0);
  EXPECT_EQ(u["draw"]["seed"], 1);
  EXPECT_EQ(u["draw"]["n_draws"].get<long>(), 16 + u["draw"]["n_rejected"].get<long>());
  EXPECT_EQ(u["draw"]["parameters"].size(), 5u);
  const auto& m = s["results"]["metrics"];
  for (const char* k : {"runout_m", "final_height_m", "repose_angle_deg"})
  {
    const auto& b = u[k];
    EXPECT_EQ(b["value"].get<double>(), m[k].get<double>()) << k;
    EXPECT_LE(b["low"].get<double>(), b["value"].get<double>()) << k;
    EXPECT_LE(b["value"].get<double>(), b["high"].get<double>()) << k;
    EXPECT_LT(b["low"].get<double>(), b["high"].get<double>()) << k;
    EXPECT_EQ(u["members"][k].size(), 16u);
  }
  // The band's scale on this 10 mm column: mu_1c's 0.0056 is most of it, 0.29 deg of atan at
  // one sigma, so the 68 % band of the angle is a few tenths of a degree wide; the runout's a
  // few per cent at most.
  const double da = u["repose_angle_deg"]["high"].get<double>() - u["repose_angle_deg"]["low"].get<double>();
  EXPECT_GT(da, 0.1);
  EXPECT_LT(da, 2.0);
  const double dr = (u["runout_m"]["high"].get<double>() - u["runout_m"]["low"].get<double>()) /
                    m["runout_m"].get<double>();
  EXPECT_GT(dr, 1e-3);
  EXPECT_LT(dr, 0.05);

  // Deterministic: the same seed draws the same laws and gives the same members.
  ASSERT_EQ(run(common + " --set collapse/ensemble_size=16 --output " + (dir / "again").string(), dir / "err"), 0);
  const auto again = nlohmann::json::parse(slurp(dir / "again" / "summary.json"))["results"]["uncertainty"];
  EXPECT_EQ(again["members"], u["members"]);

  // compare.json: an uncertainty entry per run.
  ASSERT_EQ(run("compare " + (dir / "ref").string() + " " + (dir / "da").string() +
                    " --set compare/reference=ref --set compare/plots=false --output " + (dir / "cmp").string(),
                dir / "err"),
            0)
      << slurp(dir / "err");
  const auto c = nlohmann::json::parse(slurp(dir / "cmp" / "compare.json"));
  ASSERT_EQ(c["runs"].size(), 2u);
  const auto& ref = c["runs"][0]["uncertainty"];
  EXPECT_EQ(ref["method"], "not estimated");
  EXPECT_NE(ref["reason"].get<std::string>().find("no parameter errors"), std::string::npos) << ref.dump();
  const auto& cu = c["runs"][1]["uncertainty"];
  EXPECT_EQ(cu["method"], "calibration ensemble");
  EXPECT_EQ(cu["n"], 16);
  for (const char* k : {"runout_m", "final_height_m", "repose_angle_deg"})
  {
    EXPECT_LE(cu[k]["low"].get<double>(), cu[k]["value"].get<double>()) << k;
    EXPECT_LE(cu[k]["value"].get<double>(), cu[k]["high"].get<double>()) << k;
    EXPECT_EQ(cu[k]["low"], u[k]["low"]);
  }
  // The difference's band brackets the difference.
  const auto& row = c["runs"][1];
  EXPECT_LE(cu["runout_difference"]["low"].get<double>(), row["runout_difference"].get<double>());
  EXPECT_GE(cu["runout_difference"]["high"].get<double>(), row["runout_difference"].get<double>());
  EXPECT_NE(slurp(dir / "cmp" / "compare.md").find("calibration ensemble (16 laws)"), std::string::npos);

  // Bad values: one line naming the key, exit 2, no output folder.
  for (const std::string bad : {"collapse/ensemble_size=-1", "collapse/ensemble_size=many", "collapse/ensemble_seed=-3"})
  {
    const fs::path out = dir / "bad";
    EXPECT_EQ(run(common + " --set " + bad + " --output " + out.string(), dir / "err"), 2) << bad;
    const std::string err = slurp(dir / "err");
    EXPECT_NE(err.find(bad.substr(0, bad.find('='))), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_FALSE(fs::exists(out));
  }
  EXPECT_EQ(run("compare " + (dir / "da").string() + " --set compare/uncertainty_2d=maybe --output " +
                    (dir / "bad").string(),
                dir / "err"),
            2);
  EXPECT_NE(slurp(dir / "err").find("compare/uncertainty_2d"), std::string::npos);
  fs::remove_all(dir);
}
