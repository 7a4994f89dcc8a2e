// viscol calibrate on a table of points: fits, writes a rheology.json that the continuum side
// reads back, and recovers the parameters the points were made with.

#include "coupling/calibration/points.h"
#include "coupling/rheology/rheology_json.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sys/wait.h>

namespace fs = std::filesystem;

TEST(CalibrateCommand, FitsPointsFileAndWritesReadableRheology)
{
  const fs::path dir = fs::temp_directory_path() / ("viscol_calibrate_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // Points from the paper's law with 1 % noise, over the dry, transitional and viscous regimes.
  const auto law = viscol::rheology::RheologyLaw::paper_default();
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0, 0.01);
  std::vector<viscol::calibration::CalibrationPoint> points;
  for (double ratio : {0.0, 1e-3, 1e-2, 1e-1, 1.0, 10.0})
    for (double Ic : {1e-3, 3e-3, 1e-2, 3e-2, 0.1, 0.3})
    {
      viscol::calibration::CalibrationPoint p;
      p.sigma = 100;
      p.I_c = {Ic, 0.01 * Ic};
      const double Iv = ratio * Ic;
      p.I_v = {Iv, 0.01 * Iv};
      p.mu_eff = {law.mu(Ic, Iv).value * (1 + noise(rng)), 0.01 * law.mu(Ic, Iv).value};
      p.phi_s = {law.phi(Ic, Iv).value * (1 + 0.1 * noise(rng)), 0.001 * law.phi(Ic, Iv).value};
      points.push_back(p);
    }
  // A cell that did not carry its sigma to the walls (a granular gas: 62 Pa at 100 Pa) with a
  // wild mu_eff: left out of the fits, so the parameters below hold.
  viscol::calibration::CalibrationPoint gas = points.back();
  gas.U_w = 2.29;
  gas.sigma_wall = {62, 7};
  gas.mu_eff = {3.0, 0.03};
  points.push_back(gas);
  viscol::calibration::write_csv((dir / "points.csv").string(), points);
  const std::string cmd = std::string(VISCOL_BINARY) + " calibrate --set calibrate/points_file=" +
                          (dir / "points.csv").string() + " --set calibrate/plots=false --output " +
                          (dir / "out").string() + " > " + (dir / "log").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const auto record = viscol::rheology::read_rheology_file((dir / "out" / "rheology.json").string());
  const auto& p = record.law.parameters();
  EXPECT_NEAR(p.mu_1c, 0.265, 0.02);
  EXPECT_NEAR(p.mu_2c, 0.625, 0.06);
  EXPECT_NEAR(p.phi_m, 0.605, 0.003);
  EXPECT_NEAR(p.beta_c, 0.25, 0.05);
  EXPECT_GT(record.errors.at("mu_1c"), 0);
  EXPECT_TRUE(fs::exists(dir / "out" / "fit_report.json"));
  std::ifstream sf(dir / "out" / "summary.json");
  const auto summary = nlohmann::json::parse(sf);
  EXPECT_EQ(summary["results"]["n_points"], 37);
  EXPECT_EQ(summary["results"]["n_fitted"], 36);
  ASSERT_EQ(summary["results"]["not_fitted"].size(), 1u);
  EXPECT_EQ(summary["results"]["not_fitted"][0]["reason"], "normal stress error");
  EXPECT_NEAR(summary["results"]["not_fitted"][0]["normal_stress_error"].get<double>(), 0.38, 1e-12);
  EXPECT_DOUBLE_EQ(summary["results"]["not_fitted"][0]["controls"]["U_w"].get<double>(), 2.29);
  fs::remove_all(dir);
}

TEST(CalibrateCommand, BadPointsFileIsInputError)
{
  const fs::path dir = fs::temp_directory_path() / ("viscol_calibrate_bad_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "points.csv") << "I_c[Pa],mu_eff[1]\n0.1,0.3\n";
  const std::string cmd = std::string(VISCOL_BINARY) + " calibrate --set calibrate/points_file=" +
                          (dir / "points.csv").string() + " --output " + (dir / "out").string() +
                          " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_FALSE(fs::exists(dir / "out" / "summary.json"));
  fs::remove_all(dir);
}

TEST(CalibrateCommand, FitFalseWritesTheTableWithoutFittingTooFewPoints)
{
  const fs::path dir = fs::temp_directory_path() / ("viscol_calibrate_nofit_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "points.csv") << "I_c[1],I_v[1],mu_eff[1],phi_s[1]\n0.1,0,0.4,0.58\n0.2,0,0.45,0.57\n";
  const std::string base = std::string(VISCOL_BINARY) + " calibrate --set calibrate/points_file=" +
                           (dir / "points.csv").string() + " --set calibrate/plots=false";
  // Two points fit no law: with fitting, the run fails (the table is written first).
  int status = std::system((base + " --output " + (dir / "fit").string() + " > /dev/null 2>&1").c_str());
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_TRUE(fs::exists(dir / "fit" / "points.csv"));
  status = std::system((base + " --set calibrate/fit=false --output " + (dir / "nofit").string() +
                        " > /dev/null 2>&1").c_str());
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_TRUE(fs::exists(dir / "nofit" / "points.csv"));
  EXPECT_TRUE(fs::exists(dir / "nofit" / "points.h5"));
  EXPECT_FALSE(fs::exists(dir / "nofit" / "rheology.json"));
  EXPECT_FALSE(fs::exists(dir / "nofit" / "fit_report.json"));
  std::ifstream sf(dir / "nofit" / "summary.json");
  const auto summary = nlohmann::json::parse(sf);
  EXPECT_EQ(summary["results"]["n_points"], 2);
  EXPECT_EQ(summary["results"]["n_fittable"], 2);
  fs::remove_all(dir);
}
