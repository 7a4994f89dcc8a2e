#pragma once
// The calibration point table: one row per steady shear-cell run (controls and measured
// averages with standard errors), its CSV form, and fit_all(), which fits every law of laws.h
// to the table and returns a JSON report (parameters with standard errors, RMSE, R^2,
// residuals, validity range, the chosen law, and sampled fitted curves for the plot script).

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "coupling/calibration/fit.h"

namespace viscol::calibration
{
inline constexpr double missing = std::numeric_limits<double>::quiet_NaN();

/// A time average and its standard error (NaN where not measured).
struct Measured
{
  double value = missing, se = missing;
  bool has() const { return std::isfinite(value); }
};

/// One steady shear-cell run. Dimensionless unless stated.
struct CalibrationPoint
{
  // controls
  double sigma = missing; // normal stress on the free wall [Pa]
  double U_w = missing;   // wall velocity [m/s]
  double eta_f = missing; // fluid viscosity [Pa s]
  // measured in steady state
  Measured I_c, I_v;          // inertial and viscous numbers (paper Eq. 1.1)
  Measured mu_eff, phi_s;     // tau / sigma, bulk solid fraction
  Measured St, G, A;          // I_c^2 / I_v, Ge's G (Eq. 2.6) and A (Eq. 2.8)
  Measured tau_c, tau_v;      // contact and lubrication parts of the wall shear stress [Pa]
  Measured Z_c, phi_NR;       // coordination number, non-rattler solid fraction
  Measured T_g;               // granular temperature rho_p <(u - <u>)^2> [Pa]
  Measured tau, sigma_wall;   // wall shear and normal stress [Pa]
  Measured shear_rate;        // bulk shear rate from the velocity-profile fit [1/s]
  // run
  double steady = missing;    // 1: steady state detected, 0: not (the point is then not fitted)
  double strain = missing;    // total strain U_w t / h of the run
  double wall_time = missing; // wall-clock time of the run [s]
};

/// The table as named columns with units, in CSV order (value column, then "_se" column for
/// measured quantities): what the HDF5 table and the CSV both hold.
struct PointColumn
{
  std::string name, unit;
  std::vector<double> values;
};
std::vector<PointColumn> to_columns(const std::vector<CalibrationPoint>& points);

/// The CSV header: one column per control, value and standard error, as "name[unit]"
/// (e.g. "sigma[Pa]", "I_c[1]", "I_c_se[1]"), dimensionless columns with unit "1".
std::string csv_header();
/// Write the table as CSV (full precision, "nan" for missing values).
std::string to_csv(const std::vector<CalibrationPoint>& points);
void write_csv(const std::string& path, const std::vector<CalibrationPoint>& points);
/// Read a table written by to_csv or by hand: columns in any order, absent columns missing,
/// '#' comment lines and unknown columns ignored, empty cells missing. A known column with a
/// different unit, or a row with the wrong number of cells, throws InputError naming the file,
/// line and column.
std::vector<CalibrationPoint> from_csv(const std::string& text, const std::string& name = "points");
std::vector<CalibrationPoint> read_csv(const std::string& path);

/// |sigma_wall / sigma - 1|: how far the walls' mean normal stress is from the imposed one. A
/// cell in homogeneous steady shear carries its sigma to the walls (the default sweep's cells:
/// <= 4 %); one that is not (a granular gas: the FAM cell at I_c ~ 1 reads 62 Pa at 100 Pa and
/// its two walls' shear stresses differ by 97 %) misses it. NaN where either is missing.
double normal_stress_error(const CalibrationPoint& p);

struct FitAllOptions
{
  double dry_Iv_max = 1e-3;     // Jop row fitted to points with I_v <= this (paper Fig. 6a)
  double viscous_Ic_max = 0.01; // Boyer row fitted to points with I_c <= this (paper Fig. 4c,d)
  bool use_weights = true;      // weights 1/se^2 where every point of a fit has a se
  bool input_errors = true;     // effective variance from the se of I_c, I_v (and phi_s)
  bool with_residuals = true;
  /// Fit phi_m of the Eq. 3.5 laws instead of holding Eq. 3.2's (it starts above the largest
  /// phi_s of the data, and a step that crosses a data point is rejected by the minimiser).
  bool free_phi_m_eq3_5 = false;
  LawId chosen_mu = LawId::eq3_1a_mu; // eq3_1a_mu or eq3_1b_mu; phi is always eq3_2_phi
  int curve_samples = 60;             // points per sampled curve in the report
  /// Parameter names held at the paper's values in every law that has them (a dry-only sweep
  /// holds the viscous ones: mu_3v, I_v0, beta_v).
  std::vector<std::string> held;
  /// Eq. 3.1a/3.1b's inertial part mu_1c + (mu_2c - mu_1c) / (1 + I_c0 / I_c): fitted with the
  /// fluid part (joint), taken from the dry cells' Jop fit as the paper does (its section 3.3,
  /// Fig. 8a: mu_F = mu_eff - mu_inert), or automatic: joint, unless that fit fails or its
  /// saturation runs past the data (I_c0 > saturation_factor x the largest fitted I_c: then
  /// only (mu_2c - mu_1c) / I_c0 is set and both grow without bound), then the dry fit's.
  /// A hold (above) of mu_1c, mu_2c or I_c0 keeps the joint fit.
  enum class InertialPart { automatic, joint, dry_fit };
  InertialPart inertial_part = InertialPart::automatic;
  double saturation_factor = 20;
};

struct FitReport
{
  std::vector<FitResult> results; // registry order
  nlohmann::ordered_json json;
  bool chosen_ok = false; // the chosen mu and phi laws were both fitted
};

/// Fit every law to the points that carry its inputs and its measured quantity.
/// phi_m held by boyer_mu comes from boyer_phi's fit, that of eq3_1b and eq3_5_* from
/// eq3_2_phi's fit (the paper's phi_m where those fits fail).
FitReport fit_all(const std::vector<CalibrationPoint>& points, const FitAllOptions& options = {});

} // namespace viscol::calibration
