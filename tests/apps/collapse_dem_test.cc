// App-level runs of viscol collapse --model dem on a tiny dry column (5 x 5 mm, d in
// [0.6, 1.2] mm, ~240 grains, stopped by max_time): the ensemble of packings
// (dem_collapse/seeds), the verdict keys of the summary, and refused settings.

#include "../test_helpers.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

using viscol::testing::read_json;
using viscol::testing::slurp;

namespace fs = std::filesystem;

namespace
{
const std::string tiny =
    " collapse --model dem --threads 1 --set column/length=0.005 --set column/height=0.005"
    " --set column/channel_length=0.012 --set material/d_min=0.6e-3 --set material/d_max=1.2e-3"
    " --set material/eta_f=0 --set dem_collapse/max_time=0.06 --set dem_collapse/vtk_every=0"
    " --set dem_collapse/output_interval=0.005 --set dem_collapse/plots=false";

fs::path scratch(const std::string& name)
{
  const fs::path d =
      fs::temp_directory_path() / ("viscol_dem_app_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

/// Runs viscol; stderr kept in DIR.err. Returns the exit status.
int run(const std::string& args, const fs::path& dir)
{
  const std::string cmd = std::string(VISCOL_BINARY) + args + " --output " + dir.string() +
                          " > /dev/null 2> " + dir.string() + ".err";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
}  // namespace

TEST(CollapseDem, TwoPackingsGiveTwoEntriesWithTheirMeanAndDeviation)
{
  const fs::path dir = scratch("seeds");
  ASSERT_EQ(run(tiny + " --set dem_collapse/seeds=2 --set dem_collapse/seed=5", dir), 0)
      << slurp(dir.string() + ".err");
  const auto r = read_json(dir / "summary.json")["results"];
  const auto& e = r["ensemble"];
  EXPECT_EQ(e["n_packings"], 2);
  EXPECT_EQ(e["seeds"], nlohmann::json({5, 6}));
  ASSERT_EQ(e["folders"], nlohmann::json({"seed-5", "seed-6"}));
  for (const char* key : {"runout_m", "final_height_m", "repose_angle_deg"})
  {
    // Each packing's value is the one in its own folder's summary.
    const double a = read_json(dir / "seed-5" / "summary.json")["results"]["metrics"][key];
    const double b = read_json(dir / "seed-6" / "summary.json")["results"]["metrics"][key];
    const auto& s = e[key];
    ASSERT_EQ(s["values"].size(), 2u) << key;
    EXPECT_EQ(s["values"][0].get<double>(), a) << key;
    EXPECT_EQ(s["values"][1].get<double>(), b) << key;
    EXPECT_NEAR(s["mean"].get<double>(), 0.5 * (a + b), 1e-12 * std::abs(a + b)) << key;
    // Two values: sd = |a - b| / sqrt(2), se = sd / sqrt(2) = |a - b| / 2.
    EXPECT_NEAR(s["standard_deviation"].get<double>(), std::abs(a - b) / std::sqrt(2.0),
                1e-12 * std::abs(a) + 1e-15)
        << key;
    EXPECT_NEAR(s["standard_error"].get<double>(), 0.5 * std::abs(a - b),
                1e-12 * std::abs(a) + 1e-15)
        << key;
  }
  // Different packings: different deposits.
  EXPECT_NE(e["runout_m"]["values"][0], e["runout_m"]["values"][1]);
  EXPECT_EQ(read_json(dir / "seed-6" / "summary.json")["results"]["seed"], 6);
  // The first packing's full metrics stand for the run (compare reads them).
  EXPECT_EQ(r["metrics"]["runout_m"], e["runout_m"]["values"][0]);
  EXPECT_EQ(r["metrics_seed"], 5);
  EXPECT_FALSE(r["at_rest"].get<bool>());  // max_time 0.06 s: stopped while spreading
  EXPECT_TRUE(fs::exists(dir / "seed-5" / "surface.csv"));
  EXPECT_FALSE(fs::exists(dir / "surface.csv"));
}

TEST(CollapseDem, OnePackingKeepsItsSummaryAndAddsTheVerdict)
{
  const fs::path dir = scratch("one");
  ASSERT_EQ(run(tiny, dir), 0) << slurp(dir.string() + ".err");
  const auto r = read_json(dir / "summary.json")["results"];
  EXPECT_FALSE(r.contains("ensemble"));
  EXPECT_FALSE(fs::exists(dir / "seed-1"));
  for (const char* key : {"metrics", "at_rest", "continuable", "collapse_time_s", "rest_speed_m_s",
                          "n_particles", "n_base_particles", "slice_width_m", "kinetic_energy_j"})
    EXPECT_TRUE(r.contains(key)) << key;
  EXPECT_FALSE(r["at_rest"].get<bool>());
  EXPECT_EQ(r["rest_verdict"], "not at rest");  // 0.06 s: the flow has not ended
  EXPECT_FALSE(r["end_of_flow"]["reached"].get<bool>());
  EXPECT_NEAR(r["strict_rest_speed_m_s"].get<double>(), 0.2 * r["rest_speed_m_s"].get<double>(),
              1e-12);  // 0.02 and 0.1 sqrt(g d)
  EXPECT_FALSE(r.contains("n_side_wall_particles"));
}

TEST(CollapseDem, BadEnsembleOrRestSettingsAreRefusedNamingTheKey)
{
  const fs::path dir = scratch("bad");
  for (const std::string& set :
       {std::string("dem_collapse/seeds=0"), std::string("dem_collapse/seeds=1.5"),
        std::string("dem_collapse/strict_rest_speed=0"), std::string("dem_collapse/sides=rough"),
        std::string("dem_collapse/seed=2147483647 --set dem_collapse/seeds=2")})
  {
    EXPECT_EQ(run(tiny + " --set " + set, dir), 2) << set;
    const std::string err = slurp(dir.string() + ".err");
    const std::string key = set.substr(0, set.find('='));
    EXPECT_NE(err.find(set.find("seeds=2") != std::string::npos ? "dem_collapse/seeds" : key),
              std::string::npos)
        << set << ": " << err;
  }
}

TEST(CollapseDem, EnsembleRestartReadsFinishedPackingsAndRunsTheOthers)
{
  // Both packings at rest (the tiny dry column stops by 0.3 s); the second one's folder is then
  // lost, as if the run had been stopped before it: a restart reads the first back and runs the
  // second again, to the same numbers (one thread: the same trajectory).
  const fs::path dir = scratch("restart");
  const std::string args = tiny + " --set dem_collapse/seeds=2 --set dem_collapse/max_time=1" +
                           " --set dem_collapse/strict_rest_speed=0.1";
  ASSERT_EQ(run(args, dir), 0) << slurp(dir.string() + ".err");
  const auto first = read_json(dir / "summary.json")["results"]["ensemble"];
  ASSERT_EQ(first["at_rest"], nlohmann::json({true, true}));
  fs::remove_all(dir / "seed-2");
  ASSERT_EQ(run(args + " --set checkpoint/restart=true", dir), 0) << slurp(dir.string() + ".err");
  const std::string log = slurp(dir / "log.txt");
  EXPECT_NE(log.find("seed-1 (1/2): finished before the restart"), std::string::npos) << log;
  EXPECT_EQ(log.find("seed-2 (2/2): finished before the restart"), std::string::npos) << log;
  const auto again = read_json(dir / "summary.json")["results"]["ensemble"];
  for (const char* key : {"runout_m", "final_height_m", "repose_angle_deg"})
    EXPECT_EQ(again[key], first[key]) << key;
}

TEST(CollapseDem, StoppedAfterTheEndOfFlowGoesOnWithItsEndOfFlow)
{
  // The tiny column's flow ends at 0.305 s; a strict test it never meets keeps it going. Stopped
  // by max_time at 0.35 s (after the end of the flow) and continued to 0.4 s from its checkpoint,
  // it gives the summary of the run that had 0.4 s from the start (one thread: bit for bit).
  const std::string args = tiny + " --set dem_collapse/strict_rest_speed=1e-6";
  const fs::path ref = scratch("eof_ref"), dir = scratch("eof_stop");
  ASSERT_EQ(run(args + " --set dem_collapse/max_time=0.4", ref), 0)
      << slurp(ref.string() + ".err");
  ASSERT_EQ(run(args + " --set dem_collapse/max_time=0.35", dir), 0)
      << slurp(dir.string() + ".err");
  auto first = read_json(dir / "summary.json")["results"];
  ASSERT_TRUE(first["end_of_flow"]["reached"].get<bool>());
  EXPECT_EQ(first["rest_verdict"], "end of flow, not at rest");
  EXPECT_TRUE(first["continuable"].get<bool>());
  ASSERT_EQ(run(args + " --set dem_collapse/max_time=0.4 --set checkpoint/restart=true", dir), 0)
      << slurp(dir.string() + ".err");
  auto a = read_json(ref / "summary.json")["results"];
  auto b = read_json(dir / "summary.json")["results"];
  EXPECT_EQ(b["end_of_flow"], first["end_of_flow"]);
  EXPECT_FALSE(b["at_rest"].get<bool>());
  a.erase("wall_time");
  b.erase("wall_time");
  EXPECT_EQ(a, b);
}
