#include "coupling/rheology/rheology_law.h"

#include <cmath>

namespace viscol::rheology
{
namespace
{
// a/(1 + I0/I) = a I/(I + I0), written so that I = 0 is exact; derivative a I0/(I + I0)^2.
inline void saturating(double a, double I0, double I, double& value, double& derivative)
{
  const double s = I + I0;
  value = a * I / s;
  derivative = a * I0 / (s * s);
}
}  // namespace

RheologyLaw RheologyLaw::paper_default() { return RheologyLaw(MuLaw::paper_3_1a, PaperParameters{}); }

RheologyLaw::RheologyLaw(MuLaw law, const PaperParameters& p, const ValidityRange& r)
    : mu_law(law), prm(p), range(r)
{
}

ValueAndGradient RheologyLaw::mu(double Ic, double Iv) const
{
  ValueAndGradient out;
  out.value = prm.mu_1c;
  if (mu_law == MuLaw::coulomb)
    return out;
  double v, d;
  saturating(prm.mu_2c - prm.mu_1c, prm.I_c0, Ic, v, d);
  out.value += v;
  out.d_dIc = d;
  if (mu_law == MuLaw::paper_3_1a)
  {
    saturating(prm.mu_3v, prm.I_v0, Iv, v, d);
    out.value += v;
    out.d_dIv = d;
  }
  else  // paper_3_1b: I_v + 2.5 phi_m I_v^0.5 (Boyer et al. 2011 viscous part)
  {
    const double s = std::sqrt(Iv);
    out.value += Iv + 2.5 * prm.phi_m * s;
    out.d_dIv = 1 + (s > 0 ? 1.25 * prm.phi_m / s : HUGE_VAL);
  }
  return out;
}

ValueAndGradient RheologyLaw::phi(double Ic, double Iv) const
{
  // phi = phi_m / (A B), A = 1 + beta_c I_c, B = 1 + beta_v I_v^(0.5 + I_c)
  const double A = 1 + prm.beta_c * Ic;
  const double p = Iv > 0 ? std::pow(Iv, 0.5 + Ic) : 0.0;
  const double B = 1 + prm.beta_v * p;
  ValueAndGradient out;
  out.value = prm.phi_m / (A * B);
  const double dB_dIc = Iv > 0 ? prm.beta_v * p * std::log(Iv) : 0.0;
  const double dB_dIv = Iv > 0 ? prm.beta_v * (0.5 + Ic) * p / Iv : HUGE_VAL;
  out.d_dIc = -out.value * (prm.beta_c / A + dB_dIc / B);
  out.d_dIv = -out.value * dB_dIv / B;
  return out;
}

std::string RheologyLaw::name() const
{
  switch (mu_law)
  {
    case MuLaw::paper_3_1a:
      return "paper_eq_3_1a";
    case MuLaw::paper_3_1b:
      return "paper_eq_3_1b";
    case MuLaw::coulomb:
      return "coulomb";
  }
  return "unknown";
}

}  // namespace viscol::rheology
