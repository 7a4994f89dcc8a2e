// rheology.json: round trip, required parameters per law, clear errors on malformed records.
#include "coupling/common/parameters.h"
#include "coupling/rheology/rheology_json.h"

#include <cmath>

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

using namespace viscol;
using namespace viscol::rheology;

TEST(RheologyJson, RoundTripKeepsLawParametersErrorsAndRange)
{
  PaperParameters p;
  p.mu_1c = 0.3;
  p.mu_2c = 0.7;
  p.I_c0 = 0.4;
  p.mu_3v = 0.9;
  p.I_v0 = 0.03;
  RheologyRecord r;
  r.law = RheologyLaw(MuLaw::paper_3_1a, p, ValidityRange{1e-3, 0.5, 1e-5, 0.2});
  r.errors = {{"mu_1c", 0.01}, {"I_c0", 0.05}};
  r.source = "test";
  const auto path = (std::filesystem::temp_directory_path() / "viscol_rheology_test.json").string();
  write_rheology_file(path, r);
  const RheologyRecord back = read_rheology_file(path);
  std::remove(path.c_str());
  EXPECT_EQ(back.law.law(), MuLaw::paper_3_1a);
  EXPECT_EQ(back.law.parameters().mu_2c, 0.7);
  EXPECT_EQ(back.law.parameters().I_v0, 0.03);
  EXPECT_EQ(back.law.validity().Ic_max, 0.5);
  EXPECT_EQ(back.errors.at("I_c0"), 0.05);
  EXPECT_EQ(back.source, "test");
  for (const double Ic : {0.0, 0.01, 0.3})
    for (const double Iv : {0.0, 1e-3, 0.1})
      EXPECT_EQ(back.law.mu(Ic, Iv).value, r.law.mu(Ic, Iv).value);
}

TEST(RheologyJson, CoulombNeedsOnlyItsCoefficientAndPhiDefaultsToThePaper)
{
  const auto j = nlohmann::json::parse(
      R"({"schema": "viscol.rheology/1", "law": "coulomb", "parameters": {"mu_1c": 0.45}})");
  const RheologyRecord r = rheology_from_json(j);
  EXPECT_EQ(r.law.mu(0.2, 0.1).value, 0.45);
  EXPECT_EQ(r.law.parameters().phi_m, PaperParameters{}.phi_m);
}

TEST(RheologyJson, MalformedRecordsAreInputErrorsNamingTheKey)
{
  auto expect_error = [](const std::string& text, const std::string& key) {
    try
    {
      rheology_from_json(nlohmann::json::parse(text));
      ADD_FAILURE() << "accepted: " << text;
    }
    catch (const InputError& e)
    {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  expect_error(R"({"law": "coulomb", "parameters": {"mu_1c": 0.4}})", "schema");
  expect_error(R"({"schema": "viscol.rheology/1", "law": "jop", "parameters": {}})", "law");
  expect_error(R"({"schema": "viscol.rheology/1", "law": "paper_eq_3_1a", "parameters": {"mu_1c": 0.3}})",
               "required by law paper_eq_3_1a");
  expect_error(R"({"schema": "viscol.rheology/1", "law": "coulomb", "parameters": {"mu_1c": 0.3, "mu1": 2}})",
               "mu1");
  expect_error(R"({"schema": "viscol.rheology/1", "law": "coulomb", "parameters": {"mu_1c": "x"}})",
               "mu_1c");
  expect_error(R"({"schema": "viscol.rheology/1", "law": "coulomb", "parameters": {"mu_1c": 0.3},
                   "validity": {"Ic_min": 1, "Ic_max": 0.1}})",
               "validity");
  EXPECT_THROW(read_rheology_file("/nonexistent/rheology.json"), InputError);
}

TEST(RheologyLaw, PaperLawsAreTheHandFormulas)
{
  // Eq. 3.1a, 3.1b and 3.2 written out (the type evaluates them through the law registry).
  PaperParameters p;
  p.mu_1c = 0.3; p.mu_2c = 0.8; p.I_c0 = 0.2; p.mu_3v = 1.2; p.I_v0 = 0.04;
  p.phi_m = 0.61; p.beta_c = 0.3; p.beta_v = 1.5;
  const RheologyLaw a(MuLaw::paper_3_1a, p), b(MuLaw::paper_3_1b, p), c(MuLaw::coulomb, p);
  for (const double Ic : {0.0, 0.02, 0.4})
    for (const double Iv : {0.0, 1e-3, 0.05})
    {
      const double inertial = Ic > 0 ? (p.mu_2c - p.mu_1c) / (1 + p.I_c0 / Ic) : 0.0;
      const double viscous = Iv > 0 ? p.mu_3v / (1 + p.I_v0 / Iv) : 0.0;
      EXPECT_NEAR(a.mu(Ic, Iv).value, p.mu_1c + inertial + viscous, 1e-14);
      EXPECT_NEAR(b.mu(Ic, Iv).value, p.mu_1c + inertial + Iv + 2.5 * p.phi_m * std::sqrt(Iv), 1e-14);
      EXPECT_EQ(c.mu(Ic, Iv).value, p.mu_1c);
      const double phi = p.phi_m / ((1 + p.beta_c * Ic) * (1 + p.beta_v * std::pow(Iv, 0.5 + Ic)));
      EXPECT_NEAR(a.phi(Ic, Iv).value, phi, 1e-14);
    }
  EXPECT_EQ(a.mu_static(), 0.3);
  EXPECT_NEAR(a.phi_max(), 0.61, 1e-15);
  EXPECT_EQ(c.mu_parameters().size(), 1u);
}

namespace
{
// A rheology.json as viscol calibrate writes it: the chosen law plus other_laws with
// {value, se} per parameter and a status per law.
nlohmann::json calibrated_record()
{
  return nlohmann::json::parse(R"({
    "schema": "viscol.rheology/1", "law": "paper_eq_3_1a",
    "parameters": {"mu_1c": 0.35, "mu_2c": 1.2, "I_c0": 1.3, "mu_3v": 1.1, "I_v0": 0.03,
                   "phi_m": 0.614, "beta_c": 0.36, "beta_v": 1.86},
    "validity": {"Ic_min": 0.02, "Ic_max": 0.6, "Iv_min": 0, "Iv_max": 0.06}, "source": "sweep",
    "other_laws": {
      "jop_mu": {"status": "ok", "parameters": {"mu_1c": {"value": 0.335, "se": 0.015},
                 "delta_mu_c": {"value": 0.67, "se": 0.28}, "I_c0": {"value": 0.78, "se": 0.54}}},
      "jop_phi": {"status": "ok", "parameters": {"phi_m": {"value": 0.612, "se": 0.001},
                  "beta_c": {"value": 0.331, "se": 0.008}}},
      "trulsson_mu": {"status": "ok", "parameters": {"mu_1s": {"value": 0.275, "se": 0.015},
                      "mu_2s": {"value": 8.15, "se": 5.4}, "I_s0": {"value": 3.58, "se": 5.5},
                      "alpha_s": {"value": 0.0121, "se": 0.0019}}},
      "trulsson_phi": {"status": "ok", "parameters": {"phi_m": {"value": 0.642, "se": 0.007},
                       "beta_s1": {"value": 1.82, "se": 0.1}, "alpha_s": {"value": 0.0268, "se": 0.004}}},
      "boyer_mu": {"status": "not identifiable", "parameters": {}},
      "eq3_5_mu": {"status": "ok", "parameters": {}}}})");
}
}  // namespace

TEST(RheologyJson, PicksAFittedLawFromOtherLawsWithItsOwnPhiLaw)
{
  const nlohmann::json j = calibrated_record();
  const RheologyRecord r = rheology_from_json(picked_law_json(j, "trulsson_mu", "test.json"), "test.json");
  EXPECT_EQ(r.law.law(), MuLaw::registry);
  EXPECT_EQ(r.law.name(), "trulsson_mu");
  EXPECT_EQ(r.law.phi_law_id(), calibration::LawId::trulsson_phi);
  EXPECT_EQ(r.law.validity().Iv_max, 0.06);
  EXPECT_EQ(r.errors.at("mu_2s"), 5.4);
  EXPECT_EQ(r.errors.at("alpha_s"), 0.0019);      // the friction law's alpha_s
  EXPECT_EQ(r.errors.at("phi/alpha_s"), 0.004);   // the phi law's own
  // Trulsson (paper Table 1): mu = mu_1s + (mu_2s - mu_1s) / (1 + (I_s0 / I_s)^0.5), I_s = I_v + alpha_s I_c.
  for (const double Ic : {0.0, 0.05, 0.5})
    for (const double Iv : {0.0, 0.01})
    {
      const double Is = Iv + 0.0121 * Ic;
      const double mu = 0.275 + (Is > 0 ? (8.15 - 0.275) / (1 + std::sqrt(3.58 / Is)) : 0.0);
      EXPECT_NEAR(r.law.mu(Ic, Iv).value, mu, 1e-12) << Ic << " " << Iv;
    }
  EXPECT_NEAR(r.law.mu_static(), 0.275, 1e-15);
  EXPECT_NEAR(r.law.phi_max(), 0.642, 1e-12);
  // The record round-trips through rheology.json with phi_law and phi_parameters.
  const RheologyRecord back = rheology_from_json(nlohmann::json::parse(to_json(r).dump()));
  EXPECT_EQ(back.law.name(), "trulsson_mu");
  for (const double Ic : {0.01, 0.3})
  {
    EXPECT_EQ(back.law.mu(Ic, 0.02).value, r.law.mu(Ic, 0.02).value);
    EXPECT_EQ(back.law.phi(Ic, 0.02).value, r.law.phi(Ic, 0.02).value);
  }
  const RheologyRecord jop = rheology_from_json(picked_law_json(j, "jop_mu", "test.json"), "test.json");
  EXPECT_NEAR(jop.law.mu(0.78, 0).value, 0.335 + 0.67 / 2, 1e-12);
  EXPECT_NEAR(jop.law.phi(0.1, 0).value, 0.612 / (1 + 0.0331), 1e-12);
}

TEST(RheologyJson, PickingALawThatWasNotFittedOrHasNoYieldIsAnInputError)
{
  const nlohmann::json j = calibrated_record();
  const auto expect_error = [&](const std::string& pick, const std::string& text) {
    try
    {
      rheology_from_json(picked_law_json(j, pick, "test.json"), "test.json");
      ADD_FAILURE() << "accepted " << pick;
    }
    catch (const InputError& e)
    {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("collapse/rheology_law"), std::string::npos) << e.what();
    }
  };
  expect_error("boyer_mu", "not identifiable");
  expect_error("eq3_5_mu", "not a usable friction law");
  expect_error("ge_mu", "absent");
  expect_error("nonsense", "not a usable friction law");
  // A hand-written registry record needs its phi law and every parameter.
  EXPECT_THROW(rheology_from_json(nlohmann::json::parse(
                   R"({"schema": "viscol.rheology/1", "law": "jop_mu",
                       "parameters": {"mu_1c": 0.3, "delta_mu_c": 0.3, "I_c0": 0.3}})")),
               InputError);
  EXPECT_THROW(rheology_from_json(nlohmann::json::parse(
                   R"({"schema": "viscol.rheology/1", "law": "jop_mu",
                       "parameters": {"mu_1c": 0.3, "delta_mu_c": 0.3, "I_c0": -1},
                       "phi_law": "jop_phi", "phi_parameters": {"phi_m": 0.6, "beta_c": 0.3}})")),
               InputError);
}
