#include "coupling/rheology/rheology_law.h"

#include "coupling/common/parameters.h"

#include <cmath>

namespace viscol::rheology
{
namespace
{
using calibration::LawId;

/// The registry's parameter vector of a law from named values. check_bounds: finite values and
/// positive ones where the registry fits the parameter as log(p) (the json reader checks the
/// paper laws' parameters itself, with their own rules, e.g. beta_c >= 0).
calibration::ParameterVector vector_of(LawId id, const std::map<std::string, double>& named,
                                       const char* role, bool check_bounds)
{
  const calibration::LawInfo& info = calibration::law_info(id);
  calibration::ParameterVector p{};
  for (std::size_t k = 0; k < info.n_parameters; ++k)
  {
    const calibration::ParameterInfo& pi = info.parameters[k];
    const auto it = named.find(pi.name);
    if (it == named.end())
      throw InputError(std::string(role) + " law " + info.name + ": parameter " + pi.name + " is missing");
    if (check_bounds && !std::isfinite(it->second))
      throw InputError(std::string(role) + " law " + info.name + ": parameter " + pi.name + " must be finite");
    if (check_bounds && pi.bound == calibration::Bound::positive && !(it->second > 0))
      throw InputError(std::string(role) + " law " + info.name + ": parameter " + pi.name + " must be positive");
    p[k] = it->second;
  }
  for (const auto& [name, value] : named)
  {
    bool known = false;
    for (std::size_t k = 0; k < info.n_parameters; ++k)
      known = known || name == info.parameters[k].name;
    if (!known)
      throw InputError(std::string(role) + " law " + info.name + ": unknown parameter " + name);
  }
  return p;
}

std::map<std::string, double> named_of(LawId id, const calibration::ParameterVector& p)
{
  const calibration::LawInfo& info = calibration::law_info(id);
  std::map<std::string, double> m;
  for (std::size_t k = 0; k < info.n_parameters; ++k)
    m[info.parameters[k].name] = p[k];
  return m;
}
}  // namespace

bool usable_mu_law(LawId id)
{
  return calibration::law_info(id).quantity == calibration::Quantity::mu_eff && id != LawId::eq3_5_mu;
}

bool usable_phi_law(LawId id) { return calibration::law_info(id).quantity == calibration::Quantity::phi_s; }

LawId companion_phi_law(LawId mu)
{
  switch (mu)
  {
    case LawId::jop_mu: return LawId::jop_phi;
    case LawId::boyer_mu: return LawId::boyer_phi;
    case LawId::trulsson_mu: return LawId::trulsson_phi;
    case LawId::tapia_mu: return LawId::tapia_phi;
    case LawId::ge_mu: return LawId::ge_phi;
    default: return LawId::eq3_2_phi;
  }
}

RheologyLaw RheologyLaw::paper_default() { return RheologyLaw(MuLaw::paper_3_1a, PaperParameters{}); }

RheologyLaw::RheologyLaw(MuLaw law, const PaperParameters& p, const ValidityRange& r)
    : mu_law(law), prm(p), range(r)
{
  if (law == MuLaw::registry)
    throw std::logic_error("RheologyLaw: use from_registry for registry laws");
  mu_id = law == MuLaw::paper_3_1b ? LawId::eq3_1b_mu : LawId::eq3_1a_mu;
  if (law == MuLaw::paper_3_1a)
    mu_p = vector_of(mu_id, {{"mu_1c", p.mu_1c}, {"mu_2c", p.mu_2c}, {"I_c0", p.I_c0},
                             {"mu_3v", p.mu_3v}, {"I_v0", p.I_v0}}, "friction", false);
  else if (law == MuLaw::paper_3_1b)
    mu_p = vector_of(mu_id, {{"mu_1c", p.mu_1c}, {"mu_2c", p.mu_2c}, {"I_c0", p.I_c0},
                             {"phi_m", p.phi_m}}, "friction", false);
  // coulomb: mu() and mu_parameters() use mu_1c alone; mu_p is not read.
  phi_p = vector_of(LawId::eq3_2_phi, {{"phi_m", p.phi_m}, {"beta_c", p.beta_c}, {"beta_v", p.beta_v}},
                    "solid-fraction", false);
}

RheologyLaw RheologyLaw::from_registry(LawId mu, const std::map<std::string, double>& mu_parameters,
                                       LawId phi, const std::map<std::string, double>& phi_parameters,
                                       const ValidityRange& r)
{
  if (!usable_mu_law(mu))
    throw InputError(std::string("law ") + calibration::law_info(mu).name +
                     " cannot drive a continuum solver (it needs a friction law of I_c, I_v with a yield stress)");
  if (!usable_phi_law(phi))
    throw InputError(std::string("law ") + calibration::law_info(phi).name + " is not a solid-fraction law");
  RheologyLaw law;
  law.mu_law = MuLaw::registry;
  law.range = r;
  law.mu_id = mu;
  law.phi_id = phi;
  law.mu_p = vector_of(mu, mu_parameters, "friction", true);
  law.phi_p = vector_of(phi, phi_parameters, "solid-fraction", true);
  const double mu0 = law.mu_static(), phi0 = law.phi_max();
  if (!(mu0 >= 0) || !std::isfinite(mu0))
    throw InputError(std::string("friction law ") + calibration::law_info(mu).name +
                     ": its static friction mu(0, 0) = " + std::to_string(mu0) + " must be >= 0");
  if (!(phi0 > 0 && phi0 < 1))
    throw InputError(std::string("solid-fraction law ") + calibration::law_info(phi).name +
                     ": phi(0, 0) = " + std::to_string(phi0) + " must lie in (0, 1)");
  return law;
}

ValueAndGradient RheologyLaw::mu(double Ic, double Iv) const
{
  if (mu_law == MuLaw::coulomb)
    return {prm.mu_1c, 0, 0};
  const calibration::LawValue v = calibration::evaluate(mu_id, mu_p, {Ic, Iv, 0.0});
  return {v.value, v.d_dIc, v.d_dIv};
}

ValueAndGradient RheologyLaw::phi(double Ic, double Iv) const
{
  const calibration::LawValue v = calibration::evaluate(phi_id, phi_p, {Ic, Iv, 0.0});
  return {v.value, v.d_dIc, v.d_dIv};
}

std::map<std::string, double> RheologyLaw::mu_parameters() const
{
  if (mu_law == MuLaw::coulomb)
    return {{"mu_1c", prm.mu_1c}};
  return named_of(mu_id, mu_p);
}

std::map<std::string, double> RheologyLaw::phi_parameters() const { return named_of(phi_id, phi_p); }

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
    case MuLaw::registry:
      return calibration::law_info(mu_id).name;
  }
  return "unknown";
}

}  // namespace viscol::rheology
