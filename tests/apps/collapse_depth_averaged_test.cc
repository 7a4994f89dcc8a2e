// App-level run: viscol collapse --model depth-averaged with the defaults (FAM column, paper law).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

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
  // Measured with the defaults (the 25 mm column, 100 cells): runout 0.06249 m, (L - L0)/L0 =
  // 1.499, H_inf 0.01806 m, repose 15.05 deg. The run stops at the stop speed while the flank still
  // creeps (a rate-dependent law never stops exactly): 0.2 deg above the law's static angle
  // atan(0.265) = 14.84 deg here (the 40 mm column's slower creep stopped at 14.72 deg).
  EXPECT_NEAR(m["runout_m"].get<double>(), 0.0625, 0.001);
  EXPECT_NEAR(m["relative_runout"].get<double>(), (m["runout_m"].get<double>() - 0.025) / 0.025, 1e-12);
  EXPECT_NEAR(m["final_height_m"].get<double>(), 0.0181, 0.0005);
  EXPECT_GT(m["repose_angle_deg"].get<double>(), 14.0);
  EXPECT_LT(m["repose_angle_deg"].get<double>(), 15.5);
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
