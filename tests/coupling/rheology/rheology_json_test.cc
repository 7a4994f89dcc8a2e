// rheology.json: round trip, required parameters per law, clear errors on malformed records.
#include "coupling/common/parameters.h"
#include "coupling/rheology/rheology_json.h"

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
