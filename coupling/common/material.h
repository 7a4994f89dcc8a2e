#pragma once
// The granular-fluid material, shared by the DEM and the continuum solvers (section `material`).
// Defaults: the fine aggregate mastic (FAM) of the paper's section 4.3.

#include "coupling/common/parameters.h"

namespace viscol
{
struct Material
{
  double d_min = 0.5e-3;      // m, smallest diameter (uniform distribution)
  double d_max = 1.5e-3;      // m, largest diameter
  double rho_p = 2650;        // kg/m^3, grain density
  double youngs_modulus = 29e9;  // Pa
  double poisson_ratio = 0.2;    // -
  double mu_p = 0.3;          // -, interparticle friction
  double restitution = 0.2;   // -, normal coefficient of restitution
  double eta_f = 0.12;        // Pa s, interstitial fluid viscosity (0: dry)

  double d_mean() const { return 0.5 * (d_min + d_max); }
  /// Throws InputError("material/key: why") for inconsistent values.
  void validate() const;

  static void declare(Parameters& prm, const std::string& section = "material");
  static Material parse(const Parameters& prm, const std::string& section = "material");
};

}  // namespace viscol
