// viscol collapse checks the flow against the calibrated range of rheology.json: results/
// rheology_range in summary.json (warn), exit code 1 with one message (refuse), "no calibrated
// range" for the paper law. Both continuum models, on small runs.
#include "../test_helpers.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

using viscol::testing::slurp;

namespace fs = std::filesystem;

namespace
{
struct Result
{
  int code = -1;
  std::string output;  // stdout and stderr
};

Result run(const std::string& args, const fs::path& dir)
{
  fs::create_directories(dir);
  const fs::path capture = dir / "console.txt";
  const std::string cmd = std::string(VISCOL_BINARY) + " " + args + " > " + capture.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.output = slurp(capture);
  return r;
}

/// The paper's Eq. 3.1a parameters with a validity box.
fs::path rheology_file(const fs::path& dir, const std::string& name, double Ic_min, double Ic_max,
                       double Iv_min, double Iv_max)
{
  fs::create_directories(dir);
  nlohmann::json j = {{"schema", "viscol.rheology/1"},
                      {"law", "paper_eq_3_1a"},
                      {"parameters", {{"mu_1c", 0.265}, {"mu_2c", 0.625}, {"I_c0", 0.35}, {"mu_3v", 1.1}, {"I_v0", 0.05}}},
                      {"validity", {{"Ic_min", Ic_min}, {"Ic_max", Ic_max}, {"Iv_min", Iv_min}, {"Iv_max", Iv_max}}}};
  const fs::path p = dir / name;
  std::ofstream(p) << j.dump(2);
  return p;
}

nlohmann::json summary(const fs::path& dir)
{
  std::ifstream in(dir / "summary.json");
  return nlohmann::json::parse(in);
}

/// The joint histogram of rheology_range holds the whole flowing measure, and the run drew it
/// (or said in log.txt why not: no matplotlib).
void expect_flow_histogram(const fs::path& run)
{
  const auto r = summary(run)["results"]["rheology_range"];
  const auto& h = r["joint_histogram"];
  ASSERT_EQ(h["measure"].size(), 39u);
  double total = 0;
  for (const auto& row : h["measure"])
  {
    ASSERT_EQ(row.size(), 39u);
    for (const auto& m : row)
      total += m.get<double>();
  }
  const double flowing = r["flowing_measure"].get<double>();
  EXPECT_GT(flowing, 0.0);
  EXPECT_NEAR(total, flowing, 1e-12 * flowing);
  EXPECT_EQ(h["measure_unit"], "m^2 s");
  const std::string log = slurp(run / "log.txt");
  if (log.find("plots skipped") == std::string::npos)
    EXPECT_TRUE(fs::exists(run / "flow_histogram.png")) << log;
}

fs::path temp(const std::string& tag)
{
  const fs::path d = fs::temp_directory_path() / ("viscol_range_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}
}  // namespace

TEST(CollapseRange, DepthAveragedWarnsRefusesAndReportsNoRange)
{
  const fs::path dir = temp("da");
  const fs::path narrow = rheology_file(dir, "narrow.json", 0.05, 0.1, 0, 1e20);
  const fs::path wide = rheology_file(dir, "wide.json", 0, 1e20, 0, 1e20);
  const std::string base = "collapse --model depth-averaged --set depth_averaged/vtu=false ";

  Result r = run(base + "--set collapse/rheology=" + narrow.string() + " --output " + (dir / "warn").string(), dir / "warn");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("warning:"), std::string::npos) << r.output;
  const auto jn = summary(dir / "warn")["results"]["rheology_range"];
  EXPECT_TRUE(jn["calibrated"].get<bool>());
  EXPECT_GT(jn["fraction_outside"].get<double>(), 0.2);
  EXPECT_GT(jn["fraction_by_bound"]["Ic_below_min"].get<double>(), 0.0);
  EXPECT_NEAR(jn["validity"]["Ic_max"].get<double>(), 0.1, 1e-15);
  EXPECT_EQ(jn["policy"], "warn");
  EXPECT_GT(jn["extremes"]["Ic_max"].get<double>(), jn["extremes"]["Ic_min"].get<double>());
  expect_flow_histogram(dir / "warn");

  r = run(base + "--set collapse/rheology=" + wide.string() + " --output " + (dir / "wide").string(), dir / "wide");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output.find("warning:"), std::string::npos) << r.output;
  EXPECT_EQ(summary(dir / "wide")["results"]["rheology_range"]["fraction_outside"].get<double>(), 0.0);
  // Without the plot: the histogram is still in summary.json, no PNG.
  r = run(base + "--set collapse/rheology=" + wide.string() +
              " --set collapse/flow_histogram_plot=false --output " + (dir / "noplot").string(),
          dir / "noplot");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_FALSE(fs::exists(dir / "noplot" / "flow_histogram.png"));
  EXPECT_EQ(summary(dir / "noplot")["results"]["rheology_range"]["joint_histogram"]["measure"].size(), 39u);

  r = run(base + "--set collapse/rheology=" + narrow.string() + " --set collapse/out_of_range=refuse --output " +
              (dir / "refuse").string(), dir / "refuse");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("refused (collapse/out_of_range = refuse)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("left the calibrated range"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "refuse" / "summary.json"));
  // A tolerant limit lets the same run through.
  r = run(base + "--set collapse/rheology=" + narrow.string() +
              " --set collapse/out_of_range=refuse --set collapse/out_of_range_fraction=1 --output " +
              (dir / "tolerant").string(), dir / "tolerant");
  EXPECT_EQ(r.code, 0) << r.output;

  // The paper law without a calibration: no calibrated range, never refused.
  r = run(base + "--set collapse/out_of_range=refuse --set collapse/out_of_range_fraction=0 --output " +
              (dir / "paper").string(), dir / "paper");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto jp = summary(dir / "paper")["results"]["rheology_range"];
  EXPECT_FALSE(jp["calibrated"].get<bool>());
  EXPECT_TRUE(jp["fraction_outside"].is_null());
  EXPECT_NE(jp["note"].get<std::string>().find("no calibrated range"), std::string::npos);
  fs::remove_all(dir);
}

TEST(CollapseRange, MuI2dRefusesANarrowRangeAndReportsAWideOne)
{
  const fs::path dir = temp("2d");
  const fs::path narrow = rheology_file(dir, "narrow.json", 0.05, 0.1, 0, 1e20);
  const fs::path wide = rheology_file(dir, "wide.json", 0, 1e20, 0, 1e20);
  const std::string base = "collapse --model mu-i-2d --set mu_i_2d/cells_per_height=8 "
                           "--set mu_i_2d/adaptive_levels=1 --set mu_i_2d/end_time=0.05 "
                           "--set mu_i_2d/vtu_interval=0 ";
  Result r = run(base + "--set collapse/rheology=" + narrow.string() + " --set collapse/out_of_range=refuse --output " +
                     (dir / "refuse").string(), dir / "refuse");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("refused (collapse/out_of_range = refuse)"), std::string::npos) << r.output;

  r = run(base + "--set collapse/rheology=" + wide.string() + " --set collapse/out_of_range=refuse --output " +
              (dir / "wide").string(), dir / "wide");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto jw = summary(dir / "wide")["results"]["rheology_range"];
  EXPECT_TRUE(jw["calibrated"].get<bool>());
  EXPECT_EQ(jw["fraction_outside"].get<double>(), 0.0);
  EXPECT_GT(jw["flowing_measure"].get<double>(), 0.0);
  expect_flow_histogram(dir / "wide");
  fs::remove_all(dir);
}
