// The calibration ensemble's sampler: normal numbers from a seed, the multivariate normal of a
// covariance, the rejection of draws that make no law, and rheology.json's covariance block.
#include "coupling/common/parameters.h"
#include "coupling/rheology/law_sampler.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace viscol;
using namespace viscol::rheology;

namespace
{
// Moments of many draws: mean vector and covariance matrix (row-major).
void moments(const MultivariateNormal& mvn, std::uint64_t seed, int n, std::vector<double>& mean,
             std::vector<double>& cov)
{
  const std::size_t d = mvn.dimension();
  NormalSource source(seed);
  std::vector<std::vector<double>> x(n);
  mean.assign(d, 0.0);
  for (auto& xi : x)
  {
    xi = mvn.draw(source);
    for (std::size_t a = 0; a < d; ++a)
      mean[a] += xi[a] / n;
  }
  cov.assign(d * d, 0.0);
  for (const auto& xi : x)
    for (std::size_t a = 0; a < d; ++a)
      for (std::size_t b = 0; b < d; ++b)
        cov[a * d + b] += (xi[a] - mean[a]) * (xi[b] - mean[b]) / (n - 1);
}

// A record of the paper's Eq. 3.1a with a covariance of (mu_1c, mu_2c, I_c0) shaped like the
// demo's fit (mu_2c, I_c0 correlated 0.99) and an independent se of beta_c.
RheologyRecord record_with_covariance()
{
  RheologyRecord r;
  PaperParameters p;
  p.mu_1c = 0.35, p.mu_2c = 1.3, p.I_c0 = 1.5;
  r.law = RheologyLaw(MuLaw::paper_3_1a, p);
  const double s1 = 0.006, s2 = 0.5, s3 = 1.0, s4 = 0.05;
  r.covariance.names = {"mu_1c", "mu_2c", "I_c0", "beta_c"};
  r.covariance.matrix = {s1 * s1,          0.7 * s1 * s2,  0.7 * s1 * s3,  0,
                         0.7 * s1 * s2,    s2 * s2,        0.99 * s2 * s3, 0,
                         0.7 * s1 * s3,    0.99 * s2 * s3, s3 * s3,        0,
                         0,                0,              0,              s4 * s4};
  r.errors = {{"mu_1c", s1}, {"mu_2c", s2}, {"I_c0", s3}, {"beta_c", s4}};
  return r;
}
}  // namespace

TEST(LawSampler, NormalSourceIsStandardAndRepeatsWithItsSeed)
{
  NormalSource a(7), b(7), c(8);
  double sum = 0, sum2 = 0;
  const int n = 200000;
  bool differs = false;
  for (int i = 0; i < n; ++i)
  {
    const double x = a.next();
    EXPECT_EQ(x, b.next());
    differs = differs || x != c.next();
    sum += x, sum2 += x * x;
  }
  EXPECT_TRUE(differs);
  // se of the mean 1/sqrt(n) = 0.0022, of the variance sqrt(2/n) = 0.0032.
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.015);
}

TEST(LawSampler, DrawsHaveTheMeanAndCovarianceAsked)
{
  const std::vector<double> mu{0.35, 1.3, 1.5};
  const double s1 = 0.006, s2 = 0.5, s3 = 1.0;
  const std::vector<double> C{s1 * s1,       0.7 * s1 * s2,  0.7 * s1 * s3,
                              0.7 * s1 * s2, s2 * s2,        0.99 * s2 * s3,
                              0.7 * s1 * s3, 0.99 * s2 * s3, s3 * s3};
  const MultivariateNormal mvn(mu, C);
  EXPECT_EQ(mvn.factorisation(), "cholesky");
  std::vector<double> m, c;
  const int n = 100000;
  moments(mvn, 1, n, m, c);
  for (std::size_t a = 0; a < 3; ++a)
  {
    const double sa = std::sqrt(C[a * 4]);
    EXPECT_NEAR(m[a], mu[a], 5 * sa / std::sqrt(n)) << a;  // 5 standard errors of the mean
    for (std::size_t b = 0; b < 3; ++b)
    {
      // The standard error of a covariance is at most sqrt(2/n) sa sb = 0.0045 sa sb.
      const double sb = std::sqrt(C[b * 4]);
      EXPECT_NEAR(c[a * 3 + b], C[a * 3 + b], 0.02 * sa * sb) << a << "," << b;
    }
  }
  // The same seed, the same draws; another seed, others.
  NormalSource x(3), y(3), z(4);
  EXPECT_EQ(mvn.draw(x), mvn.draw(y));
  EXPECT_NE(mvn.draw(x), mvn.draw(z));
}

TEST(LawSampler, SemiDefiniteCovarianceFallsBackToTheEigendecomposition)
{
  // Rank 1: x1 = 2 x0 exactly.
  const MultivariateNormal mvn({1.0, 2.0}, {1.0, 2.0, 2.0, 4.0});
  EXPECT_NE(mvn.factorisation().find("eigendecomposition"), std::string::npos);
  NormalSource s(5);
  for (int i = 0; i < 100; ++i)
  {
    const auto x = mvn.draw(s);
    EXPECT_NEAR(x[1] - 2 * x[0], 0.0, 1e-12);
  }
  std::vector<double> m, c;
  moments(mvn, 2, 50000, m, c);
  EXPECT_NEAR(c[0], 1.0, 0.02);
  EXPECT_NEAR(c[3], 4.0, 0.08);
  EXPECT_THROW(MultivariateNormal({0.0, 0.0}, {1.0, 0.5, 0.4, 1.0}), std::invalid_argument);  // asymmetric
}

TEST(LawSampler, DistributionComesFromTheCovarianceOrTheErrors)
{
  const RheologyRecord r = record_with_covariance();
  const ParameterDistribution d = parameter_distribution(r);
  EXPECT_EQ(d.source, "covariance");
  ASSERT_EQ(d.names, (std::vector<std::string>{"mu_1c", "mu_2c", "I_c0", "beta_c"}));
  EXPECT_EQ(d.mean, (std::vector<double>{0.35, 1.3, 1.5, PaperParameters{}.beta_c}));
  EXPECT_EQ(d.covariance[1 * 4 + 2], 0.99 * 0.5 * 1.0);

  RheologyRecord e = r;
  e.covariance = {};
  e.errors["mu_3v"] = 0;  // exact: not drawn
  const ParameterDistribution de = parameter_distribution(e);
  EXPECT_EQ(de.source, "independent errors");
  EXPECT_EQ(de.names.size(), 4u);
  // The errors in name order (I_c0, beta_c, mu_1c, mu_2c), on the diagonal alone.
  ASSERT_EQ(de.names, (std::vector<std::string>{"I_c0", "beta_c", "mu_1c", "mu_2c"}));
  EXPECT_EQ(de.covariance[0], 1.0 * 1.0);
  EXPECT_EQ(de.covariance[2 * 4 + 2], 0.006 * 0.006);
  EXPECT_EQ(de.covariance[1], 0.0);
  EXPECT_EQ(de.mean[2], 0.35);

  EXPECT_TRUE(parameter_distribution(RheologyRecord{}).empty()) << "the paper's law has no errors";
  EXPECT_TRUE(draw_laws(RheologyRecord{}, 10, 1).members.empty());
}

TEST(LawSampler, EnsembleRepeatsWithItsSeedAndRejectsDrawsThatMakeNoLaw)
{
  const RheologyRecord r = record_with_covariance();
  const LawEnsemble a = draw_laws(r, 400, 11), b = draw_laws(r, 400, 11), c = draw_laws(r, 400, 12);
  ASSERT_EQ(a.members.size(), 400u);
  EXPECT_EQ(a.draws, b.draws);
  EXPECT_NE(a.draws, c.draws);
  EXPECT_EQ(a.factorisation, "cholesky");
  // Every member is a law: I_c0 > 0 and mu_2c >= mu_1c; its parameters are its draw.
  for (std::size_t i = 0; i < a.members.size(); ++i)
  {
    const PaperParameters& p = a.members[i].law.parameters();
    EXPECT_GT(p.I_c0, 0);
    EXPECT_GE(p.mu_2c, p.mu_1c);
    EXPECT_EQ(p.mu_1c, a.draws[i][0]);
    EXPECT_EQ(p.beta_c, a.draws[i][3]);
    EXPECT_EQ(p.mu_3v, PaperParameters{}.mu_3v) << "not drawn: kept";
  }
  // I_c0 = 1.5 +- 1.0 is negative with probability Phi(-1.5) = 0.0668; mu_2c < mu_1c (0.35)
  // needs mu_2c 1.9 se low, mostly with I_c0 < 0 as well (correlation 0.99).
  const double rate = double(a.n_rejected) / double(a.n_draws);
  EXPECT_EQ(a.n_draws, 400 + a.n_rejected);
  EXPECT_NEAR(rate, 0.0668, 0.025);
  // The reason is the file reader's message, naming the first check a draw fails (mu_2c's
  // comes before I_c0's).
  long counted = 0;
  for (const auto& [why, count] : a.rejected_because)
  {
    EXPECT_TRUE(why == "parameters/I_c0: I_c0 and I_v0 must be positive, mu_3v >= 0" ||
                why == "parameters/mu_2c: need 0 <= mu_1c <= mu_2c")
        << why;
    counted += count;
  }
  EXPECT_EQ(counted, a.n_rejected);

  // Mean and covariance of the accepted members: truncation shifts I_c0's mean up a little
  // (E[x | x > 0] - 1.5 = phi(1.5) / Phi(1.5) = 0.14 for a normal), mu_1c's hardly.
  double m0 = 0, m2 = 0;
  for (const auto& x : a.draws)
    m0 += x[0] / 400, m2 += x[2] / 400;
  EXPECT_NEAR(m0, 0.35, 0.0015);
  EXPECT_NEAR(m2, 1.5 + 0.14, 0.15);  // 3 standard errors of the mean of 400
}

TEST(LawSampler, AllRejectedEndsAtTheDrawLimit)
{
  // I_c0 = -5 +- 0.1 (a record built in code; a file with it would be refused): no draw makes a
  // law, so the ensemble stops after max_draw_factor x n draws with no member.
  RheologyRecord r;
  PaperParameters p;
  p.I_c0 = -5;
  r.law = RheologyLaw(MuLaw::paper_3_1a, p);
  r.errors = {{"I_c0", 0.1}};
  const LawEnsemble e = draw_laws(r, 5, 1);
  EXPECT_TRUE(e.members.empty());
  EXPECT_EQ(e.n_draws, max_draw_factor * 5);
  EXPECT_EQ(e.n_rejected, e.n_draws);
  ASSERT_EQ(e.rejected_because.size(), 1u);
  EXPECT_NE(e.rejected_because.begin()->first.find("parameters/I_c0"), std::string::npos)
      << e.rejected_because.begin()->first;
  // with_parameters checks as the file reader does, and names an unknown parameter.
  EXPECT_THROW(with_parameters(RheologyRecord{}, {"phi_m"}, {1.2}), InputError);
  EXPECT_THROW(with_parameters(RheologyRecord{}, {"no_such"}, {1.0}), InputError);
  EXPECT_EQ(with_parameters(RheologyRecord{}, {"beta_c"}, {0.3}).law.parameters().beta_c, 0.3);
}

TEST(RheologyJsonCovariance, RoundTripAndMalformedBlocks)
{
  const RheologyRecord r = record_with_covariance();
  const auto j = nlohmann::json::parse(to_json(r).dump());
  ASSERT_TRUE(j.contains("covariance"));
  const RheologyRecord back = rheology_from_json(j);
  EXPECT_EQ(back.covariance.names, r.covariance.names);
  EXPECT_EQ(back.covariance.matrix, r.covariance.matrix);

  const auto expect_error = [&](nlohmann::json bad, const std::string& key) {
    try
    {
      rheology_from_json(bad);
      ADD_FAILURE() << "accepted: " << bad["covariance"].dump();
    }
    catch (const InputError& e)
    {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  auto bad = j;
  bad["covariance"]["parameters"][0] = "mu_9";
  expect_error(bad, "covariance/parameters: mu_9");
  bad = j;
  bad["covariance"]["matrix"][0][1] = 1.0;
  expect_error(bad, "covariance/matrix: not symmetric");
  bad = j;
  bad["covariance"]["matrix"][3][3] = -1.0;
  expect_error(bad, "covariance/matrix: the variance of beta_c is negative");
  bad = j;
  bad["covariance"]["matrix"].erase(0);
  expect_error(bad, "covariance/matrix: must be 4 rows");
  bad = j;
  bad["covariance"]["parameters"][1] = "mu_1c";
  expect_error(bad, "listed twice");
  bad = j;
  bad["covariance"]["extra"] = 1;
  expect_error(bad, "covariance/extra: unknown key");
  bad = j;
  bad["covariance"]["matrix"][0][1] = bad["covariance"]["matrix"][1][0] = 1.0;  // |corr| > 1
  expect_error(bad, "exceeds 1");
}

TEST(RheologyJsonCovariance, PickedLawCarriesBothFitsCovariances)
{
  const auto j = nlohmann::json::parse(R"({"schema": "viscol.rheology/1", "law": "coulomb", "parameters": {"mu_1c": 0.4},
    "other_laws": {
      "jop_mu": {"status": "ok", "parameters": {"mu_1c": {"value": 0.3, "se": 0.01},
                 "delta_mu_c": {"value": 0.3, "se": 0.05}, "I_c0": {"value": 0.4, "se": 0.1}},
                 "covariance": {"parameters": ["mu_1c", "delta_mu_c", "I_c0"],
                                "matrix": [[1e-4, 2e-4, 0], [2e-4, 2.5e-3, 1e-3], [0, 1e-3, 1e-2]]}},
      "jop_phi": {"status": "ok", "parameters": {"phi_m": {"value": 0.6, "se": 0.001},
                  "beta_c": {"value": 0.3, "se": 0.02}},
                  "covariance": {"parameters": ["phi_m", "beta_c"], "matrix": [[1e-6, 1e-5], [1e-5, 4e-4]]}}}})");
  const RheologyRecord r = rheology_from_json(picked_law_json(j, "jop_mu", "test"));
  ASSERT_EQ(r.covariance.names, (std::vector<std::string>{"mu_1c", "delta_mu_c", "I_c0", "phi/phi_m", "phi/beta_c"}));
  EXPECT_EQ(r.covariance(1, 2), 1e-3);
  EXPECT_EQ(r.covariance(3, 4), 1e-5);
  EXPECT_EQ(r.covariance(0, 3), 0.0);
  const ParameterDistribution d = parameter_distribution(r);
  EXPECT_EQ(d.mean, (std::vector<double>{0.3, 0.3, 0.4, 0.6, 0.3}));
  const LawEnsemble e = draw_laws(r, 8, 1);
  ASSERT_EQ(e.members.size(), 8u);
  EXPECT_EQ(e.members[0].law.phi_parameters().at("beta_c"), e.draws[0][4]);
}
