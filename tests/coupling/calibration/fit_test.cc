// Parameter recovery from synthetic sweeps with 1 % noise, standard errors against the scatter of
// repeated fits, and the "not identifiable" answers.
#include "coupling/calibration/fit.h"
#include "coupling/calibration/points.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "synthetic.h"

using namespace viscol::calibration;
using namespace viscol::calibration::testing;

namespace
{
constexpr double noise = 0.01;
constexpr unsigned seed = 20261213;

FitResult fit_synthetic(LawId id, unsigned s)
{
  const Synthetic d = synthetic(id, truth(id), noise, s);
  return fit_law(id, FitData{d.x, d.y, d.se});
}
} // namespace

// One fixed seed: every free parameter of every law within two standard errors of the truth.
TEST(CalibrationFit, RecoversEveryLawWithinTwoStandardErrors)
{
  for (LawId id : all_laws())
  {
    const LawInfo& info = law_info(id);
    const FitResult r = fit_synthetic(id, seed);
    ASSERT_TRUE(r.ok()) << info.name << ": " << r.message;
    EXPECT_TRUE(r.weighted);
    EXPECT_NEAR(r.reduced_chi2, 1.0, 0.5) << info.name;
    const ParameterVector t = truth(id);
    for (std::size_t k = 0; k < info.n_parameters; ++k)
    {
      if (r.fixed[k])
      {
        EXPECT_EQ(r.p[k], t[k]);
        continue;
      }
      const double z = (r.p[k] - t[k]) / r.se[k];
      std::printf("recovery %-13s %-10s true %-10.5g fit %-10.5g se %-9.3g (rel %.2e) z %+.2f\n",
                  info.name, info.parameters[k].name, t[k], r.p[k], r.se[k],
                  r.se[k] / std::abs(t[k]), z);
      EXPECT_LT(std::abs(z), 2.0) << info.name << " " << info.parameters[k].name;
    }
  }
}

// Over many noise realisations: the standard errors match the scatter of the estimates and the
// two-standard-error intervals cover the truth about 95 % of the time.
TEST(CalibrationFit, StandardErrorsMatchScatterOfRepeatedFits)
{
  constexpr int n_rep = 100;
  for (LawId id : all_laws())
  {
    const LawInfo& info = law_info(id);
    const ParameterVector t = truth(id);
    std::array<double, max_parameters> sum{}, sum2{}, se_sum{};
    std::array<int, max_parameters> covered{};
    for (int rep = 0; rep < n_rep; ++rep)
    {
      const FitResult r = fit_synthetic(id, 1000 + rep);
      ASSERT_TRUE(r.ok()) << info.name << " rep " << rep << ": " << r.message;
      for (std::size_t k = 0; k < info.n_parameters; ++k)
      {
        sum[k] += r.p[k], sum2[k] += r.p[k] * r.p[k], se_sum[k] += r.se[k];
        covered[k] += std::abs(r.p[k] - t[k]) < 2 * r.se[k];
      }
    }
    for (std::size_t k = 0; k < info.n_parameters; ++k)
    {
      if (info.parameters[k].fixed_by_default)
        continue;
      const double mean = sum[k] / n_rep;
      const double sd = std::sqrt(std::max(0.0, sum2[k] / n_rep - mean * mean));
      const double se = se_sum[k] / n_rep;
      std::printf("scatter  %-13s %-10s bias/se %+.2f  sd/se %.2f  coverage(2se) %d%%\n", info.name,
                  info.parameters[k].name, (mean - t[k]) / se, sd / se, covered[k] * 100 / n_rep);
      EXPECT_NEAR(sd / se, 1.0, 0.3) << info.name << " " << info.parameters[k].name;
      EXPECT_LT(std::abs(mean - t[k]), 0.5 * se) << info.name << " " << info.parameters[k].name;
      EXPECT_GE(covered[k], 85) << info.name << " " << info.parameters[k].name;
    }
  }
}

TEST(CalibrationFit, NoiseFreeDataGiveTheTruthAndZeroResiduals)
{
  for (LawId id : {LawId::eq3_1a_mu, LawId::eq3_2_phi, LawId::ge_mu})
  {
    const Synthetic d = synthetic(id, truth(id), 0.0, seed);
    const FitResult r = fit_law(id, FitData{d.x, d.y, {}});
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_FALSE(r.weighted);
    EXPECT_LT(r.rmse, 1e-10);
    EXPECT_GT(r.r2, 1 - 1e-12);
    const ParameterVector t = truth(id);
    for (std::size_t k = 0; k < law_info(id).n_parameters; ++k)
      EXPECT_NEAR(r.p[k], t[k], 1e-7 * std::abs(t[k])) << law_info(id).parameters[k].name;
  }
}

TEST(CalibrationFit, TooFewPointsAreNotIdentifiable)
{
  const Synthetic d = synthetic(LawId::eq3_1a_mu, truth(LawId::eq3_1a_mu), noise, seed);
  const FitData few{{d.x.begin(), d.x.begin() + 5}, {d.y.begin(), d.y.begin() + 5}, {}};
  const FitResult r = fit_law(LawId::eq3_1a_mu, few);
  EXPECT_EQ(r.status, FitStatus::not_identifiable);
  EXPECT_NE(r.message.find("too few points"), std::string::npos) << r.message;
}

TEST(CalibrationFit, DryDataCannotConstrainTheViscousPart)
{
  // Only the dry set (I_v = 0): mu_3v and I_v0 of Eq. 3.1a have no effect on the data.
  FitData dry;
  const ParameterVector t = truth(LawId::eq3_1a_mu);
  for (const LawInputs& x : sweep_inputs())
    if (x.Iv == 0)
    {
      dry.x.push_back(x);
      dry.y.push_back(evaluate(LawId::eq3_1a_mu, t, x).value);
    }
  const FitResult r = fit_law(LawId::eq3_1a_mu, dry);
  EXPECT_EQ(r.status, FitStatus::not_identifiable) << r.message;
  EXPECT_NE(r.message.find("mu_3v"), std::string::npos) << r.message;
  const nlohmann::ordered_json j = to_json(r);
  EXPECT_EQ(j["status"], "not identifiable");
}

TEST(CalibrationFit, OneShearRateCannotSeparateJopParameters)
{
  // Repeated measurements at a single I_c: mu_1c, delta_mu_c and I_c0 are degenerate.
  FitData d;
  for (int i = 0; i < 8; ++i)
  {
    d.x.push_back({0.05, 0.0, 0.0});
    d.y.push_back(0.3 + 1e-3 * (i % 3));
  }
  const FitResult r = fit_law(LawId::jop_mu, d);
  EXPECT_EQ(r.status, FitStatus::not_identifiable) << r.message;
  EXPECT_NE(r.message.find("singular"), std::string::npos) << r.message;
}

TEST(CalibrationFit, JsonListsParametersWithErrorsAndRange)
{
  const FitResult r = fit_synthetic(LawId::eq3_2_phi, seed);
  ASSERT_TRUE(r.ok());
  const nlohmann::ordered_json j = to_json(r);
  EXPECT_EQ(j["law"], "eq3_2_phi");
  EXPECT_EQ(j["status"], "ok");
  EXPECT_NEAR(j["parameters"]["beta_v"]["value"].get<double>(), r.p[2], 0);
  EXPECT_GT(j["parameters"]["beta_v"]["se"].get<double>(), 0);
  EXPECT_NEAR(j["validity"]["I_c_min"].get<double>(), 1e-3, 1e-12);
  EXPECT_NEAR(j["validity"]["I_c_max"].get<double>(), 0.5, 1e-12);
  EXPECT_EQ(j["residuals"].size(), r.n_points);
}

// Noisy inputs: f_v(phi) = k_v (phi_m - phi)^(-n_v) with 0.1 % noise on phi_s, whose errors are
// amplified by the divergence at phi_m. With the inputs' standard errors in the weights
// (effective variance) the standard errors cover the truth; treating phi_s as exact they do not.
TEST(CalibrationFit, EffectiveVarianceAccountsForNoisyInputs)
{
  constexpr int n_rep = 60;
  constexpr double phi_noise = 0.001;
  const LawId id = LawId::eq3_5_fv;
  const ParameterVector t = truth(id);
  int covered_eiv = 0, covered_exact = 0;
  double z2_eiv = 0, z2_exact = 0;
  for (int rep = 0; rep < n_rep; ++rep)
  {
    Synthetic d = synthetic(id, t, noise, 500 + rep);
    std::mt19937 rng(900 + rep);
    std::normal_distribution<double> normal(0.0, 1.0);
    FitData data{d.x, d.y, d.se, {}};
    for (LawInputs& x : data.x)
    {
      const double e = phi_noise * x.phi;
      x.phi += e * normal(rng);
      data.x_se.push_back({0.0, 0.0, e});
    }
    const FitResult eiv = fit_law(id, data);
    data.x_se.clear();
    const FitResult exact = fit_law(id, data);
    ASSERT_TRUE(eiv.ok() && exact.ok()) << eiv.message << " / " << exact.message;
    EXPECT_GE(eiv.n_reweightings, 1);
    const double ze = (eiv.p[1] - t[1]) / eiv.se[1], zx = (exact.p[1] - t[1]) / exact.se[1];
    covered_eiv += std::abs(ze) < 2, covered_exact += std::abs(zx) < 2;
    z2_eiv += ze * ze, z2_exact += zx * zx;
  }
  std::printf("noisy phi_s: n_v coverage(2se) %d%% with effective variance (rms z %.2f), %d%% "
              "taking phi_s exact (rms z %.2f)\n",
              covered_eiv * 100 / n_rep, std::sqrt(z2_eiv / n_rep), covered_exact * 100 / n_rep,
              std::sqrt(z2_exact / n_rep));
  EXPECT_GE(covered_eiv, 0.85 * n_rep);
  EXPECT_LT(std::sqrt(z2_eiv / n_rep), 1.5);
  EXPECT_GT(std::sqrt(z2_exact / n_rep), std::sqrt(z2_eiv / n_rep));
}

// A positive parameter the data drive to 0 ends the effective-variance passes with a warning
// instead of failing the next pass on its starting value ("initial value of positive parameter
// n_v must be > 0"). The case: a default sweep's points.csv (11 cells, data/), whose f_v of
// Eq. 3.5 falls towards phi_m, so the fit takes n_v to exactly 0.
TEST(CalibrationFit, PositiveParameterDrivenToZeroIsAWarningNotAFailure)
{
  const std::vector<CalibrationPoint> points = read_csv(
      std::string(VISCOL_SOURCE_DIR) + "/tests/coupling/calibration/data/default_sweep_2026-12-21.csv");
  ASSERT_EQ(points.size(), 11u);
  const FitReport rep = fit_all(points);
  const auto& fv = rep.json["laws"]["eq3_5_fv"];
  EXPECT_EQ(fv["status"], "ok") << fv["message"];
  EXPECT_EQ(fv["parameters"]["n_v"]["value"].get<double>(), 0.0);
  bool warned = false;
  for (const auto& w : fv["warnings"])
    warned = warned || w.get<std::string>().find("n_v went to 0") != std::string::npos;
  EXPECT_TRUE(warned) << fv["warnings"].dump();
  // The level of the flat f_v: k_v near the points' mean tau_v / (eta_f gamma_dot).
  EXPECT_NEAR(fv["parameters"]["k_v"]["value"].get<double>(), 4.955, 0.01);
}
