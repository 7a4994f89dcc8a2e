// Point table CSV round trip and errors; fit_all on a synthetic sweep; the plot-script smoke test.
#include "coupling/calibration/points.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "coupling/calibration/plots.h"
#include "coupling/calibration/points_hdf5.h"
#include "coupling/common/hdf5_table.h"

#include <sstream>
#include "coupling/common/parameters.h"
#include "synthetic.h"

using namespace viscol::calibration;
using namespace viscol::calibration::testing;

namespace
{
bool same(double a, double b)
{
  return (std::isnan(a) && std::isnan(b)) || a == b;
}

std::filesystem::path scratch(const std::string& name)
{
  const auto dir = std::filesystem::temp_directory_path() / ("viscol_calibration_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}
} // namespace

TEST(CalibrationPoints, CsvRoundTripIsExact)
{
  std::vector<CalibrationPoint> pts = synthetic_points(0.01, 7);
  pts[3].T_g = {}; // a missing value survives as missing
  pts[4].St = {HUGE_VAL, 0};
  const auto back = from_csv(to_csv(pts));
  ASSERT_EQ(back.size(), pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i)
  {
    EXPECT_TRUE(same(back[i].sigma, pts[i].sigma));
    EXPECT_TRUE(same(back[i].eta_f, pts[i].eta_f));
    EXPECT_TRUE(same(back[i].mu_eff.value, pts[i].mu_eff.value));
    EXPECT_TRUE(same(back[i].mu_eff.se, pts[i].mu_eff.se));
    EXPECT_TRUE(same(back[i].phi_NR.value, pts[i].phi_NR.value));
    EXPECT_TRUE(same(back[i].T_g.value, pts[i].T_g.value));
    EXPECT_TRUE(same(back[i].wall_time, pts[i].wall_time));
  }
  EXPECT_TRUE(std::isnan(back[3].T_g.value));
  EXPECT_TRUE(std::isnan(back[4].St.value)); // non-finite values are written as missing
  EXPECT_EQ(csv_header().substr(0, 40), "sigma[Pa],U_w[m/s],eta_f[Pa s],I_c[1],I_");
}

TEST(CalibrationPoints, NormalStressErrorIsTheWallsMissOfTheImposedSigma)
{
  CalibrationPoint p;
  EXPECT_TRUE(std::isnan(normal_stress_error(p)));
  p.sigma = 100;
  EXPECT_TRUE(std::isnan(normal_stress_error(p))); // no wall stress measured
  p.sigma_wall = {96.1, 1};
  EXPECT_NEAR(normal_stress_error(p), 0.039, 1e-12);
  p.sigma_wall = {62.4, 7};
  EXPECT_NEAR(normal_stress_error(p), 0.376, 1e-12);
  p.sigma_wall = {138, 7};
  EXPECT_NEAR(normal_stress_error(p), 0.38, 1e-12);
  p.sigma = 0;
  EXPECT_TRUE(std::isnan(normal_stress_error(p)));
}

TEST(CalibrationPoints, CsvReaderToleratesOrderCommentsAndUnknownColumns)
{
  const std::string text = "# a hand-written table\n"
                           "mu_eff[1], I_v, extra[m], I_c[1], sigma[Pa]\n"
                           "0.3, 1e-3, 5, 0.01, 100\n"
                           "\n"
                           "0.4, , 5, 0.1, 200\n";
  const auto pts = from_csv(text, "hand.csv");
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_EQ(pts[0].mu_eff.value, 0.3);
  EXPECT_EQ(pts[0].I_v.value, 1e-3);
  EXPECT_EQ(pts[1].sigma, 200);
  EXPECT_TRUE(std::isnan(pts[1].I_v.value));
  EXPECT_TRUE(std::isnan(pts[1].phi_s.value));
}

TEST(CalibrationPoints, CsvReaderRejectsWrongUnitsAndBadRows)
{
  try
  {
    from_csv("sigma[kPa],I_c[1]\n0.1,0.01\n", "bad.csv");
    FAIL() << "kPa accepted";
  }
  catch (const viscol::InputError& e)
  {
    EXPECT_NE(std::string(e.what()).find("bad.csv:1: column 'sigma' has unit [kPa], expected [Pa]"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(from_csv("I_c[1],I_v[1]\n0.1\n"), viscol::InputError);
  EXPECT_THROW(from_csv("I_c[1],I_v[1]\n0.1,abc\n"), viscol::InputError);
  EXPECT_THROW(read_csv("/nonexistent/points.csv"), viscol::InputError);
}

TEST(CalibrationPoints, FitAllRecoversThePaperLawFromASweep)
{
  const FitReport rep = fit_all(synthetic_points(0.01, 11));
  ASSERT_TRUE(rep.chosen_ok) << rep.json["chosen"].dump();
  const auto& ch = rep.json["chosen"];
  EXPECT_EQ(ch["mu_law"], "eq3_1a_mu");
  EXPECT_EQ(ch["phi_law"], "eq3_2_phi");
  // The names RheologyLaw reads, at the paper's values within two standard errors.
  const std::pair<const char*, double> expected[] = {
      {"mu_1c", 0.265}, {"mu_2c", 0.625}, {"I_c0", 0.35},   {"mu_3v", 1.1},
      {"I_v0", 0.05},   {"phi_m", 0.605}, {"beta_c", 0.25}, {"beta_v", 0.78}};
  for (const auto& [name, value] : expected)
  {
    const double v = ch["parameters"][name].get<double>(),
                 se = ch["standard_errors"][name].get<double>();
    EXPECT_GT(se, 0) << name;
    EXPECT_LT(std::abs(v - value), 2 * se) << name << " = " << v << " +- " << se;
  }
  EXPECT_NEAR(ch["validity"]["I_c_min"].get<double>(), 1e-3, 1e-12);
  EXPECT_EQ(ch["validity"]["I_v_max"].get<double>(),
            rep.json["data_range"]["I_v_max"].get<double>());
  // Every law appears; Jop only on dry points, Boyer only on I_c <= 0.01.
  EXPECT_EQ(rep.json["laws"].size(), n_laws);
  EXPECT_EQ(rep.json["laws"]["jop_mu"]["regime"], "dry");
  EXPECT_LE(rep.json["laws"]["jop_mu"]["validity"]["I_v_max"].get<double>(), 1e-3);
  EXPECT_LE(rep.json["laws"]["boyer_mu"]["validity"]["I_c_max"].get<double>(), 0.01);
  EXPECT_EQ(rep.json["laws"]["eq3_1b_mu"]["phi_m_from"], "eq3_2_phi");
  EXPECT_EQ(rep.json["laws"]["eq3_1a_mu"]["status"], "ok");
  EXPECT_LT(rep.json["laws"]["eq3_1a_mu"]["rmse"].get<double>(), 0.02);
  EXPECT_GT(rep.json["curves"].size(), 20u);
}

TEST(CalibrationPoints, FitAllSaysNotIdentifiableForDryOnlyData)
{
  std::vector<CalibrationPoint> dry;
  for (const CalibrationPoint& p : synthetic_points(0.01, 3))
    if (p.I_v.value == 0)
      dry.push_back(p);
  const FitReport rep = fit_all(dry);
  EXPECT_FALSE(rep.chosen_ok);
  EXPECT_EQ(rep.json["chosen"]["status"], "not identifiable");
  EXPECT_EQ(rep.json["laws"]["eq3_1a_mu"]["status"], "not identifiable");
  EXPECT_EQ(rep.json["laws"]["jop_mu"]["status"], "ok"); // the dry law is fine
  EXPECT_FALSE(rep.json["chosen"].contains("parameters"));
}

TEST(CalibrationPlots, ScriptWritesTheFigure4PngFromSyntheticData)
{
  if (std::system("/usr/bin/python3 -c 'import matplotlib, numpy' > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "/usr/bin/python3 cannot import matplotlib";
  const auto dir = scratch("plots");
  const auto pts = synthetic_points(0.01, 5);
  write_csv((dir / "points.csv").string(), pts);
  {
    std::ofstream f(dir / "report.json");
    f << fit_all(pts).json.dump(1);
  }
  const PlotResult r = make_calibration_plots(
      (dir / "points.csv").string(), (dir / "report.json").string(), (dir / "png").string());
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_TRUE(std::filesystem::file_size(dir / "png" / "fig04_dry_and_viscous.png") > 10000)
      << r.log;
  // Every figure is drawn when every column is present.
  for (const char* f : {"fig05_ge.png", "fig06_mu.png", "fig07_phi.png",
                        "fig08_mu_F_and_phi_collapse.png", "fig09_mu_vs_phi.png",
                        "fig11_stress_partition.png", "fig12_fabric.png", "fig14_temperature.png"})
    EXPECT_TRUE(std::filesystem::exists(dir / "png" / f)) << f << "\n" << r.log;
  EXPECT_EQ(r.files.size(), 9u) << r.log;
}

TEST(CalibrationPlots, MissingColumnsAreSkippedAndMissingPythonIsAClearMessage)
{
  if (std::system("/usr/bin/python3 -c 'import matplotlib, numpy' > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "/usr/bin/python3 cannot import matplotlib";
  const auto dir = scratch("plots_partial");
  std::vector<CalibrationPoint> pts = synthetic_points(0.01, 5);
  for (CalibrationPoint& p : pts)
    p.T_g = {}, p.Z_c = {};
  write_csv((dir / "points.csv").string(), pts);
  {
    std::ofstream f(dir / "report.json");
    f << fit_all(pts).json.dump();
  }
  const PlotResult r =
      make_calibration_plots((dir / "points.csv").string(), (dir / "report.json").string(),
                             (dir / "png").string(), {"fig12", "fig14"});
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_TRUE(r.files.empty()) << r.log;
  EXPECT_NE(r.log.find("skipped fig14"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("skipped fig12"), std::string::npos) << r.log;
  EXPECT_FALSE(std::filesystem::exists(dir / "png" / "fig14_temperature.png"));

  setenv("VISCOL_PYTHON", "/nonexistent/python3", 1);
  const PlotResult none = make_calibration_plots(
      (dir / "points.csv").string(), (dir / "report.json").string(), (dir / "png").string());
  unsetenv("VISCOL_PYTHON");
  EXPECT_FALSE(none.ok);
  EXPECT_NE(none.message.find("no python interpreter"), std::string::npos) << none.message;
}

TEST(CalibrationPoints, FreePhiMOfTheStressPartitionFindsTheDivergence)
{
  // The synthetic tau_v diverge at phi_m = 0.62, above Eq. 3.2's 0.605. phi_s is taken
  // noise-free here: the fit treats the inputs as exact (see docs/calibration.md).
  std::vector<CalibrationPoint> pts = synthetic_points(0.01, 11);
  for (CalibrationPoint& p : pts)
    p.phi_s.value = evaluate(LawId::eq3_2_phi, paper_parameters(LawId::eq3_2_phi),
                             {p.I_c.value, p.I_v.value, 0})
                        .value;
  FitAllOptions o;
  o.free_phi_m_eq3_5 = true;
  const FitReport free = fit_all(pts, o);
  const FitReport held = fit_all(pts);
  const auto& fv = free.json["laws"]["eq3_5_fv"];
  ASSERT_EQ(fv["status"], "ok") << fv["message"];
  EXPECT_EQ(fv["phi_m_from"], "fitted");
  const double phi_m = fv["parameters"]["phi_m"]["value"].get<double>();
  const double se = fv["parameters"]["phi_m"]["se"].get<double>();
  EXPECT_LT(std::abs(phi_m - 0.62), 2 * se) << phi_m << " +- " << se;
  EXPECT_LT(se, 0.002);
  EXPECT_LT(fv["rmse"].get<double>(), held.json["laws"]["eq3_5_fv"]["rmse"].get<double>());
}

TEST(CalibrationPoints, FitAllOnAnEmptyTableReportsEveryLawAsNotIdentifiable)
{
  const FitReport rep = fit_all({});
  EXPECT_FALSE(rep.chosen_ok);
  for (LawId id : all_laws())
    EXPECT_EQ(rep.json["laws"][law_info(id).name]["status"], "not identifiable") << law_info(id).name;
  EXPECT_EQ(rep.json["data_range"]["n_points"], 0);
  EXPECT_TRUE(rep.json["curves"].empty());
  EXPECT_NO_THROW(rep.json.dump());
}

TEST(CalibrationPoints, Hdf5TableHoldsTheCsvNumbersWithUnits)
{
  std::vector<CalibrationPoint> pts = synthetic_points(0.01, 5);
  pts[1].T_g = {};
  pts[2].steady = 0;
  pts[2].strain = 7.5;
  const auto dir = scratch("hdf5");
  const std::string file = (dir / "points.h5").string();
  write_points_hdf5(file, pts, "test table");
  const auto back = read_points_hdf5(file);
  ASSERT_EQ(back.size(), pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i)
  {
    EXPECT_TRUE(same(back[i].mu_eff.value, pts[i].mu_eff.value));
    EXPECT_TRUE(same(back[i].phi_s.se, pts[i].phi_s.se));
    EXPECT_TRUE(same(back[i].T_g.value, pts[i].T_g.value));
    EXPECT_TRUE(same(back[i].sigma, pts[i].sigma));
  }
  EXPECT_EQ(back[2].steady, 0);
  EXPECT_EQ(back[2].strain, 7.5);
  // Units as attributes (what h5dump -A or h5py shows), read back through the table reader.
  bool found_sigma = false;
  for (const viscol::TableColumn& c : viscol::read_hdf5_table(file, "points"))
    if (c.name == "sigma")
    {
      found_sigma = true;
      EXPECT_EQ(c.unit, "Pa");
      ASSERT_EQ(c.values.size(), back.size());
    }
  EXPECT_TRUE(found_sigma);
  EXPECT_THROW(viscol::read_hdf5_table(file, "no_such_group"), std::runtime_error);
  EXPECT_THROW(read_points_hdf5((dir / "missing.h5").string()), std::runtime_error);
  std::filesystem::remove_all(dir);
}
