#pragma once
// Restitution of the Hertz-Tsuji normal contact, derived from the two-sphere ODE itself.
//
// With x = d/X, tau = t v0/X, X = (m_eff v0^2/k_n)^{2/5}, the collision
//   m_eff d'' = -k_n d^{3/2} - alpha sqrt(m_eff k_n) d^{1/4} d'
// becomes x'' = -x^{3/2} - alpha x^{1/4} x', x(0) = 0, x'(0) = 1: the coefficient of restitution
// e = -x'(end) depends on alpha only (not on speed, size, mass or stiffness).
//
// End-of-contact rule (`clip_attractive`):
//  * false (default, the paper's form): the force is used as is, also when the damping part makes
//    it attractive near the end of the contact; the contact ends when the overlap returns to 0.
//  * true: the normal force is max(F_n, 0); once it reaches 0 the grains separate at constant
//    speed (the restitution is larger for the same alpha).
// Both rules are integrated with RK4 at a step of 1e-4 contact-time units (error < 1e-6 in e).

namespace viscol::dem
{
/// e(alpha) from the dimensionless ODE.
double restitution_from_alpha(double alpha, bool clip_attractive);
/// alpha(e) by bisection on restitution_from_alpha; throws std::invalid_argument when e is not
/// reachable under the rule (e outside (e_min, 1]).
double alpha_from_restitution(double e, bool clip_attractive);
/// Dimensionless undamped contact duration of the ODE (tau_c = 3.2181...), for tests and docs:
/// t_c = tau_c (m_eff^2 / (k_n^2 v0))^{1/5}.
double hertz_dimensionless_contact_time();

}  // namespace viscol::dem
