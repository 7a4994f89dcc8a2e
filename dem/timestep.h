#pragma once
// Stable time step of the explicit integrator, from the smallest grain:
//  * Rayleigh time   t_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766)          (Li et al. 2005)
//  * Hertz contact   t_H = tau_c (m_eff^2 / (k_n^2 v))^{1/5}, tau_c = 3.2180655 (restitution.h),
//    for two smallest grains meeting at `impact_speed`
//  * lubrication     t_L = m_eff / (6 pi eta_f R_eff^2 / gap_min)          (relaxation time)
// dt_max = safety * min(t_R, t_H / 10, t_L): with safety 0.2, 0.2 t_R and 50 steps per contact.
// With dem/lubrication_integration = exact the pair damping is integrated exactly (lubrication.h)
// and t_L is left out of the minimum (still reported).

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
};

TimeStepEstimate estimate_time_step(const ContactModel& c, const Lubrication& l, double r_min,
                                    double rho, double impact_speed, double safety);

}  // namespace viscol::dem
