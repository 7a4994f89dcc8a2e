#include "coupling/collapse/compare.h"

#include <gtest/gtest.h>

#include <cmath>

using Json = nlohmann::ordered_json;

namespace
{
// A collapse summary whose final profile is a trapezoid: flat H up to x1, then linear to 0 at
// runout R; the front moves as R t / T.
viscol::CollapseRun make_run(const std::string& label, const std::string& model, double H,
                             double x1, double R, double wall)
{
  viscol::CollapseRun r;
  r.label = label;
  r.model = model;
  Json m;
  m["runout_m"] = R;
  m["relative_runout"] = (R - 0.04) / 0.04;
  m["final_height_m"] = H;
  m["repose_angle_deg"] = std::atan(H / (R - x1)) * 180 / M_PI;
  m["max_volume_error"] = 1e-13;
  std::vector<double> x, h, t, f;
  for (int i = 0; i <= 200; ++i)
  {
    const double xi = 0.2 * i / 200;
    x.push_back(xi);
    h.push_back(xi <= x1 ? H : std::max(0.0, H * (R - xi) / (R - x1)));
  }
  for (int i = 0; i <= 10; ++i)
  {
    t.push_back(0.05 * i);
    f.push_back(0.04 + (R - 0.04) * i / 10.0);
  }
  m["final_profile"] = {{"time_s", 0.5}, {"x_m", x}, {"h_m", h}};
  m["front"] = {{"time_s", t}, {"x_f_m", f}};
  r.summary["results"]["metrics"] = m;
  r.summary["results"]["wall_time"] = wall;
  r.summary["parameters"]["column"] = {{"length", 0.04}, {"height", 0.04}};
  r.summary["parameters"]["collapse"] = {{"model", model}};
  return r;
}
}  // namespace

TEST(Compare, InterpolateIsLinearAndClamped)
{
  const std::vector<double> x{0, 1, 3}, y{0, 2, 6};
  EXPECT_DOUBLE_EQ(viscol::interpolate(x, y, 0.5), 1);
  EXPECT_DOUBLE_EQ(viscol::interpolate(x, y, 2), 4);
  EXPECT_DOUBLE_EQ(viscol::interpolate(x, y, -1), 0);
  EXPECT_DOUBLE_EQ(viscol::interpolate(x, y, 5), 6);
}

TEST(Compare, IdenticalRunsHaveZeroDifferences)
{
  const auto a = make_run("dem_run", "dem", 0.03, 0.02, 0.1, 100);
  auto b = a;
  b.label = "da_run";
  b.model = "depth-averaged";
  viscol::ComparisonSettings s;
  const auto c = viscol::compare_runs({b, a}, s);
  EXPECT_EQ(c["reference"], "dem_run") << "the reference is found by model name";
  for (const auto& row : c["runs"])
  {
    EXPECT_NEAR(row["runout_difference"].get<double>(), 0, 1e-15);
    EXPECT_NEAR(row["profile_l1"].get<double>(), 0, 1e-15);
    EXPECT_NEAR(row["front_rms"].get<double>(), 0, 1e-15);
  }
}

TEST(Compare, KnownDifferences)
{
  // Reference: H = 0.03 flat to 0.02, runout 0.1. Other: runout 0.11 (+10 %), same H and x1.
  const auto ref = make_run("ref", "dem", 0.03, 0.02, 0.10, 100);
  const auto other = make_run("other", "mu-i-2d", 0.03, 0.02, 0.11, 10);
  viscol::ComparisonSettings s;
  s.reference = "ref";
  const auto c = viscol::compare_runs({ref, other}, s);
  const auto& row = c["runs"][1];
  EXPECT_NEAR(row["runout_difference"].get<double>(), 0.1, 1e-12);
  // h_other - h_ref is a triangle over x in [0.02, 0.11] with its apex 0.03 * 0.01 / 0.09 at
  // x = 0.1: area 0.5 * 0.09 * 0.03 * 0.01 / 0.09 = 0.5 * 0.03 * 0.01. X = 1.1 * 0.2 (the
  // profiles are sampled to 0.2), normalised by H0 = 0.04.
  const double l1 = 0.5 * 0.03 * 0.01 / (1.1 * 0.2) / 0.04;
  EXPECT_NEAR(row["profile_l1"].get<double>(), l1, 0.01 * l1);
  // max |dh| at x = 0.1: h_other = 0.03 * 0.01 / 0.09.
  EXPECT_NEAR(row["profile_max"].get<double>(), 0.03 * 0.01 / 0.09 / 0.04, 2e-3);
  // Front: x_f differs by 0.01 i/10 at t_i; RMS over i = 0..10 divided by L0.
  double s2 = 0;
  for (int i = 0; i <= 10; ++i)
    s2 += std::pow(0.01 * i / 10.0, 2);
  EXPECT_NEAR(row["front_rms"].get<double>(), std::sqrt(s2 / 11) / 0.04, 1e-12);
  EXPECT_NEAR(row["repose_angle_vs_experiment_deg"].get<double>(),
              other.summary["results"]["metrics"]["repose_angle_deg"].get<double>() - 24.1, 1e-12);
  const std::string md = viscol::comparison_markdown(c);
  EXPECT_NE(md.find("| ref (ref) | dem |"), std::string::npos) << md;
  EXPECT_NE(md.find("| other | mu-i-2d |"), std::string::npos) << md;
}
