#pragma once
// Hertz-Mindlin contact with Tsuji damping and Coulomb friction: stateless kernels.
//
// Paper (Man et al.) Eq. 2.1a/2.1b and Table 2; Tsuji, Tanaka & Ishida, Powder Technol. 71 (1992):
//   F_n = k_n d^{3/2} + eta_n d^{1/4} d_dot                   (d: overlap, d_dot > 0 approaching)
//   F_t = -k_t d^{1/2} xi - eta_t d^{1/4} v_t,   |F_t| <= mu_p F_n
//   k_n = 4/3 sqrt(R_eff) E_eff,  k_t = 8 sqrt(R_eff) G_eff,  eta_{n,t} = alpha sqrt(m_eff k_{n,t})
//   E_eff = [(1-nu_i^2)/E_i + (1-nu_j^2)/E_j]^-1
//   G_eff = [2(1+nu_i)(2-nu_i)/E_i + 2(1+nu_j)(2-nu_j)/E_j]^-1
// The restitution of this model depends on alpha only (not on speed, size or stiffness); see
// restitution.h for alpha(e) and for the end-of-contact rule (`clip_attractive`).

#include "dem/vec3.h"

#include <algorithm>
#include <cmath>

namespace viscol::dem
{
/// One material for every grain (and wall); the per-pair constants follow from R_eff, m_eff.
struct ContactModel
{
  double youngs_modulus = 29e9;   // Pa
  double poisson_ratio = 0.2;     // -
  double mu_p = 0.1;              // -, Coulomb friction coefficient
  double alpha = 0;               // -, Tsuji damping coefficient (see restitution.h)
  bool clip_attractive = false;   // true: the normal force is never attractive (max(F_n, 0))

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// E_eff of two identical materials (Table 2): E / (2 (1 - nu^2)).
inline double effective_youngs_modulus(double E, double nu) { return E / (2.0 * (1.0 - nu * nu)); }
/// G_eff of two identical materials (Table 2): E / (4 (1 + nu)(2 - nu)).
inline double effective_shear_modulus(double E, double nu)
{
  return E / (4.0 * (1.0 + nu) * (2.0 - nu));
}

/// Per-pair constants of Table 2. Built once per simulation for the material; `pair` scales them.
struct HertzMindlinCoefficients
{
  double kn_factor = 0;   // 4/3 E_eff: k_n = kn_factor sqrt(R_eff)
  double kt_over_kn = 0;  // k_t / k_n = 6 G_eff / E_eff
  double sqrt_kt_over_kn = 0;  // eta_t / eta_n
  double alpha = 0;
  double mu_p = 0;
  bool clip = false;

  /// A flat wall is of the grains' material: the same E_eff, G_eff, with R_eff = R, m_eff = m.
  static HertzMindlinCoefficients from(const ContactModel& m)
  {
    HertzMindlinCoefficients c;
    const double E_eff = effective_youngs_modulus(m.youngs_modulus, m.poisson_ratio);
    const double G_eff = effective_shear_modulus(m.youngs_modulus, m.poisson_ratio);
    c.kn_factor = 4.0 / 3.0 * E_eff;
    c.kt_over_kn = 8.0 * G_eff / c.kn_factor;
    c.sqrt_kt_over_kn = std::sqrt(c.kt_over_kn);
    c.alpha = m.alpha;
    c.mu_p = m.mu_p;
    c.clip = m.clip_attractive;
    return c;
  }
};

struct HertzMindlinPair
{
  double k_n, k_t, eta_n, eta_t;
};

inline HertzMindlinPair hertz_mindlin_pair(const HertzMindlinCoefficients& c, double R_eff,
                                           double m_eff)
{
  HertzMindlinPair p;
  p.k_n = c.kn_factor * std::sqrt(R_eff);
  p.k_t = c.kt_over_kn * p.k_n;
  p.eta_n = c.alpha * std::sqrt(m_eff * p.k_n);
  p.eta_t = p.eta_n * c.sqrt_kt_over_kn;
  return p;
}

/// The same from the two per-pair constants k_n and eta_n (cached per neighbour-list entry).
inline HertzMindlinPair hertz_mindlin_pair_from(const HertzMindlinCoefficients& c, double k_n,
                                                double eta_n)
{
  return {k_n, c.kt_over_kn * k_n, eta_n, eta_n * c.sqrt_kt_over_kn};
}

/// Normal force magnitude (positive: repulsive) for overlap d > 0, d_dot > 0 approaching;
/// `sqrt_d` = sqrt(d) is passed in because the tangential kernel needs it too.
inline double hertz_tsuji_normal(const HertzMindlinPair& p, double d, double sqrt_d, double d_dot,
                                 bool clip)
{
  const double f = p.k_n * d * sqrt_d + p.eta_n * std::sqrt(sqrt_d) * d_dot;
  return clip ? std::max(f, 0.0) : f;
}

/// Rotates the history `xi` onto the tangent plane of the unit normal `n`, keeping its length
/// (a rigid rotation of the spring with the contact, as in LAMMPS granular/history).
/// The length is restored with the factor sqrt(before / after), after = before - p^2 (p = xi.n,
/// |n| = 1). From one step to the next the normal turns little, s = p^2 / before is tiny, and the
/// factor is its series (1 - s)^-1/2 = 1 + s/2 + 3s^2/8 + 5s^3/16 (truncation < 3e-17 for
/// s < 1e-4); 1/before does not wait for n, so no division and square root sit on the pair's
/// dependency chain (they took 14 % of the dry pair loop; docs/dem.md). The length is kept to
/// rounding, about 1e-16 per step while the normal turns (8e-14 after a quarter turn in 900
/// steps, Friction.HistoryRotatesWithTheContact); measuring `after` instead made the dry step 3 %
/// slower.
inline void project_history(Vec3& xi, const Vec3& n)
{
  const double before = norm2(xi);
  if (before == 0)
    return;
  const double inv_before = 1.0 / before;
  const double p = dot(xi, n);
  xi -= p * n;
  const double s = p * p * inv_before;  // 1 - after / before with after = before - p^2
  if (s < 1e-4)
    xi *= 1.0 + s * (0.5 + s * (0.375 + s * 0.3125));
  else
  {
    const double after = norm2(xi);
    if (after > 0)
      xi *= std::sqrt(before / after);
  }
}

/// Mindlin tangential force on i (history spring + dashpot), capped at mu_p max(F_n, 0).
/// On entry `xi` is the history of the previous step; on return it is projected, advanced by
/// v_t dt and, while sliding, truncated so that the spring alone gives the capped force.
/// `v_t` is the tangential velocity of i relative to j at the contact point.
inline Vec3 mindlin_tangential(const HertzMindlinPair& p, const HertzMindlinCoefficients& c,
                               Vec3& xi, const Vec3& n, const Vec3& v_t, double sqrt_d, double f_n,
                               double dt)
{
  project_history(xi, n);
  xi += dt * v_t;
  const double kt = p.k_t * sqrt_d;
  const double et = p.eta_t * std::sqrt(sqrt_d);
  Vec3 ft = -kt * xi - et * v_t;
  const double f_max = c.mu_p * std::max(f_n, 0.0);
  const double ft2 = norm2(ft);
  if (ft2 > f_max * f_max)
  {
    ft *= f_max / std::sqrt(ft2);
    // Truncation: the spring carries the capped force minus the dashpot part (LAMMPS convention).
    xi = (-1.0 / kt) * (ft + et * v_t);
  }
  return ft;
}

/// Branch-free twins of hertz_tsuji_normal, project_history and mindlin_tangential, for `omp
/// simd` loops over batches of contacts (the dry pair kernel, dem/dry_pair_batch.cc): the same
/// formulas in the same order, every branch replaced by a select of both sides (the exact length
/// factor of project_history is evaluated for every contact and picked where s >= 1e-4; a zero
/// history is kept as it is; the truncated history is picked while sliding). The products that
/// GCC fuses with a sum in the reference kernels inlined into the per-row pair loop are written
/// as std::fma, the others as plain products, so that the batched kernel, compiled without
/// contraction (-ffp-contract=off), rounds as the per-row one does with -ffp-contract=fast: the
/// dry runs are the same to the bit (docs/dem.md). Tested against the reference functions on
/// random contacts (Friction.BranchFreeKernelsMatchTheReference).
[[gnu::always_inline]] inline double hertz_tsuji_normal_select(const HertzMindlinPair& p, double d,
                                                               double sqrt_d, double d_dot,
                                                               bool clip)
{
  const double f = std::fma(p.k_n * d, sqrt_d, (p.eta_n * std::sqrt(sqrt_d)) * d_dot);
  return clip ? std::max(f, 0.0) : f;
}

[[gnu::always_inline]] inline void project_history_select(Vec3& xi, const Vec3& n)
{
  const double before = std::fma(xi.z, xi.z, std::fma(xi.x, xi.x, xi.y * xi.y));
  const double inv_before = 1.0 / before;
  const double p = std::fma(xi.z, n.z, std::fma(n.x, xi.x, xi.y * n.y));
  const Vec3 t{std::fma(-n.x, p, xi.x), std::fma(-n.y, p, xi.y), std::fma(-n.z, p, xi.z)};
  const double s = inv_before * (p * p);
  const double series = std::fma(s, std::fma(s, std::fma(s, 0.3125, 0.375), 0.5), 1.0);
  const double after = std::fma(t.z, t.z, std::fma(t.x, t.x, t.y * t.y));
  const double exact = after > 0 ? std::sqrt(before / after) : 1.0;
  const double f = s < 1e-4 ? series : exact;
  const bool zero = before == 0;
  xi.x = zero ? xi.x : t.x * f;
  xi.y = zero ? xi.y : t.y * f;
  xi.z = zero ? xi.z : t.z * f;
}

[[gnu::always_inline]] inline Vec3 mindlin_tangential_select(const HertzMindlinPair& p,
                                                             const HertzMindlinCoefficients& c,
                                                             Vec3& xi, const Vec3& n,
                                                             const Vec3& v_t, double sqrt_d,
                                                             double f_n, double dt)
{
  project_history_select(xi, n);
  xi = {std::fma(dt, v_t.x, xi.x), std::fma(dt, v_t.y, xi.y), std::fma(dt, v_t.z, xi.z)};
  const double kt = p.k_t * sqrt_d;
  const double et = p.eta_t * std::sqrt(sqrt_d);
  const Vec3 evt{v_t.x * et, v_t.y * et, v_t.z * et};
  Vec3 ft{std::fma(-xi.x, kt, -evt.x), std::fma(-xi.y, kt, -evt.y), std::fma(-xi.z, kt, -evt.z)};
  const double f_max = c.mu_p * std::max(f_n, 0.0);
  const double ft2 = std::fma(ft.z, ft.z, std::fma(ft.x, ft.x, ft.y * ft.y));
  const bool slide = ft2 > f_max * f_max;
  const double scale = slide ? f_max / std::sqrt(ft2) : 1.0;
  ft = {ft.x * scale, ft.y * scale, ft.z * scale};
  const double inv_kt = -1.0 / kt;
  xi.x = slide ? (evt.x + ft.x) * inv_kt : xi.x;
  xi.y = slide ? (evt.y + ft.y) * inv_kt : xi.y;
  xi.z = slide ? (evt.z + ft.z) * inv_kt : xi.z;
  return ft;
}

/// Relative velocity of i with respect to j at the contact point, n from j to i:
/// v_ij = v_i - v_j - (R_i w_i + R_j w_j) x n.
inline Vec3 contact_velocity(const Vec3& vi, const Vec3& vj, const Vec3& wi, const Vec3& wj,
                             double ri, double rj, const Vec3& n)
{
  return vi - vj - cross(ri * wi + rj * wj, n);
}

/// Elastic energy stored in the normal Hertz spring, 2/5 k_n d^{5/2} (for energy checks).
inline double hertz_energy(const HertzMindlinPair& p, double d)
{
  return 0.4 * p.k_n * d * d * std::sqrt(d);
}

}  // namespace viscol::dem
