#pragma once
// Lubrication between two grains (paper Eq. 2.2, 2.3 and 2.5; Goldman, Cox & Brenner 1967,
// Pitois et al. 2000), acting between surfaces closer than gap_max, with or without contact:
//   F_n = 6 pi eta_f R_eff^2 G_f^2 v_n / gap
//   F_t = 6 pi eta_f R_eff v_t [8/15 ln(R_eff/gap) + 0.9588]
//   G_f = 1 - (1 + V / (pi R_eff gap^2))^{-1/2},   V = [gap_max / (1 + theta_c/2)]^3
// gap = max(surface gap, gap_min) (also for overlapping grains); zero for gap >= gap_max.
// The forces oppose the relative motion: on i, F = -c_n (v_ij.n) n - c_t v_t.
// The bracket of F_t is clamped at 0 (it would turn negative only for gap > 6 R_eff).

#include <algorithm>
#include <cmath>

namespace viscol::dem
{
inline constexpr double pi = 3.14159265358979323846;
/// Tangential lubrication constant of Eq. 2.3 (Goldman, Cox & Brenner 1967).
inline constexpr double lubrication_tangential_constant = 0.9588;
inline constexpr double lubrication_log_factor = 8.0 / 15.0;

struct Lubrication
{
  double eta_f = 0;      // Pa s; 0 switches lubrication off
  double gap_min = 0;    // m, roughness cut-off
  double gap_max = 0;    // m, rupture distance
  double theta_c = 0.5;  // rad, contact angle in V
  bool use_G_f = true;   // false: G_f = 1 (as in Trulsson et al. 2012)

  bool active() const { return eta_f > 0; }
  double volume() const { return std::pow(gap_max / (1.0 + 0.5 * theta_c), 3); }
  void validate() const;  // throws std::invalid_argument naming the field
};

/// The two drag coefficients of one pair at one gap: F_n = -normal * v_n, F_t = -tangential * v_t.
struct LubricationCoefficients
{
  double normal = 0;      // N s/m
  double tangential = 0;  // N s/m
};

/// G_f of Eq. 2.5.
inline double lubrication_G_f(double R_eff, double gap, double V)
{
  return 1.0 - 1.0 / std::sqrt(1.0 + V / (pi * R_eff * gap * gap));
}

/// Coefficients for surface gap `surface_gap` (negative when overlapping). `V` = volume().
/// Returns zeros for surface_gap >= gap_max.
inline LubricationCoefficients lubrication_coefficients(const Lubrication& l, double V,
                                                        double R_eff, double surface_gap)
{
  LubricationCoefficients c;
  if (surface_gap >= l.gap_max)
    return c;
  const double gap = std::max(surface_gap, l.gap_min);
  const double G = l.use_G_f ? lubrication_G_f(R_eff, gap, V) : 1.0;
  const double base = 6.0 * pi * l.eta_f * R_eff;
  c.normal = base * R_eff * G * G / gap;
  c.tangential = base * std::max(lubrication_log_factor * std::log(R_eff / gap) +
                                     lubrication_tangential_constant,
                                 0.0);
  return c;
}

}  // namespace viscol::dem
