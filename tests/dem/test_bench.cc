// Smoke test of `viscol bench` on a small bed: prepares, times both configurations, writes
// summary.json and bed.csv, and reloads the CSV (tests/dem).

#include "../test_helpers.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

using viscol::testing::slurp;

TEST(Bench, SmallBedRunsAndReloads)
{
  const auto dir = std::filesystem::temp_directory_path() / "viscol_dem_bench";
  std::filesystem::remove_all(dir);
  const std::string base = std::string(VISCOL_BINARY) +
                           " bench --threads 1 --set bench/particles=300 --set bench/steps=50 "
                           "--set bench/threads=1 --set bench/lateral_diameters=6 ";
  ASSERT_EQ(std::system((base + "--output " + dir.string() + " > /dev/null").c_str()), 0);
  const std::string summary = slurp(dir / "summary.json");
  EXPECT_NE(summary.find("particle_steps_per_second"), std::string::npos);
  EXPECT_NE(summary.find("\"lubricated\": true"), std::string::npos);
  ASSERT_TRUE(std::filesystem::exists(dir / "bed.csv"));
  const auto reload = dir / "reload";
  ASSERT_EQ(std::system((base + "--set bench/initial_csv=" + (dir / "bed.csv").string() +
                         " --output " + reload.string() + " > /dev/null")
                            .c_str()),
            0);
  EXPECT_NE(slurp(reload / "summary.json").find("particle_steps_per_second"), std::string::npos);
  std::filesystem::remove_all(dir);
}
