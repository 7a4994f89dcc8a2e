#pragma once
// The visco-collisional rheology shared by the calibration and both continuum solvers:
// mu_eff(I_c, I_v) and phi_s(I_c, I_v), with derivatives and the calibrated validity range.
// Both sides read it only through this type (and rheology.json); nobody copies the formulas.
//
// I_c = gamma_dot d / sqrt(sigma / rho_p)   (paper Eq. 1.1a)
// I_v = eta_f gamma_dot / sigma              (paper Eq. 1.1b)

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
  coulomb      // mu_1c (rate independent)
};

/// Parameters of the paper's laws; defaults are the paper's fit for its material (section 3).
struct PaperParameters
{
  double mu_1c = 0.265, mu_2c = 0.625, I_c0 = 0.35;  // inertial part (Jop-type)
  double mu_3v = 1.1, I_v0 = 0.05;                    // viscous part of Eq. 3.1a
  double phi_m = 0.605, beta_c = 0.25, beta_v = 0.78; // Eq. 3.2
};

class RheologyLaw
{
public:
  /// The paper's Eq. 3.1a with Eq. 3.2 and its published parameters.
  static RheologyLaw paper_default();
  RheologyLaw(MuLaw law, const PaperParameters& p, const ValidityRange& range = {});

  /// mu_eff and its derivatives; I_c, I_v >= 0 (I = 0 gives the static limit mu_1c).
  ValueAndGradient mu(double Ic, double Iv) const;
  /// phi_s = phi_m / ((1 + beta_c I_c)(1 + beta_v I_v^(0.5 + I_c)))   (Eq. 3.2)
  ValueAndGradient phi(double Ic, double Iv) const;
  /// The friction coefficient of a material at rest (I_c = I_v = 0).
  double mu_static() const { return mu(0, 0).value; }

  MuLaw law() const { return mu_law; }
  const PaperParameters& parameters() const { return prm; }
  const ValidityRange& validity() const { return range; }
  std::string name() const;

private:
  MuLaw mu_law;
  PaperParameters prm;
  ValidityRange range;
};

}  // namespace viscol::rheology
