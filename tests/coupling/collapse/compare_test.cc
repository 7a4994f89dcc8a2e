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

TEST(Compare, DemPackingEnsembleIsTheReferenceMeanWithItsStandardError)
{
  // A DEM reference over three packings (runout 0.100, 0.104, 0.108 m: mean 0.104, sd 0.004,
  // se 0.004/sqrt(3)) and a continuum run without a band of its own, runout 0.11 m.
  auto ref = make_run("dem", "dem", 0.03, 0.02, 0.100, 100);
  const double se = 0.004 / std::sqrt(3.0);
  ref.summary["results"]["ensemble"] = {
      {"n_packings", 3},
      {"runout_m", {{"values", {0.100, 0.104, 0.108}}, {"mean", 0.104}, {"standard_deviation", 0.004},
                    {"standard_error", se}}},
      {"repose_angle_deg", {{"values", {24.0, 25.0, 26.0}}, {"mean", 25.0}, {"standard_deviation", 1.0},
                            {"standard_error", 1.0 / std::sqrt(3.0)}}}};
  const auto other = make_run("da", "depth-averaged", 0.03, 0.02, 0.11, 10);
  viscol::ComparisonSettings s;
  s.reference = "dem";
  const Json c = viscol::compare_runs({ref, other}, s);
  const Json& r0 = c["runs"][0];
  const Json& r1 = c["runs"][1];
  // The DEM row is the ensemble's mean, its band mean +- se; against itself no difference band.
  EXPECT_NEAR(r0["runout"].get<double>(), 0.104, 1e-15);
  EXPECT_EQ(r0["uncertainty"]["method"], "packing ensemble");
  EXPECT_NEAR(r0["uncertainty"]["runout_m"]["low"].get<double>(), 0.104 - se, 1e-15);
  EXPECT_NEAR(r0["uncertainty"]["runout_m"]["high"].get<double>(), 0.104 + se, 1e-15);
  EXPECT_NEAR(r0["runout_difference"].get<double>(), 0, 1e-15);
  EXPECT_TRUE(r0["uncertainty"]["runout_difference"]["low"].get<double>() <= 0);
  // Final height: no ensemble entry, so the first packing's value and no band.
  EXPECT_FALSE(r0["uncertainty"].contains("final_height_m"));
  // The continuum run against the mean, its band the reference's se alone.
  EXPECT_NEAR(r1["runout_difference"].get<double>(), (0.11 - 0.104) / 0.104, 1e-14);
  EXPECT_NEAR(r1["uncertainty"]["runout_difference"]["low"].get<double>(), (0.11 - se - 0.104) / 0.104, 1e-14);
  EXPECT_NEAR(r1["uncertainty"]["runout_difference"]["high"].get<double>(), (0.11 + se - 0.104) / 0.104, 1e-14);
  EXPECT_NEAR(r1["uncertainty"]["runout_difference"]["reference_standard_error"].get<double>(), se, 1e-15);
  EXPECT_FALSE(r1["uncertainty"].contains("final_height_difference"));
  // A continuum band of its own (0.108-0.113) widens in quadrature with the reference's se.
  auto banded = other;
  banded.summary["results"]["uncertainty"] = {
      {"method", "calibration ensemble"}, {"n", 32}, {"draw", {{"distribution", "normal"}}},
      {"runout_m", {{"value", 0.11}, {"mean", 0.11}, {"low", 0.108}, {"high", 0.113}}},
      {"repose_angle_deg", {{"value", 20.0}, {"mean", 20.0}, {"low", 19.0}, {"high", 21.0}}},
      {"final_height_m", {{"value", 0.03}, {"mean", 0.03}, {"low", 0.029}, {"high", 0.031}}}};
  const Json d = viscol::compare_runs({ref, banded}, s)["runs"][1]["uncertainty"];
  EXPECT_NEAR(d["runout_difference"]["low"].get<double>(), (0.11 - std::hypot(0.002, se) - 0.104) / 0.104, 1e-14);
  EXPECT_NEAR(d["runout_difference"]["high"].get<double>(), (0.11 + std::hypot(0.003, se) - 0.104) / 0.104, 1e-14);
}
