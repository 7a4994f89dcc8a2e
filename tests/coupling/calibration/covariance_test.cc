// The chosen law's parameter covariance: assembled by fit_all from the fits it comes from,
// carried into rheology.json and read back (docs/closed_loop.md, "Calibration uncertainty").
#include "coupling/calibration/points.h"
#include "coupling/calibration/rheology_record.h"
#include "coupling/rheology/rheology_json.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using namespace viscol;
using namespace viscol::calibration;

namespace
{
const std::string demo_points = std::string(VISCOL_SOURCE_DIR) +
                                "/tests/coupling/calibration/data/default_sweep_2026-12-21.csv";

std::size_t index_of(const nlohmann::ordered_json& names, const std::string& name)
{
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name)
      return i;
  ADD_FAILURE() << name << " not in " << names.dump();
  return 0;
}
}  // namespace

TEST(ChosenCovariance, InertialPartFromTheDryFitIsItsOwnBlock)
{
  const FitReport report = fit_all(read_csv(demo_points));
  ASSERT_TRUE(report.chosen_ok);
  const auto& chosen = report.json["chosen"];
  ASSERT_EQ(chosen["inertial_part"]["from"], "jop_mu (dry cells)");
  const auto& c = chosen["covariance"];
  const auto& names = c["parameters"];
  ASSERT_EQ(names.size(), 8u) << names.dump();
  // The diagonal is the standard errors squared, to round-off.
  for (std::size_t i = 0; i < names.size(); ++i)
  {
    const double se = chosen["standard_errors"][names[i].get<std::string>()].get<double>();
    EXPECT_NEAR(c["matrix"][i][i].get<double>(), se * se, 1e-12 * se * se) << names[i];
  }
  const auto corr = [&](const std::string& a, const std::string& b) {
    const std::size_t i = index_of(names, a), j = index_of(names, b);
    EXPECT_DOUBLE_EQ(c["matrix"][i][j].get<double>(), c["matrix"][j][i].get<double>());
    return c["matrix"][i][j].get<double>() /
           std::sqrt(c["matrix"][i][i].get<double>() * c["matrix"][j][j].get<double>());
  };
  // The dry data set only (mu_2c - mu_1c) / I_c0 well: mu_2c and I_c0 move together (0.997 on
  // these points); mu_3v and I_v0 likewise (0.947); phi_m, beta_c 0.61.
  EXPECT_NEAR(corr("mu_2c", "I_c0"), 0.997, 0.002);
  EXPECT_NEAR(corr("mu_3v", "I_v0"), 0.947, 0.005);
  EXPECT_NEAR(corr("phi_m", "beta_c"), 0.612, 0.01);
  // Separate fits: no covariance between the blocks.
  EXPECT_EQ(corr("mu_1c", "mu_3v"), 0.0);
  EXPECT_EQ(corr("I_c0", "phi_m"), 0.0);
  EXPECT_EQ(corr("I_v0", "beta_v"), 0.0);
  // mu_2c = mu_1c + delta_mu_c of the jop fit: var = var1 + var2 + 2 cov12.
  const auto& jop = report.json["laws"]["jop_mu"]["covariance"];
  ASSERT_EQ(jop["parameters"], (nlohmann::ordered_json{"mu_1c", "delta_mu_c", "I_c0"}));
  const double v = jop["matrix"][0][0].get<double>() + jop["matrix"][1][1].get<double>() +
                   2 * jop["matrix"][0][1].get<double>();
  const std::size_t k = index_of(names, "mu_2c");
  EXPECT_NEAR(c["matrix"][k][k].get<double>(), v, 1e-12 * v);

  // rheology.json carries it; reading it back gives the same matrix.
  const auto json = rheology_json_from_report(report, "test");
  const rheology::RheologyRecord back = rheology::rheology_from_json(nlohmann::json::parse(json.dump()));
  ASSERT_EQ(back.covariance.names.size(), 8u);
  for (std::size_t i = 0; i < 8; ++i)
    for (std::size_t j = 0; j < 8; ++j)
      EXPECT_EQ(back.covariance(i, j), c["matrix"][i][j].get<double>());
  EXPECT_NE(back.covariance.note.find("jop_mu"), std::string::npos) << back.covariance.note;
  // Every other law of rheology.json carries its own fit's covariance (for collapse/rheology_law).
  EXPECT_TRUE(json["other_laws"]["trulsson_mu"].contains("covariance"));
}

TEST(ChosenCovariance, JointFitListsItsFreeParameters)
{
  FitAllOptions o;
  o.inertial_part = FitAllOptions::InertialPart::joint;
  o.held = {"beta_v"};
  const FitReport report = fit_all(read_csv(demo_points), o);
  ASSERT_TRUE(report.chosen_ok);
  const auto& names = report.json["chosen"]["covariance"]["parameters"];
  // The five of Eq. 3.1a's joint fit, then Eq. 3.2's free ones; the held beta_v is exact.
  EXPECT_EQ(names, (nlohmann::ordered_json{"mu_1c", "mu_2c", "I_c0", "mu_3v", "I_v0", "phi_m", "beta_c"}));
  const auto& m = report.json["chosen"]["covariance"]["matrix"];
  EXPECT_NE(m[0][3].get<double>(), 0.0) << "one fit: mu_1c and mu_3v covary";
  EXPECT_EQ(m[0][5].get<double>(), 0.0) << "separate fits";
}
