#pragma once
// Stable time step of the explicit integrator, from the smallest grain:
//  * Rayleigh time   t_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766)          (Li et al. 2005)
//  * Hertz contact   t_H = tau_c (m_eff^2 / (k_n^2 v))^{1/5}, tau_c = 3.2180655 (restitution.h),
//    for two smallest grains meeting at `impact_speed`
//  * lubrication     t_L = m_eff / (6 pi eta_f R_eff^2 / gap_min)          (relaxation time)
// dt_max = safety * min(t_R, t_H / 10, t_L): with safety 0.2, 0.2 t_R and 50 steps per contact.
// With dem/lubrication_integration = exact the pair damping is integrated exactly (lubrication.h)
// and t_L is left out of the minimum (still reported).
// With `automatic` the scheme is chosen from the contact-limited step dt_c = safety x min(t_R,
// t_H / 10): exact when t_L < auto_exact_steps x dt_c, else explicit. The factor stands for the
// summed damping of a grain's ~30 lubricated neighbours: explicit runs blew up from dt ~ t_L / 17
// (t_L is 8-27 grain damping times, blow-ups at 1.6-4 of those; docs/stability.md), so explicit is
// kept only where the contact step is at most t_L / 30 (and t_L is above the unit-safety contact
// limit, which matters only for safety < 1/30). Either way t_L does not limit the step.

#include "dem/contact/hertz_mindlin.h"
#include "dem/contact/lubrication.h"

#include <string>

namespace viscol::dem
{
struct TimeStepEstimate
{
  double rayleigh = 0, hertz = 0, lubrication = 0;  // s; lubrication: infinity when dry
  double stable = 0;                                // s, dt_max
  std::string limited_by;                           // "rayleigh" | "hertz" | "lubrication"
  // The scheme the step is for: the given one, or what `automatic` resolves to (explicit when dry).
  LubricationIntegration integration = LubricationIntegration::explicit_forces;
};

/// automatic: exact when t_L < auto_exact_steps x the contact-limited step.
inline constexpr double auto_exact_steps = 30;

TimeStepEstimate estimate_time_step(const ContactModel& c, const Lubrication& l, double r_min,
                                    double rho, double impact_speed, double safety);

}  // namespace viscol::dem
