// Calibration laws: analytic derivatives against central finite differences, the limits
// I -> 0 and I -> infinity, and agreement with the shared RheologyLaw type.
#include "coupling/calibration/laws.h"

#include <gtest/gtest.h>

#include <cmath>

#include "coupling/calibration/fit.h"
#include "coupling/common/parameters.h"
#include "coupling/rheology/rheology_law.h"

using namespace viscol::calibration;

namespace
{
// Interior test points: (I_c, I_v, phi) with phi below phi_m for the Eq. 3.5 laws.
const LawInputs samples[] = {{0.01, 1e-3, 0.58},
                             {0.2, 0.05, 0.55},
                             {0.003, 0.3, 0.5},
                             {0.45, 1e-5, 0.52},
                             {0.05, 0.8, 0.45}};

// Central difference with a relative step; returns the derivative of f at v.
template <class F>
double central(F f, double v)
{
  const double h = 1e-6 * std::max(std::abs(v), 1e-3);
  return (f(v + h) - f(v - h)) / (2 * h);
}

void expect_close(double analytic, double numeric, const std::string& what)
{
  EXPECT_NEAR(analytic, numeric, 2e-6 * std::max(1.0, std::abs(numeric))) << what;
}
} // namespace

TEST(CalibrationLaws, ParameterDerivativesMatchFiniteDifferences)
{
  for (LawId id : all_laws())
  {
    const LawInfo& info = law_info(id);
    const ParameterVector p0 = paper_parameters(id);
    for (const LawInputs& x : samples)
    {
      const LawValue v = evaluate(id, p0, x);
      ASSERT_TRUE(std::isfinite(v.value)) << info.name;
      for (std::size_t k = 0; k < info.n_parameters; ++k)
      {
        const double num = central(
            [&](double pk)
            {
              ParameterVector p = p0;
              p[k] = pk;
              return evaluate(id, p, x).value;
            },
            p0[k]);
        expect_close(v.d_dp[k], num, std::string(info.name) + " d/d" + info.parameters[k].name);
      }
    }
  }
}

TEST(CalibrationLaws, InputDerivativesMatchFiniteDifferences)
{
  for (LawId id : all_laws())
  {
    const LawInfo& info = law_info(id);
    const ParameterVector p = paper_parameters(id);
    for (const LawInputs& x : samples)
    {
      const LawValue v = evaluate(id, p, x);
      const double dIc = central(
          [&](double t) {
            return evaluate(id, p, {t, x.Iv, x.phi}).value;
          },
          x.Ic);
      const double dIv = central(
          [&](double t) {
            return evaluate(id, p, {x.Ic, t, x.phi}).value;
          },
          x.Iv);
      const double dphi = central(
          [&](double t) {
            return evaluate(id, p, {x.Ic, x.Iv, t}).value;
          },
          x.phi);
      expect_close(v.d_dIc, dIc, std::string(info.name) + " d/dI_c");
      expect_close(v.d_dIv, dIv, std::string(info.name) + " d/dI_v");
      expect_close(v.d_dphi, dphi, std::string(info.name) + " d/dphi");
    }
  }
}

TEST(CalibrationLaws, LambdaStokesLimitsAndSeriesJoin)
{
  double lam, dlam;
  lambda_st(0.0, lam, dlam); // St -> infinity (dry)
  EXPECT_DOUBLE_EQ(lam, 1.0 / 9);
  EXPECT_DOUBLE_EQ(dlam, -1.0 / 54);
  lambda_st(HUGE_VAL, lam, dlam); // St -> 0 (viscous)
  EXPECT_DOUBLE_EQ(lam, 1.0 / 18);
  lambda_st(1e4, lam, dlam);
  EXPECT_NEAR(lam, 1e4 / (18 * (1e4 - 1)), 1e-15);
  // Direct formula from the paper at St = 3.6 (x = 5).
  const double St = 3.6, e = 1 - std::exp(-18 / St);
  lambda_st(18 / St, lam, dlam);
  EXPECT_NEAR(lam, e / (18 - St * e), 1e-15);
  // The series (x < 0.05) and the closed form join continuously, value and slope.
  double l1, d1, l2, d2;
  lambda_st(0.05 * (1 - 1e-12), l1, d1);
  lambda_st(0.05, l2, d2);
  EXPECT_NEAR(l1, l2, 1e-13);
  EXPECT_NEAR(d1, d2, 1e-11);
  // Its derivative against finite differences over the whole range.
  for (double x : {1e-3, 0.049, 0.051, 0.3, 2.0, 30.0})
  {
    lambda_st(x, lam, dlam);
    const double num = central(
        [](double t)
        {
          double a, b;
          lambda_st(t, a, b);
          return a;
        },
        x);
    EXPECT_NEAR(dlam, num, 1e-8) << x;
  }
}

TEST(CalibrationLaws, GeNumberLimits)
{
  double G, a, b;
  ge_number(0.1, 0.0, G, a, b); // dry: G = 12 I_c^2 / 9
  EXPECT_NEAR(G, 12 * 0.01 / 9, 1e-15);
  ge_number(0.0, 0.2, G, a, b); // no inertia: G = 12 I_v
  EXPECT_NEAR(G, 2.4, 1e-15);
  EXPECT_NEAR(ge_factor_A(4, 3, 41, 0.1, 0.0), 1.0, 1e-15); // inertial limit a_v - delta_a
  EXPECT_NEAR(ge_factor_A(4, 3, 41, 0.0, 0.1), 4.0, 1e-15); // viscous limit a_v
}

TEST(CalibrationLaws, LimitsAtZeroAndInfinity)
{
  const double big = 1e12;
  auto at = [](LawId id, double Ic, double Iv, double phi = 0) {
    return evaluate(id, paper_parameters(id), {Ic, Iv, phi}).value;
  };
  // I -> 0: the quasi-static values.
  EXPECT_DOUBLE_EQ(at(LawId::jop_mu, 0, 0), 0.265);
  EXPECT_DOUBLE_EQ(at(LawId::jop_phi, 0, 0), 0.605);
  EXPECT_DOUBLE_EQ(at(LawId::boyer_mu, 0, 0), 0.265);
  EXPECT_DOUBLE_EQ(at(LawId::boyer_phi, 0, 0), 0.605);
  EXPECT_DOUBLE_EQ(at(LawId::trulsson_mu, 0, 0), 0.265);
  EXPECT_DOUBLE_EQ(at(LawId::trulsson_phi, 0, 0), 0.605);
  EXPECT_DOUBLE_EQ(at(LawId::tapia_mu, 0, 0), 0.265);
  EXPECT_DOUBLE_EQ(at(LawId::tapia_phi, 0, 0), 0.605);
  EXPECT_DOUBLE_EQ(at(LawId::ge_mu, 0, 0), 0.265);
  EXPECT_DOUBLE_EQ(at(LawId::ge_phi, 0, 0), 0.605);
  EXPECT_DOUBLE_EQ(at(LawId::eq3_1a_mu, 0, 0), 0.265);
  EXPECT_DOUBLE_EQ(at(LawId::eq3_1b_mu, 0, 0), 0.265);
  EXPECT_DOUBLE_EQ(at(LawId::eq3_2_phi, 0, 0), 0.605);
  EXPECT_DOUBLE_EQ(at(LawId::eq3_5_fc, 0, 0, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(at(LawId::eq3_5_mu, 0, 0, 0.5), 0.0);
  // I -> infinity: plateaus, or the asymptotic growth of the viscous terms.
  EXPECT_NEAR(at(LawId::jop_mu, big, 0), 0.625, 1e-9);
  EXPECT_NEAR(at(LawId::jop_phi, big, 0), 0.0, 1e-9);
  EXPECT_NEAR(at(LawId::boyer_mu, 0, big) / big, 1.0, 1e-5); // mu ~ I_v
  EXPECT_NEAR(at(LawId::boyer_phi, 0, big), 0.0, 1e-5);
  EXPECT_NEAR(at(LawId::trulsson_mu, 0, big), 2.2, 1e-5);
  EXPECT_NEAR(at(LawId::trulsson_mu, big, 0), 2.2, 1e-5);
  EXPECT_NEAR(at(LawId::eq3_1a_mu, big, big), 0.625 + 1.1, 1e-9);
  EXPECT_NEAR(at(LawId::eq3_1b_mu, big, 0), 0.625, 1e-9);
  EXPECT_NEAR(at(LawId::eq3_2_phi, 0, big), 0.0, 1e-5);
  EXPECT_NEAR(at(LawId::eq3_2_phi, big, 0), 0.0, 1e-9);
  // mu_c (1 + A G^0.5) ~ mu_c a_v (12 I_v)^0.5 in the viscous limit.
  EXPECT_NEAR(at(LawId::ge_mu, 0, big) / std::sqrt(12 * big), 0.265 * 4.0, 1e-5);
  // Eq. 3.5 f_c, f_v diverge at phi_m and are finite at phi = 0.
  EXPECT_GT(at(LawId::eq3_5_fv, 0, 0, 0.605 - 1e-9), 1e15);
  EXPECT_NEAR(at(LawId::eq3_5_fv, 0, 0, 0.0), (1.0 / 15) / (0.605 * 0.605), 1e-12);
  EXPECT_FALSE(std::isfinite(at(LawId::eq3_5_fv, 0, 0, 0.61)));
}

TEST(CalibrationLaws, AgreeWithRheologyLaw)
{
  using viscol::rheology::MuLaw;
  using viscol::rheology::PaperParameters;
  using viscol::rheology::RheologyLaw;
  const PaperParameters pp{0.3, 0.7, 0.2, 0.9, 0.04, 0.6, 0.3, 0.7};
  const RheologyLaw a(MuLaw::paper_3_1a, pp), b(MuLaw::paper_3_1b, pp);
  const ParameterVector pa{pp.mu_1c, pp.mu_2c, pp.I_c0, pp.mu_3v, pp.I_v0};
  const ParameterVector pb{pp.mu_1c, pp.mu_2c, pp.I_c0, pp.phi_m};
  const ParameterVector pphi{pp.phi_m, pp.beta_c, pp.beta_v};
  for (const LawInputs& x : samples)
  {
    EXPECT_NEAR(evaluate(LawId::eq3_1a_mu, pa, x).value, a.mu(x.Ic, x.Iv).value, 1e-14);
    EXPECT_NEAR(evaluate(LawId::eq3_1a_mu, pa, x).d_dIv, a.mu(x.Ic, x.Iv).d_dIv, 1e-12);
    EXPECT_NEAR(evaluate(LawId::eq3_1b_mu, pb, x).value, b.mu(x.Ic, x.Iv).value, 1e-14);
    EXPECT_NEAR(evaluate(LawId::eq3_2_phi, pphi, x).value, a.phi(x.Ic, x.Iv).value, 1e-14);
    EXPECT_NEAR(evaluate(LawId::eq3_2_phi, pphi, x).d_dIc, a.phi(x.Ic, x.Iv).d_dIc, 1e-12);
  }
}

TEST(CalibrationLaws, RegistryNamesAndLookup)
{
  EXPECT_EQ(law_from_name("eq3_1a_mu"), LawId::eq3_1a_mu);
  EXPECT_THROW(law_from_name("nope"), viscol::InputError);
  // The names RheologyLaw reads from rheology.json.
  for (const char* n : {"mu_1c", "mu_2c", "I_c0", "mu_3v", "I_v0"})
    EXPECT_NO_THROW(parameter_index(LawId::eq3_1a_mu, n)) << n;
  for (const char* n : {"phi_m", "beta_c", "beta_v"})
    EXPECT_NO_THROW(parameter_index(LawId::eq3_2_phi, n)) << n;
  for (std::size_t i = 0; i < n_laws; ++i)
    EXPECT_EQ(static_cast<std::size_t>(all_laws()[i]), i);
}

TEST(CalibrationLaws, LawTableListsEveryLawWithItsParameters)
{
  const auto t = law_table_json();
  ASSERT_EQ(t.size(), n_laws);
  EXPECT_EQ(t[10]["name"], "eq3_1a_mu");
  EXPECT_EQ(t[10]["parameters"].size(), 5u);
  EXPECT_EQ(t[10]["parameters"][3]["name"], "mu_3v");
  EXPECT_DOUBLE_EQ(t[10]["parameters"][3]["paper_value"].get<double>(), 1.1);
  EXPECT_EQ(t[0]["fitted_to"], "dry points");
  EXPECT_EQ(t[2]["parameters"][3]["fixed_by_default"], true); // Boyer's phi_m
}
