#include "dem/timestep.h"

#include "dem/contact/restitution.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace viscol::dem
{
namespace
{
constexpr double hertz_tau_c = 3.21806546;  // dimensionless contact time (restitution.cc, alpha 0)
constexpr double hertz_steps_per_contact = 10;  // divided by `safety` (50 at safety 0.2)
}  // namespace

TimeStepEstimate estimate_time_step(const ContactModel& c, const Lubrication& l, double r_min,
                                    double rho, double v, double safety)
{
  TimeStepEstimate t;
  const double E = c.youngs_modulus, nu = c.poisson_ratio;
  const double G = E / (2 * (1 + nu));
  t.rayleigh = pi * r_min * std::sqrt(rho / G) / (0.1631 * nu + 0.8766);
  const double m = rho * 4.0 / 3.0 * pi * r_min * r_min * r_min;
  const double m_eff = 0.5 * m, R_eff = 0.5 * r_min;
  const double k_n = 4.0 / 3.0 * std::sqrt(R_eff) * effective_youngs_modulus(E, nu);
  t.hertz = hertz_tau_c * std::pow(m_eff * m_eff / (k_n * k_n * v), 0.2);
  t.lubrication = l.active() ? m_eff / (6 * pi * l.eta_f * R_eff * R_eff / l.gap_min)
                             : std::numeric_limits<double>::infinity();
  t.stable = t.rayleigh;
  t.limited_by = "rayleigh";
  if (t.hertz / hertz_steps_per_contact < t.stable)
  {
    t.stable = t.hertz / hertz_steps_per_contact;
    t.limited_by = "hertz";
  }
  t.integration = l.integration;
  if (l.integration == LubricationIntegration::automatic)
    t.integration = l.active() && t.lubrication < std::max(auto_exact_steps * safety, 1.0) * t.stable
                        ? LubricationIntegration::exact
                        : LubricationIntegration::explicit_forces;
  // Exactly integrated pair damping (lubrication.h) is unconditionally stable: t_L is reported
  // but does not limit the step.
  if (t.lubrication < t.stable && t.integration == LubricationIntegration::explicit_forces)
  {
    t.stable = t.lubrication;
    t.limited_by = "lubrication";
  }
  t.stable *= safety;
  return t;
}

}  // namespace viscol::dem
