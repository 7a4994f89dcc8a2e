#include "coupling/common/material.h"

#include <string>

namespace viscol
{
void Material::validate() const
{
  if (!(d_min > 0 && d_max >= d_min))
    throw InputError("material/d_max: must be >= material/d_min > 0");
}

void Material::declare(Parameters& prm, const std::string& s)
{
  prm.declare(s + "/d_min", "0.5e-3", Pattern::real(1e-6, 1), "m",
              "Smallest grain diameter (diameters uniform in [d_min, d_max])");
  prm.declare(s + "/d_max", "1.5e-3", Pattern::real(1e-6, 1), "m", "Largest grain diameter");
  prm.declare(s + "/rho_p", "2650", Pattern::real(1, 1e5), "kg/m^3", "Grain density");
  prm.declare(s + "/youngs_modulus", "29e9", Pattern::real(1e3, 1e13), "Pa",
              "Young's modulus of the grains (softened values are standard; kappa is reported)");
  prm.declare(s + "/poisson_ratio", "0.2", Pattern::real(0, 0.49), "-", "Poisson ratio of the grains");
  prm.declare(s + "/mu_p", "0.3", Pattern::real(0, 10), "-", "Interparticle friction coefficient");
  prm.declare(s + "/restitution", "0.2", Pattern::real(0.01, 1), "-",
              "Normal coefficient of restitution of a dry binary collision");
  prm.declare(s + "/eta_f", "0.12", Pattern::real(0, 1e3), "Pa s",
              "Interstitial fluid viscosity (0: dry grains, no lubrication)");
  prm.add_check([s](const Parameters& p) { parse(p, s).validate(); });
}

Material Material::parse(const Parameters& prm, const std::string& s)
{
  Material m;
  m.d_min = prm.get_double(s + "/d_min");
  m.d_max = prm.get_double(s + "/d_max");
  m.rho_p = prm.get_double(s + "/rho_p");
  m.youngs_modulus = prm.get_double(s + "/youngs_modulus");
  m.poisson_ratio = prm.get_double(s + "/poisson_ratio");
  m.mu_p = prm.get_double(s + "/mu_p");
  m.restitution = prm.get_double(s + "/restitution");
  m.eta_f = prm.get_double(s + "/eta_f");
  return m;
}

}  // namespace viscol
