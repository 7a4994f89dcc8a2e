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

// The plot script's inputs: points.csv and the fit_all report.json of pts, in dir.
void write_plot_inputs(const std::filesystem::path& dir, const std::vector<CalibrationPoint>& pts)
{
  write_csv((dir / "points.csv").string(), pts);
  std::ofstream f(dir / "report.json");
  f << fit_all(pts).json.dump(1);
}

bool has_matplotlib()
{
  return std::system("/usr/bin/python3 -c 'import matplotlib, numpy' > /dev/null 2>&1") == 0;
}

const std::vector<std::string> all_figures = {"fig04_dry_and_viscous.png",
                                              "fig05_ge.png",
                                              "fig06_mu.png",
                                              "fig07_phi.png",
                                              "fig08_mu_F_and_phi_collapse.png",
                                              "fig09_mu_vs_phi.png",
                                              "fig11_stress_partition.png",
                                              "fig12_fabric.png",
                                              "fig14_temperature.png"};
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
  if (!has_matplotlib())
    GTEST_SKIP() << "/usr/bin/python3 cannot import matplotlib";
  const auto dir = scratch("plots");
  write_plot_inputs(dir, synthetic_points(0.01, 5));
  const PlotResult r = make_calibration_plots(
      (dir / "points.csv").string(), (dir / "report.json").string(), (dir / "png").string());
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_TRUE(std::filesystem::file_size(dir / "png" / "fig04_dry_and_viscous.png") > 10000)
      << r.log;
  // Every figure is drawn when every column is present.
  for (const std::string& f : all_figures)
    EXPECT_TRUE(std::filesystem::exists(dir / "png" / f)) << f << "\n" << r.log;
  EXPECT_EQ(r.files.size(), 9u) << r.log;
  EXPECT_EQ(r.log.find("paper laws"), std::string::npos) << r.log; // only with paper_laws
}

TEST(CalibrationPlots, PaperLawsAreDrawnBesideTheFitsOnTheFiguresWithAPaperCurve)
{
  if (!has_matplotlib())
    GTEST_SKIP() << "/usr/bin/python3 cannot import matplotlib";
  const auto dir = scratch("plots_paper_laws");
  write_plot_inputs(dir, synthetic_points(0.01, 5));
  const PlotResult r =
      make_calibration_plots((dir / "points.csv").string(), (dir / "report.json").string(),
                             (dir / "png").string(), {}, /*paper_laws=*/true);
  ASSERT_TRUE(r.ok) << r.message;
  for (const std::string& f : all_figures)
    EXPECT_GT(std::filesystem::file_size(dir / "png" / f), 10000u) << f << "\n" << r.log;
  EXPECT_EQ(r.files.size(), 9u) << r.log;
  // Figs. 12 and 14 carry the paper's lines with or without the option.
  EXPECT_NE(r.log.find("calibration_plots: paper laws drawn on fig04, fig05, fig06, fig07, fig08, "
                       "fig09, fig11\n"),
            std::string::npos)
      << r.log;
}

TEST(CalibrationPlots, MissingColumnsAreSkippedAndMissingPythonIsAClearMessage)
{
  if (!has_matplotlib())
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

// The eleven cells of a demo's default sweep (FAM material):
// the dry mu_eff rises almost linearly to I_c 0.5, and fitted jointly with the lubricated
// cells Eq. 3.1a's saturation runs away (I_c0 ~ 4e6, mu_2c ~ 2e6).
const char* const demo_points_csv =
    "I_c[1],I_c_se[1],I_v[1],I_v_se[1],mu_eff[1],mu_eff_se[1],phi_s[1],phi_s_se[1]\n"
    "0.00968084,0.000145324,0.0193693,0.000290941,0.796161,0.0104128,0.504696,0.00154286\n"
    "0.0077441,0.000219282,0.0387138,0.00109636,1.02028,0.0129487,0.475536,0.000824459\n"
    "0.0288884,0.00106908,0,0,0.366404,0.00598346,0.600872,0.000544843\n"
    "0.0825881,0.00293452,0,0,0.391565,0.0105276,0.594741,0.000851713\n"
    "0.256849,0.00867836,0,0,0.491455,0.0109915,0.563636,0.00131313\n"
    "0.503414,0.0120379,0,0,0.588399,0.0137323,0.520183,0.00184207\n"
    "0.0558143,0.00148834,0.00932089,0.0002568,0.706061,0.00796511,0.53478,0.00137809\n"
    "0.088538,0.00252704,0.0176915,0.000576202,0.821135,0.00797385,0.508082,0.000620456\n"
    "0.176334,0.00620552,0.0268115,0.00120606,0.889961,0.0124677,0.486025,0.00036782\n"
    "0.0748486,0.00174503,0.0374091,0.000931066,1.00914,0.0125483,0.471559,0.00178108\n"
    "0.139284,0.00249054,0.0695127,0.00210663,1.16258,0.0123494,0.437642,0.00164176\n";

TEST(CalibrationPoints, RunawaySaturationOfTheJointFitFallsBackToTheDryFit)
{
  const std::vector<CalibrationPoint> pts = from_csv(demo_points_csv, "demo points");
  ASSERT_EQ(pts.size(), 11u);
  FitAllOptions joint;
  joint.inertial_part = FitAllOptions::InertialPart::joint;
  const FitReport j = fit_all(pts, joint);
  const auto& jl = j.json["laws"]["eq3_1a_mu"];
  ASSERT_EQ(jl["status"], "ok");
  EXPECT_GT(jl["parameters"]["I_c0"]["value"].get<double>(), 20 * 0.503414);  // the runaway
  EXPECT_EQ(jl["inertial_part"]["from"], "joint fit");

  const FitReport a = fit_all(pts);  // automatic
  const auto& al = a.json["laws"]["eq3_1a_mu"];
  const auto& jop = a.json["laws"]["jop_mu"]["parameters"];
  ASSERT_EQ(al["status"], "ok") << al.dump();
  EXPECT_EQ(al["inertial_part"]["from"], "jop_mu (dry cells)");
  const auto& p = al["parameters"];
  EXPECT_TRUE(p["mu_1c"]["fixed"].get<bool>());
  EXPECT_DOUBLE_EQ(p["mu_1c"]["value"].get<double>(), jop["mu_1c"]["value"].get<double>());
  EXPECT_DOUBLE_EQ(p["I_c0"]["value"].get<double>(), jop["I_c0"]["value"].get<double>());
  EXPECT_NEAR(p["mu_2c"]["value"].get<double>(),
              jop["mu_1c"]["value"].get<double>() + jop["delta_mu_c"]["value"].get<double>(), 1e-12);
  EXPECT_DOUBLE_EQ(p["I_c0"]["se"].get<double>(), jop["I_c0"]["se"].get<double>());
  // mu_2c = mu_1c + delta_mu_c: its se from the dry fit's covariance lies between that of
  // delta_mu_c alone and the sum of the two (they are anti-correlated, so nearer the first).
  const double se2 = p["mu_2c"]["se"].get<double>();
  EXPECT_GT(se2, 0.3 * jop["delta_mu_c"]["se"].get<double>());
  EXPECT_LT(se2, jop["delta_mu_c"]["se"].get<double>() + jop["mu_1c"]["se"].get<double>());
  // The dry fit saturates inside a few I_c_max (1.52 +- 1.0 on these points).
  EXPECT_NEAR(p["I_c0"]["value"].get<double>(), 1.52, 0.05);
  // The fluid part refitted, and the fit costs little against the runaway one.
  EXPECT_NEAR(p["mu_3v"]["value"].get<double>(), 0.956, 0.01);
  EXPECT_GT(p["mu_3v"]["se"].get<double>(), 0);
  EXPECT_LT(al["rmse"].get<double>(), 1.2 * jl["rmse"].get<double>());
  // The chosen law, and so rheology.json, carries the held values and their errors.
  ASSERT_TRUE(a.chosen_ok);
  EXPECT_DOUBLE_EQ(a.json["chosen"]["parameters"]["I_c0"].get<double>(),
                   p["I_c0"]["value"].get<double>());
  EXPECT_DOUBLE_EQ(a.json["chosen"]["standard_errors"]["mu_2c"].get<double>(), se2);
  EXPECT_EQ(a.json["chosen"]["inertial_part"]["from"], "jop_mu (dry cells)");

  // A hold of an inertial parameter keeps the joint fit (with that parameter held).
  FitAllOptions hold;
  hold.held = {"I_c0"};
  EXPECT_EQ(fit_all(pts, hold).json["laws"]["eq3_1a_mu"]["inertial_part"]["from"], "joint fit");
}

TEST(CalibrationPoints, SaturatingDataKeepTheJointFitAndDryFitIsAvailableOnRequest)
{
  const std::vector<CalibrationPoint> pts = synthetic_points(0.01, 11);
  const FitReport a = fit_all(pts);
  EXPECT_EQ(a.json["laws"]["eq3_1a_mu"]["inertial_part"]["from"], "joint fit");
  FitAllOptions o;
  o.inertial_part = FitAllOptions::InertialPart::dry_fit;
  const FitReport d = fit_all(pts, o);
  const auto& p = d.json["laws"]["eq3_1a_mu"]["parameters"];
  ASSERT_EQ(d.json["laws"]["eq3_1a_mu"]["status"], "ok");
  EXPECT_DOUBLE_EQ(p["I_c0"]["value"].get<double>(),
                   d.json["laws"]["jop_mu"]["parameters"]["I_c0"]["value"].get<double>());
  // The synthetic truth is one law: the fluid part refitted on the dry fit's inertial part
  // still finds mu_3v, I_v0 (truth: the paper's values) to 5 %. Not to two of their own se:
  // those are conditional on the held part, and the dry fit's points (I_v <= 1e-3) carry a
  // little of the fluid part (I_v0 came out 0.0522 +- 0.0009 with seed 11).
  for (const auto& [name, value] : {std::pair{"mu_3v", 1.1}, std::pair{"I_v0", 0.05}})
    EXPECT_NEAR(p[name]["value"].get<double>(), value, 0.05 * value) << name << " " << p[name].dump();
}
