// The calibration band of a collapse: quantiles, the ensemble driver with a stand-in solver,
// compare.json's uncertainty entries and the verdict of a target judged with a band.
#include "coupling/collapse/compare.h"
#include "coupling/collapse/uncertainty.h"
#include "coupling/common/interrupt.h"

#include <gtest/gtest.h>

#include <cmath>
#include <csignal>

using namespace viscol;
using Json = nlohmann::ordered_json;

TEST(Band, QuantilesInterpolateBetweenOrderStatistics)
{
  std::vector<double> v;
  for (int i = 100; i >= 0; --i)  // unsorted on purpose
    v.push_back(i);
  EXPECT_DOUBLE_EQ(quantile(v, 0.16), 16.0);
  EXPECT_DOUBLE_EQ(quantile(v, 0.84), 84.0);
  EXPECT_DOUBLE_EQ(quantile(v, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(quantile(v, 1.0), 100.0);
  // {1, 2, 3, 4}: position 0.16 x 3 = 0.48 -> 1.48; 0.84 x 3 = 2.52 -> 3.52 (numpy's default).
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 0.16), 1.48);
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 0.84), 3.52);
  EXPECT_DOUBLE_EQ(quantile({7}, 0.16), 7.0);
  EXPECT_TRUE(std::isnan(quantile({}, 0.5)));

  const Band b = band_68({4, 1, 3, 2}, 2.6);
  EXPECT_DOUBLE_EQ(b.value, 2.6);
  EXPECT_DOUBLE_EQ(b.mean, 2.5);
  EXPECT_DOUBLE_EQ(b.low, 1.48);
  EXPECT_DOUBLE_EQ(b.high, 3.52);
  EXPECT_DOUBLE_EQ(b.min, 1.0);
  EXPECT_DOUBLE_EQ(b.max, 4.0);
  EXPECT_EQ(b.n, 4u);
}

namespace
{
// A record whose mu_1c = 0.3 +- 0.01 is its only uncertain parameter.
rheology::RheologyRecord one_parameter_record()
{
  rheology::RheologyRecord r;
  rheology::PaperParameters p;
  p.mu_1c = 0.3;
  r.law = rheology::RheologyLaw(rheology::MuLaw::paper_3_1a, p);
  r.errors = {{"mu_1c", 0.01}};
  return r;
}

// A stand-in collapse, linear in mu_1c: runout 0.05 - 0.1 (mu_1c - 0.3), H_inf 0.02 + 0.02
// (mu_1c - 0.3), angle atan(mu_1c) in degrees.
MemberResult linear_collapse(const rheology::RheologyLaw& law)
{
  const double m = law.parameters().mu_1c;
  MemberResult r;
  r.metrics.runout = 0.05 - 0.1 * (m - 0.3);
  r.metrics.final_height = 0.02 + 0.02 * (m - 0.3);
  r.metrics.repose_angle_deg = std::atan(m) * 180 / M_PI;
  r.at_rest = m > 0.29;
  return r;
}
}  // namespace

TEST(CalibrationEnsemble, BandOfALinearResponseIsTheNormalsQuantiles)
{
  const auto record = one_parameter_record();
  const MemberResult nominal = linear_collapse(record.law);
  EnsembleSettings s;
  s.size = 4000;
  std::string line;
  const Json u = calibration_ensemble(record, nominal.metrics, s, linear_collapse, &line);
  ASSERT_EQ(u["method"], "calibration ensemble") << u.dump();
  EXPECT_EQ(u["n"], 4000);
  // The 16th and 84th percentiles of a normal lie 0.9945 sigma from its mean: runout
  // 0.05 -+ 0.1 x 0.01 x 0.9945. The sampling error of those quantiles at n = 4000 is
  // sqrt(0.16 x 0.84 / n) / phi(0.9945) = 0.024 sigma, that of the mean 0.016 sigma: 4 of them.
  const double half = 0.1 * 0.01 * 0.9945;
  EXPECT_NEAR(u["runout_m"]["low"].get<double>(), 0.05 - half, 0.1 * half);
  EXPECT_NEAR(u["runout_m"]["high"].get<double>(), 0.05 + half, 0.1 * half);
  EXPECT_NEAR(u["runout_m"]["mean"].get<double>(), 0.05, 0.065 * half);
  EXPECT_DOUBLE_EQ(u["runout_m"]["value"].get<double>(), 0.05);
  EXPECT_NEAR(u["final_height_m"]["high"].get<double>() - u["final_height_m"]["low"].get<double>(),
              2 * 0.02 * 0.01 * 0.9945, 0.1 * 0.02 * 0.01);
  // The angle: d atan(m)/dm = 1/(1 + m^2) at 0.3, in degrees.
  const double dangle = 0.01 * 0.9945 / (1 + 0.09) * 180 / M_PI;
  EXPECT_NEAR(u["repose_angle_deg"]["high"].get<double>() - u["repose_angle_deg"]["low"].get<double>(),
              2 * dangle, 0.1 * dangle);
  // mu_1c < 0.29 (1 sigma low): 15.9 % of the members did not come to rest.
  EXPECT_NEAR(u["n_not_at_rest"].get<double>() / 4000, 0.159, 0.02);
  EXPECT_EQ(u["draw"]["distribution"], "independent normals with the errors of collapse/rheology (it has no covariance)");
  EXPECT_EQ(u["draw"]["parameters"], (Json{"mu_1c"}));
  EXPECT_EQ(u["members"]["runout_m"].size(), 4000u);
  EXPECT_NE(line.find("4000 laws"), std::string::npos) << line;

  // The same seed, the same members; another, others.
  s.size = 16;
  const Json a = calibration_ensemble(record, nominal.metrics, s, linear_collapse);
  const Json b = calibration_ensemble(record, nominal.metrics, s, linear_collapse);
  s.seed = 2;
  const Json c = calibration_ensemble(record, nominal.metrics, s, linear_collapse);
  EXPECT_EQ(a["members"], b["members"]);
  EXPECT_NE(a["members"]["runout_m"], c["members"]["runout_m"]);
}

TEST(CalibrationEnsemble, NotEstimatedFailuresAndInterrupts)
{
  const auto record = one_parameter_record();
  const CollapseMetrics nominal = linear_collapse(record.law).metrics;
  EnsembleSettings off;
  off.size = 0;
  EXPECT_EQ(calibration_ensemble(record, nominal, off, linear_collapse),
            (Json{{"method", "not estimated"}, {"reason", "collapse/ensemble_size = 0"}}));
  EnsembleSettings s;
  s.size = 8;
  const Json paper = calibration_ensemble(rheology::RheologyRecord{}, nominal, s, linear_collapse);
  EXPECT_EQ(paper["method"], "not estimated");
  EXPECT_NE(paper["reason"].get<std::string>().find("no parameter errors"), std::string::npos);

  // A member whose run throws is counted and named; too few left for a band is not estimated.
  int calls = 0;
  const MemberRun half_fail = [&](const rheology::RheologyLaw& law) {
    if (++calls % 2 == 0)
      throw std::runtime_error("blow-up at step 7");
    return linear_collapse(law);
  };
  const Json u = calibration_ensemble(record, nominal, s, half_fail);
  EXPECT_EQ(u["n"], 4);
  EXPECT_EQ(u["n_failed"], 4);
  EXPECT_EQ(u["first_failure"], "blow-up at step 7");
  const MemberRun all_fail = [](const rheology::RheologyLaw&) -> MemberResult { throw std::runtime_error("no"); };
  const Json none = calibration_ensemble(record, nominal, s, all_fail);
  EXPECT_EQ(none["method"], "not estimated");
  EXPECT_NE(none["reason"].get<std::string>().find("8 run(s) failed: no"), std::string::npos) << none.dump();
  // A signal stops the chain: Interrupted is not a member failure.
  const MemberRun interrupted = [](const rheology::RheologyLaw&) -> MemberResult {
    throw Interrupted("stopped", SIGTERM);
  };
  EXPECT_THROW(calibration_ensemble(record, nominal, s, interrupted), Interrupted);
}

TEST(Verdict, TargetsJudgedWithTheBand)
{
  EXPECT_EQ(judge_target(0.05, 0.10, 0.02, 0.08), Verdict::met);
  EXPECT_EQ(judge_target(0.15, 0.10, 0.12, 0.18), Verdict::missed);
  EXPECT_EQ(judge_target(-0.15, 0.10, -0.18, -0.12), Verdict::missed);
  EXPECT_EQ(judge_target(0.09, 0.10, 0.08, 0.11), Verdict::not_resolved) << "the band crosses +limit";
  EXPECT_EQ(judge_target(0.0, 1.0, -1.5, 1.5), Verdict::not_resolved) << "a band wider than the target";
  EXPECT_EQ(judge_target(0.09, 0.10), Verdict::met) << "no band: the value decides";
  EXPECT_EQ(judge_target(0.11, 0.10), Verdict::missed);
  EXPECT_EQ(judge_target(std::nan(""), 0.10, 0.0, 0.01), Verdict::missed);
  EXPECT_STREQ(verdict_name(Verdict::not_resolved), "not resolved");
}

namespace
{
CollapseRun summary_run(const std::string& label, const std::string& model, double runout, double height,
                        double angle, const std::string& rheology)
{
  CollapseRun r;
  r.label = label;
  r.model = model;
  Json m;
  m["runout_m"] = runout;
  m["relative_runout"] = (runout - 0.01) / 0.01;
  m["final_height_m"] = height;
  m["repose_angle_deg"] = angle;
  m["max_volume_error"] = 0.0;
  m["final_profile"] = {{"time_s", 1.0}, {"x_m", {0.0, runout}}, {"h_m", {height, 0.0}}};
  m["front"] = {{"time_s", {0.0, 1.0}}, {"x_f_m", {0.01, runout}}};
  r.summary["results"]["metrics"] = m;
  r.summary["parameters"]["column"] = {{"length", 0.01}, {"height", 0.01}};
  r.summary["parameters"]["collapse"] = {{"model", model}, {"rheology", rheology}, {"rheology_law", "chosen"}};
  return r;
}

Json ensemble_block(double r, double rl, double rh, double h, double hl, double hh, double a, double al, double ah)
{
  const auto band = [](double v, double lo, double hi) {
    return Json{{"value", v}, {"mean", 0.5 * (lo + hi)}, {"low", lo}, {"high", hi}, {"min", lo}, {"max", hi}};
  };
  return {{"method", "calibration ensemble"},
          {"n", 32},
          {"runout_m", band(r, rl, rh)},
          {"final_height_m", band(h, hl, hh)},
          {"repose_angle_deg", band(a, al, ah)},
          {"draw", {{"distribution", "multivariate normal with the covariance of collapse/rheology"}}}};
}
}  // namespace

TEST(CompareUncertainty, EntriesPerRunAndTheTwoDimensionalLinearisation)
{
  auto da = summary_run("da", "depth-averaged", 0.050, 0.0080, 20.0, "cal/rheology.json");
  da.summary["results"]["uncertainty"] = ensemble_block(0.050, 0.049, 0.051, 0.0080, 0.0078, 0.0082, 20.0, 19.5, 20.6);
  const auto two_d = summary_run("2d", "mu-i-2d", 0.060, 0.0070, 25.0, "cal/rheology.json");
  const auto other_law = summary_run("2d_paper", "mu-i-2d", 0.060, 0.0070, 25.0, "");
  const auto dem = summary_run("dem", "dem", 0.055, 0.0075, 24.0, "");
  ComparisonSettings s;
  const Json c = compare_runs({dem, da, two_d, other_law}, s);
  ASSERT_EQ(c["reference"], "dem");

  const Json& ud = c["runs"][1]["uncertainty"];
  EXPECT_EQ(ud["method"], "calibration ensemble");
  EXPECT_EQ(ud["n"], 32);
  EXPECT_DOUBLE_EQ(ud["runout_m"]["low"].get<double>(), 0.049);
  EXPECT_DOUBLE_EQ(ud["runout_m"]["high"].get<double>(), 0.051);
  // Differences against the DEM's value: (0.049 - 0.055)/0.055, 19.5 - 24.
  EXPECT_NEAR(ud["runout_difference"]["low"].get<double>(), (0.049 - 0.055) / 0.055, 1e-15);
  EXPECT_NEAR(ud["runout_difference"]["high"].get<double>(), (0.051 - 0.055) / 0.055, 1e-15);
  EXPECT_NEAR(ud["repose_angle_difference_deg"]["low"].get<double>(), -4.5, 1e-12);
  EXPECT_NEAR(ud["repose_angle_vs_experiment_deg"]["high"].get<double>(), 20.6 - 24.1, 1e-12);

  // The 2-D run on the same law and column: lengths scaled by the relative offsets; the angle
  // not estimated (it does not follow the depth-averaged one).
  const Json& u2 = c["runs"][2]["uncertainty"];
  EXPECT_EQ(u2["method"], "linearised from the depth-averaged ensemble");
  EXPECT_EQ(u2["from"], "da");
  EXPECT_NEAR(u2["runout_m"]["low"].get<double>(), 0.060 * 0.049 / 0.050, 1e-15);
  EXPECT_NEAR(u2["runout_m"]["high"].get<double>(), 0.060 * 0.051 / 0.050, 1e-15);
  EXPECT_NEAR(u2["final_height_m"]["low"].get<double>(), 0.0070 * 0.0078 / 0.0080, 1e-15);
  EXPECT_NEAR(u2["runout_difference"]["high"].get<double>(), (0.060 * 0.051 / 0.050 - 0.055) / 0.055, 1e-15);
  EXPECT_FALSE(u2.contains("repose_angle_deg"));
  EXPECT_FALSE(u2.contains("repose_angle_difference_deg"));
  EXPECT_TRUE(u2["not_estimated"].contains("repose_angle_deg"));

  // Another law: no ensemble to carry over; the DEM: its scatter is not sampled.
  EXPECT_EQ(c["runs"][3]["uncertainty"]["method"], "not estimated");
  EXPECT_NE(c["runs"][3]["uncertainty"]["reason"].get<std::string>().find("same law and column"), std::string::npos);
  EXPECT_EQ(c["runs"][0]["uncertainty"]["method"], "not estimated");
  EXPECT_NE(c["runs"][0]["uncertainty"]["reason"].get<std::string>().find("packing"), std::string::npos);
  // compare/uncertainty_2d = none.
  s.linearised_2d_uncertainty = false;
  EXPECT_EQ(compare_runs({dem, da, two_d}, s)["runs"][2]["uncertainty"]["method"], "not estimated");

  const std::string md = comparison_markdown(c);
  EXPECT_NE(md.find("| da | 0.049 - 0.051 | 0.0078 - 0.0082 | 19.5 - 20.6 | calibration ensemble (32 laws) |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| 2d | 0.0588 - 0.0612 | 0.006825 - 0.007175 | not estimated | linearised"), std::string::npos)
      << md;
}
