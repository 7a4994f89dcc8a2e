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
  // Measured with the defaults (100 cells): runout 0.10654 m, (L - L0)/L0 = 1.663, H_inf 0.0263 m,
  // repose 14.72 deg (the law's static angle atan(0.265) = 14.84 deg bounds it); the converged
  // runout (3200 cells) is 0.10620 m.
  EXPECT_NEAR(m["runout_m"].get<double>(), 0.1062, 0.001);
  EXPECT_NEAR(m["relative_runout"].get<double>(), (m["runout_m"].get<double>() - 0.04) / 0.04, 1e-12);
  EXPECT_NEAR(m["final_height_m"].get<double>(), 0.0263, 0.0005);
  EXPECT_GT(m["repose_angle_deg"].get<double>(), 13.0);
  EXPECT_LT(m["repose_angle_deg"].get<double>(), 14.84);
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
