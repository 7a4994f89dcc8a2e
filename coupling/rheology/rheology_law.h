#pragma once
// The visco-collisional rheology shared by the calibration and both continuum solvers:
// mu_eff(I_c, I_v) and phi_s(I_c, I_v), with derivatives and the calibrated validity range.
// Both sides read it only through this type (and rheology.json). The formulas live once, in the
// calibration's law registry (coupling/calibration/laws.h): this type holds a friction law and a
// solid-fraction law of that registry with their parameters and evaluates them there.
//
// I_c = gamma_dot d / sqrt(sigma / rho_p)   (paper Eq. 1.1a)
// I_v = eta_f gamma_dot / sigma              (paper Eq. 1.1b)

#include "coupling/calibration/laws.h"

#include <map>
#include <string>

namespace viscol::rheology
{
/// A value with its partial derivatives in I_c and I_v.
struct ValueAndGradient
{
  double value = 0, d_dIc = 0, d_dIv = 0;
};

/// The (I_c, I_v) box the calibration data covered.
struct ValidityRange
{
  double Ic_min = 0, Ic_max = 1e30, Iv_min = 0, Iv_max = 1e30;
  bool contains(double Ic, double Iv) const
  {
    return Ic >= Ic_min && Ic <= Ic_max && Iv >= Iv_min && Iv <= Iv_max;
  }
};

/// Friction laws mu_eff(I_c, I_v).
enum class MuLaw
{
  paper_3_1a,  // mu_1c + (mu_2c - mu_1c)/(1 + I_c0/I_c) + mu_3v/(1 + I_v0/I_v)       (Eq. 3.1a)
  paper_3_1b,  // mu_1c + (mu_2c - mu_1c)/(1 + I_c0/I_c) + I_v + 2.5 phi_m I_v^0.5     (Eq. 3.1b)
  coulomb,     // mu_1c (rate independent)
  registry     // any other friction law of the registry (Jop, Boyer, Trulsson, Tapia, Ge)
};

/// Parameters of the paper's laws; defaults are the paper's fit for its material (section 3).
struct PaperParameters
{
  double mu_1c = 0.265, mu_2c = 0.625, I_c0 = 0.35;  // inertial part (Jop-type)
  double mu_3v = 1.1, I_v0 = 0.05;                    // viscous part of Eq. 3.1a
  double phi_m = 0.605, beta_c = 0.25, beta_v = 0.78; // Eq. 3.2
};

/// Registry laws a continuum solver can use: friction laws of (I_c, I_v) alone with a yield
/// stress (every mu_eff law except Eq. 3.5b, which needs phi_s and has no static friction), and
/// the phi_s laws.
bool usable_mu_law(calibration::LawId id);
bool usable_phi_law(calibration::LawId id);
/// The phi_s law fitted with a friction law (jop_mu -> jop_phi, ..., eq3_1a_mu -> eq3_2_phi).
calibration::LawId companion_phi_law(calibration::LawId mu);

class RheologyLaw
{
public:
  /// The paper's Eq. 3.1a with Eq. 3.2 and its published parameters.
  static RheologyLaw paper_default();
  /// One of the paper's friction laws (or Coulomb) with Eq. 3.2.
  RheologyLaw(MuLaw law, const PaperParameters& p, const ValidityRange& range = {});
  /// Any usable pair of registry laws, parameters by their registry names (every one required,
  /// no others). Throws InputError naming the law and parameter otherwise.
  static RheologyLaw from_registry(calibration::LawId mu, const std::map<std::string, double>& mu_parameters,
                                   calibration::LawId phi, const std::map<std::string, double>& phi_parameters,
                                   const ValidityRange& range = {});

  /// mu_eff and its derivatives; I_c, I_v >= 0 (I = 0 gives the static limit).
  ValueAndGradient mu(double Ic, double Iv) const;
  /// phi_s and its derivatives; Eq. 3.2: phi_m / ((1 + beta_c I_c)(1 + beta_v I_v^(0.5 + I_c))).
  ValueAndGradient phi(double Ic, double Iv) const;
  /// The friction coefficient of a material at rest (I_c = I_v = 0).
  double mu_static() const { return mu(0, 0).value; }
  /// The solid fraction at rest (I_c = I_v = 0): phi_m of Eq. 3.2.
  double phi_max() const { return phi(0, 0).value; }

  MuLaw law() const { return mu_law; }
  /// The paper laws' parameters (for MuLaw::registry: the paper's values, unused).
  const PaperParameters& parameters() const { return prm; }
  calibration::LawId mu_law_id() const { return mu_id; }
  calibration::LawId phi_law_id() const { return phi_id; }
  /// Parameters by registry name (the paper laws' too, under Eq. 3.1a/3.1b/3.2's names).
  std::map<std::string, double> mu_parameters() const;
  std::map<std::string, double> phi_parameters() const;
  const ValidityRange& validity() const { return range; }
  /// "paper_eq_3_1a", "paper_eq_3_1b", "coulomb", or the registry name of the friction law.
  std::string name() const;

private:
  RheologyLaw() = default;
  MuLaw mu_law = MuLaw::paper_3_1a;
  PaperParameters prm;
  ValidityRange range;
  calibration::LawId mu_id = calibration::LawId::eq3_1a_mu, phi_id = calibration::LawId::eq3_2_phi;
  calibration::ParameterVector mu_p{}, phi_p{};
};

}  // namespace viscol::rheology
