#pragma once
// Lubrication between two grains (paper Eq. 2.2a,b and 2.3; Goldman, Cox & Brenner 1967,
// Pitois et al. 2000), acting between surfaces closer than gap_max, with or without contact:
//   F_n = 6 pi eta_f R_eff^2 G_f^2 v_n / gap                                    (Eq. 2.2a)
//   F_t = 6 pi eta_f R_eff v_t [8/15 ln(R_eff/gap) + 0.9588]                     (Eq. 2.2b)
//   G_f = 1 - (1 + V / (pi R_eff gap^2))^{-1/2},   V = [gap_max / (1 + theta_c/2)]^3  (Eq. 2.3)
// gap = max(surface gap, gap_min) (also for overlapping grains, unless in_contact is false);
// zero for gap >= gap_max. The forces oppose the relative motion: on i,
// F = -c_n (v_ij.n) n - c_t v_t. The bracket of F_t is clamped at 0 (it would turn negative
// only for gap > 6 R_eff).
//
// Eq. 2.2b as printed is the resistance of a sphere sliding beside a plane (Goldman, Cox &
// Brenner 1967). Two spheres of radii a, b sliding past each other have the leading term
// (Jeffrey & Onishi 1984, the X/Y^A_11 functions; the form of LAMMPS lubricate/poly)
//   F_t = 6 pi eta_f v_t [4 a b (2a^2 + ab + 2b^2) / (15 (a+b)^3)] ln((a+b)/(2 gap)),
// a/6 ln(a/gap) for equal spheres, 2.7x below Eq. 2.2b at gap = <d>/10 (`tangential_form`).
// Both forms are written c_t = t0 max(ln R_t - ln gap, 0) with per-pair constants t0, ln R_t
// (the offset 0.9588 x 15/8 folded into ln R_t), optionally times G_f^2 as in Eq. 2.2a.

#include "dem/vec3.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace viscol::dem
{
inline constexpr double pi = 3.14159265358979323846;
/// Tangential lubrication constant of Eq. 2.2b (Goldman, Cox & Brenner 1967).
inline constexpr double lubrication_tangential_constant = 0.9588;
inline constexpr double lubrication_log_factor = 8.0 / 15.0;

/// The tangential resistance of Eq. 2.2b: as printed (sphere beside a plane) or two spheres'.
enum class TangentialLubricationForm
{
  sphere_wall,   // paper Eq. 2.2b: 6 pi eta_f R_eff [8/15 ln(R_eff/gap) + 0.9588]
  sphere_sphere  // Jeffrey & Onishi: 6 pi eta_f 4ab(2a^2+ab+2b^2)/(15(a+b)^3) ln((a+b)/(2 gap))
};

/// "paper" | "sphere_sphere": the dem/tangential_form spelling.
inline const char* tangential_form_name(TangentialLubricationForm f)
{
  return f == TangentialLubricationForm::sphere_wall ? "paper" : "sphere_sphere";
}

/// How the pair damping of lubrication enters the step (see exact_lubrication_impulse below).
enum class LubricationIntegration
{
  explicit_forces,  // forces from the half-step velocities, in the Verlet kicks
  exact,            // pairwise exact decay of the relative velocity over the step (splitting)
  automatic         // exact where the explicit forces would be stiff, else explicit: resolved
                    // once by the Simulation from its time-step estimate (dem/timestep.h)
};

/// "explicit" | "exact" | "auto": the dem/lubrication_integration spelling.
inline const char* lubrication_integration_name(LubricationIntegration i)
{
  return i == LubricationIntegration::explicit_forces ? "explicit"
         : i == LubricationIntegration::exact         ? "exact"
                                                      : "auto";
}

struct Lubrication
{
  double eta_f = 0;      // Pa s; 0 switches lubrication off
  double gap_min = 0;    // m, roughness cut-off
  double gap_max = 0;    // m, rupture distance
  double theta_c = 0.5;  // rad, contact angle in V
  bool use_G_f = true;   // false: G_f = 1 (as in Trulsson et al. 2012)
  bool tangential = true;  // false: normal lubrication only (Eq. 2.2b and its torques off)
  TangentialLubricationForm tangential_form = TangentialLubricationForm::sphere_wall;
  bool tangential_G_f = true;   // F_t times G_f^2 as F_n in Eq. 2.2a (false: Eq. 2.2b as printed)
  bool in_contact = true;       // false: no lubrication between overlapping grains
  LubricationIntegration integration = LubricationIntegration::explicit_forces;
  // Explicit scheme: the lubrication-only (far) pairs are re-evaluated every `far_interval`
  // steps at most and their per-grain forces and torques held in between (multiple time
  // stepping; fewer steps when the far pairs' damping rate asks, see simulation.h). 1: every step.
  int far_interval = 1;
  // Explicit scheme: the far pairs' geometry (unit normal, lever arms and the coefficients of
  // Eq. 2.2/2.3/2.5, all functions of the positions only) is held between refreshes while the
  // fastest relative gap change |v_n| k dt / max(gap, gap_min), and the normal's rotation
  // |v_ij| k dt / dist, stay below this, at most 50
  // steps; their forces are recomputed from it with every evaluation's velocities.
  // 0: recomputed at every evaluation.
  double far_geometry_accuracy = 0;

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

/// Coefficients for surface gap `surface_gap` (negative when overlapping) between grains of
/// radii R_i, R_j. `V` = volume(). Returns zeros for surface_gap >= gap_max, and for
/// surface_gap < 0 when l.in_contact is false. The reference the cached form below matches.
inline LubricationCoefficients lubrication_coefficients(const Lubrication& l, double V,
                                                        double R_i, double R_j, double surface_gap)
{
  LubricationCoefficients c;
  if (surface_gap >= l.gap_max || (surface_gap < 0 && !l.in_contact))
    return c;
  const double R_eff = R_i * R_j / (R_i + R_j);
  const double gap = std::max(surface_gap, l.gap_min);
  const double G = l.use_G_f ? lubrication_G_f(R_eff, gap, V) : 1.0;
  const double base = 6.0 * pi * l.eta_f * R_eff;
  c.normal = base * R_eff * G * G / gap;
  if (!l.tangential)
    return c;
  if (l.tangential_form == TangentialLubricationForm::sphere_wall)
    c.tangential = base * std::max(lubrication_log_factor * std::log(R_eff / gap) +
                                       lubrication_tangential_constant,
                                   0.0);
  else
  {
    const double a = R_i, b = R_j, s = a + b;
    c.tangential = 6.0 * pi * l.eta_f * 4.0 * a * b * (2 * a * a + a * b + 2 * b * b) /
                   (15.0 * s * s * s) * std::max(std::log(0.5 * s / gap), 0.0);
  }
  if (l.tangential_G_f)
    c.tangential *= G * G;
  return c;
}

/// x = 2^e m with m in [sqrt(1/2), sqrt(2)), by exact bit operations and selects (a positive
/// normal x), for the branch-free logarithms below.
struct MantissaExponent
{
  double m;
  std::int64_t e;
};
[[gnu::always_inline]] inline MantissaExponent split_for_log(double x)
{
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  std::int64_t e = static_cast<std::int64_t>((bits >> 52) & 0x7ff) - 1023;
  bits = (bits & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL;
  double m;
  std::memcpy(&m, &bits, sizeof m);
  const bool high = m > 1.4142135623730951;
  return {high ? 0.5 * m : m, high ? e + 1 : e};
}

/// Natural logarithm of a positive normal double without branches or library calls, so that a
/// loop calling it vectorises: x = 2^e m, m in [sqrt(1/2), sqrt(2)), ln m = 2 atanh(s),
/// s = (m - 1)/(m + 1), |s| <= 0.1716, series to s^17 (truncation < 2e-16 absolute).
inline double log_branch_free(double x)
{
  const auto [m, e] = split_for_log(x);
  const double s = (m - 1.0) / (m + 1.0), s2 = s * s;
  const double series =
      1.0 + s2 * (1.0 / 3 + s2 * (1.0 / 5 + s2 * (1.0 / 7 + s2 * (1.0 / 9 + s2 * (1.0 / 11 +
      s2 * (1.0 / 13 + s2 * (1.0 / 15 + s2 * (1.0 / 17))))))));
  constexpr double ln2 = 0.69314718055994530942;
  return static_cast<double>(e) * ln2 + 2.0 * s * series;
}

/// Per-pair constants of Eq. 2.2/2.3/2.5 that do not change between list rebuilds (cached per
/// neighbour-list entry, so the step loop needs one sqrt, one division and one log per pair).
struct LubricationPairConstants
{
  double normal0 = 0;      // N s, 6 pi eta_f R_eff^2 (times G_f^2 / gap)
  double tangential0 = 0;  // N s/m, the log's factor of Eq. 2.2b's form (times max(ln R_t/gap, 0))
  double v_over = 0;       // m^2, V / (pi R_eff)      (G_f = 1 - (1 + v_over/gap^2)^-1/2)
  double log_R_t = 0;      // ln(R_t / 1 m): sphere_wall ln R_eff + 0.9588 x 15/8,
                           // sphere_sphere ln((a+b)/2)
  double inv_m_n = 0;      // 1/kg, 1/m_i + 1/m_j (set by the simulation; stiffness check)
  double inv_m_t = 0;      // 1/kg, + R_i^2/I_i + R_j^2/I_j (tangential, lever arms ~ R)
  // N s/m, the two coefficients at the clamped gap gap_min (every pair in contact, and any
  // closer than gap_min, has these: lubrication_coefficients_cached at gap = gap_min); zero
  // when in_contact is false (then they serve the overlapping pairs only).
  double normal_at_min = 0, tangential_at_min = 0;

  static LubricationPairConstants from(const Lubrication& l, double V, double R_i, double R_j);
};

/// The tangential coefficient from the cached constants at the clamped gap g (ln g = log_g) and
/// G2 = G_f^2 of that gap: t0 max(ln R_t - ln g, 0), times G2 when `with_G_f` (tangential_G_f;
/// a flag of the settings, not of the pair, so that the per-pair constants stay small).
inline double lubrication_tangential_cached(const LubricationPairConstants& k, double log_g,
                                            double G2, bool with_G_f)
{
  return k.tangential0 * std::max(k.log_R_t - log_g, 0.0) * (with_G_f ? G2 : 1.0);
}

/// lubrication_coefficients() from the cached constants, for 0 <= ... surface_gap < gap_max
/// (the caller has checked the cut-off and, for overlaps, in_contact). Equal to it up to
/// round-off (ln R - ln g for ln(R/g); G_f = 1 exactly when v_over = 0).
inline LubricationCoefficients lubrication_coefficients_cached(const LubricationPairConstants& k,
                                                               double gap_min, double surface_gap,
                                                               bool tangential, bool tangential_G_f)
{
  const double gap = std::max(surface_gap, gap_min);
  const double inv_gap = 1.0 / gap;
  const double G = 1.0 - 1.0 / std::sqrt(1.0 + k.v_over * inv_gap * inv_gap);
  const double G2 = k.v_over > 0 ? G * G : 1.0;
  LubricationCoefficients c;
  c.normal = k.normal0 * G2 * inv_gap;
  if (tangential)
    c.tangential = lubrication_tangential_cached(k, log_branch_free(gap), G2, tangential_G_f);
  return c;
}

inline LubricationPairConstants LubricationPairConstants::from(const Lubrication& l, double V,
                                                               double R_i, double R_j)
{
  LubricationPairConstants c;
  const double R_eff = R_i * R_j / (R_i + R_j);
  const double base = 6.0 * pi * l.eta_f * R_eff;
  c.normal0 = base * R_eff;
  c.v_over = l.use_G_f ? V / (pi * R_eff) : 0.0;
  if (l.tangential_form == TangentialLubricationForm::sphere_wall)
  {
    c.tangential0 = base * lubrication_log_factor;
    c.log_R_t = std::log(R_eff) + lubrication_tangential_constant / lubrication_log_factor;
  }
  else
  {
    const double a = R_i, b = R_j, s = a + b;
    c.tangential0 = 6.0 * pi * l.eta_f * 4.0 * a * b * (2 * a * a + a * b + 2 * b * b) /
                    (15.0 * s * s * s);
    c.log_R_t = std::log(0.5 * s);
  }
  if (l.in_contact)
  {
    const LubricationCoefficients at_min =
        lubrication_coefficients_cached(c, l.gap_min, l.gap_min, l.tangential, l.tangential_G_f);
    c.normal_at_min = at_min.normal;
    c.tangential_at_min = at_min.tangential;
  }
  return c;
}

/// Twins of log_branch_free and lubrication_coefficients_cached for `omp simd` loops compiled
/// without contraction (-ffp-contract=off: the lubricated near-pair batch,
/// dem/lubricated_pair_batch.cc): the same formulas in the same order, the products that GCC
/// fuses with a sum where the references are inlined into the per-row pair loop written as
/// std::fma and the others as plain products, so that both round alike (the Horner steps of the
/// atanh series, e ln 2 + 2 s series, 1 + v_over/gap^2), and the branches as selects. Tested
/// against the references on random gaps (Lubrication.BranchFreeTwinsMatchTheReference).
[[gnu::always_inline]] inline double log_branch_free_fused(double x)
{
  const auto [m, e] = split_for_log(x);
  const double s = (m - 1.0) / (m + 1.0), s2 = s * s;
  double series = std::fma(s2, 1.0 / 17, 1.0 / 15);
  series = std::fma(s2, series, 1.0 / 13);
  series = std::fma(s2, series, 1.0 / 11);
  series = std::fma(s2, series, 1.0 / 9);
  series = std::fma(s2, series, 1.0 / 7);
  series = std::fma(s2, series, 1.0 / 5);
  series = std::fma(s2, series, 1.0 / 3);
  series = std::fma(s2, series, 1.0);
  constexpr double ln2 = 0.69314718055994530942;
  return std::fma(static_cast<double>(e), ln2, (2.0 * s) * series);
}

[[gnu::always_inline]] inline LubricationCoefficients lubrication_coefficients_select(
    const LubricationPairConstants& k, double gap_min, double surface_gap, bool tangential,
    bool tangential_G_f)
{
  const double gap = surface_gap < gap_min ? gap_min : surface_gap;
  const double inv_gap = 1.0 / gap;
  const double G = 1.0 - 1.0 / std::sqrt(std::fma(inv_gap, k.v_over * inv_gap, 1.0));
  const double G2 = k.v_over > 0 ? G * G : 1.0;
  LubricationCoefficients c;
  c.normal = (k.normal0 * G2) * inv_gap;
  if (tangential)
  {
    const double log_ratio = k.log_R_t - log_branch_free_fused(gap);
    const double t = k.tangential0 * (log_ratio < 0.0 ? 0.0 : log_ratio);
    c.tangential = tangential_G_f ? t * G2 : t;
  }
  return c;
}

/// Exact integration of one pair's lubrication damping over a step dt (frozen geometry and frozen
/// other forces: an exponential integrator per pair, applied pair after pair as in Shardlow's
/// splitting for dissipative particle dynamics, SIAM J. Sci. Comput. 24 (2003) 1267; the same
/// aim as Yade's implicit lubrication). For the pair alone, with unit normal n (j to i) and
/// contact-point relative velocity v = v_i - v_j - (a_i w_i + a_j w_j) x n (v_n = v.n,
/// v_t = v - v_n n), Eq. 2.2/2.3 give
///   d v_n/dt = -c_n v_n / m_n + a_n,   1/m_n = 1/m_i + 1/m_j
///   d v_t/dt = -c_t v_t / m_t + a_t,   1/m_t = 1/m_i + 1/m_j + a_i^2/I_i + a_j^2/I_j
/// (the torques -a n x F_t turn the tangential force into a contact-point acceleration
/// a^2/I F_t); a_n, a_t: the relative acceleration by every other force, held constant. With
/// x = c dt / m, the exact solution is
///   v(dt) = v(0) exp(-x) + (a dt) phi(x),   phi(x) = (1 - exp(-x)) / x,
/// so the stiff limit x >> 1 gives the terminal (overdamped) velocity a m / c, and x -> 0 the
/// explicit step. The caller passes the velocity after the other forces' kick of this step,
/// v = v(0) + a dt, and that kick `dv` = a dt. Returns the impulse J on i (-J on j; torques
/// -a_i n x J_t on i, -a_j n x J_t on j). Unconditionally stable (|exp(-x)|, phi <= 1); with
/// dv = 0 the pair's relative speeds only shrink, momentum and angular momentum are conserved
/// and the kinetic energy never increases.
struct LubricationImpulse
{
  Vec3 normal;      // N s, on i
  Vec3 tangential;  // N s, on i
};

/// (phi(x) - 1) = (1 - exp(-x))/x - 1, accurate for small x; `em` = expm1(-x), computed once by
/// the caller.
inline double lubrication_phi_minus_one(double x, double em)
{
  return x > 1e-4 ? (-em - x) / x : x * (-0.5 + x * (1.0 / 6.0 - x / 24.0));
}

/// The pair's exact impulse as linear factors of the velocities, which depend on the gap and
/// the masses only (so the sweep computes them at a refresh and holds them over a few steps,
/// Simulation::lubrication_sweep): with x = c dt inv_m,
///   J_n = A_n v_n + B_n dv_n,   J_t = A_t v_t + B_t dv_t,
///   A = expm1(-x) / inv_m,      B = ((phi(x) - 1) - expm1(-x)) / inv_m.
/// A mode with inv_m = 0 or c = 0 has A = B = 0.
struct ExactLubricationFactors
{
  double A_n = 0, B_n = 0, A_t = 0, B_t = 0;  // kg
};

inline ExactLubricationFactors exact_lubrication_factors(const LubricationCoefficients& c,
                                                         double inv_m_n, double inv_m_t, double dt)
{
  ExactLubricationFactors f;
  if (inv_m_n > 0 && c.normal > 0)
  {
    const double x = c.normal * dt * inv_m_n, em = std::expm1(-x), m = 1.0 / inv_m_n;
    f.A_n = em * m;
    f.B_n = (lubrication_phi_minus_one(x, em) - em) * m;
  }
  if (inv_m_t > 0 && c.tangential > 0)
  {
    const double x = c.tangential * dt * inv_m_t, em = std::expm1(-x), m = 1.0 / inv_m_t;
    f.A_t = em * m;
    f.B_t = (lubrication_phi_minus_one(x, em) - em) * m;
  }
  return f;
}

inline LubricationImpulse exact_lubrication_impulse(const LubricationCoefficients& c,
                                                    const Vec3& n, double v_n, const Vec3& v_t,
                                                    double inv_m_n, double inv_m_t, double dt,
                                                    double dv_n = 0, const Vec3& dv_t = {})
{
  // v_new - v = (v - dv)(exp(-x) - 1) + dv (phi(x) - 1), divided by inv_m.
  const ExactLubricationFactors f = exact_lubrication_factors(c, inv_m_n, inv_m_t, dt);
  LubricationImpulse J;
  J.normal = (f.A_n * v_n + f.B_n * dv_n) * n;
  J.tangential = f.A_t * v_t + f.B_t * dv_t;
  return J;
}

}  // namespace viscol::dem
