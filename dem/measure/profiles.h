#pragma once
// Profiles across a plane shear cell (walls normal to x): solid fraction from the exact volume of
// each sphere inside each slab, mean velocity per slab, the granular temperature
// T_g = rho_p <|u - <u>(x)|^2> (paper section 4.1) and least-squares line fits (bulk shear rate).

#include "dem/particles.h"

#include <cstddef>
#include <vector>

namespace viscol::dem::measure
{
/// Volume of the sphere (centre c, radius r along x) inside the slab a <= x <= b:
/// V(p) = pi h^2 (3 r - h) / 3 with h = clamp(p - (c - r), 0, 2 r) (spherical cap), V(b) - V(a).
double sphere_slab_volume(double c, double r, double a, double b);

/// Slabs [lo + k w, lo + (k+1) w) of cross-section `area`. Free particles only (group < 0).
struct Profile
{
  double lo = 0, width = 0;
  std::vector<double> phi;              // -, solid fraction per slab
  std::vector<double> ux, uy, uz;       // m/s, mean velocity of the grains centred in the slab
  std::vector<double> count;            // grains centred in the slab
  std::size_t size() const { return phi.size(); }
  double centre(std::size_t k) const { return lo + (static_cast<double>(k) + 0.5) * width; }
};

Profile slab_profile(const ParticleSet& p, double lo, double hi, std::size_t n_bins, double area);

/// Solid fraction of the slab [a, b] of cross-section `area` (every free grain's part inside).
double slab_solid_fraction(const ParticleSet& p, double a, double b, double area);

/// rho_p times the mean over free grains centred in [lo, hi) of |u_i - u_bin(i)|^2, where u_bin is
/// the mean velocity of the grains of the same slab of `prof` (which must cover [lo, hi)).
double granular_temperature(const ParticleSet& p, const Profile& prof, double lo, double hi,
                            double rho_p);

struct LineFit
{
  double slope = 0, intercept = 0;
  std::size_t n = 0;
};
/// Least squares y = intercept + slope x.
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);
/// Shear rate d u_z / d x from the free grains centred in [lo, hi) (a fit on grain velocities).
LineFit velocity_gradient(const ParticleSet& p, double lo, double hi, int component = 2);

}  // namespace viscol::dem::measure
