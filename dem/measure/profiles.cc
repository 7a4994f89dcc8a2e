#include "dem/measure/profiles.h"

#include "dem/contact/lubrication.h"  // pi

#include <algorithm>
#include <cmath>

namespace viscol::dem::measure
{
double sphere_slab_volume(double c, double r, double a, double b)
{
  auto below = [&](double plane) {
    const double h = std::clamp(plane - (c - r), 0.0, 2 * r);
    return pi * h * h * (3 * r - h) / 3.0;
  };
  return b > a ? below(b) - below(a) : 0.0;
}

double slab_solid_fraction(const ParticleSet& p, double a, double b, double area)
{
  double v = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.group[i] < 0 && p.x[i] + p.radius[i] > a && p.x[i] - p.radius[i] < b)
      v += sphere_slab_volume(p.x[i], p.radius[i], a, b);
  return v / (area * (b - a));
}

Profile slab_profile(const ParticleSet& p, double lo, double hi, std::size_t n_bins, double area)
{
  Profile pr;
  pr.lo = lo;
  pr.width = (hi - lo) / static_cast<double>(n_bins);
  pr.phi.assign(n_bins, 0.0);
  pr.ux.assign(n_bins, 0.0);
  pr.uy.assign(n_bins, 0.0);
  pr.uz.assign(n_bins, 0.0);
  pr.count.assign(n_bins, 0.0);
  const double w = pr.width;
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    if (p.group[i] >= 0)
      continue;
    const double xc = p.x[i], r = p.radius[i];
    const long k0 = std::max(0L, static_cast<long>(std::floor((xc - r - lo) / w)));
    const long k1 = std::min(static_cast<long>(n_bins) - 1, static_cast<long>(std::floor((xc + r - lo) / w)));
    for (long k = k0; k <= k1; ++k)
      pr.phi[k] += sphere_slab_volume(xc, r, lo + k * w, lo + (k + 1) * w);
    const long kc = static_cast<long>(std::floor((xc - lo) / w));
    if (kc >= 0 && kc < static_cast<long>(n_bins))
    {
      pr.ux[kc] += p.vx[i];
      pr.uy[kc] += p.vy[i];
      pr.uz[kc] += p.vz[i];
      pr.count[kc] += 1;
    }
  }
  for (std::size_t k = 0; k < n_bins; ++k)
  {
    pr.phi[k] /= area * w;
    if (pr.count[k] > 0)
    {
      pr.ux[k] /= pr.count[k];
      pr.uy[k] /= pr.count[k];
      pr.uz[k] /= pr.count[k];
    }
  }
  return pr;
}

double granular_temperature(const ParticleSet& p, const Profile& prof, double lo, double hi,
                            double rho_p)
{
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    if (p.group[i] >= 0 || p.x[i] < lo || p.x[i] >= hi)
      continue;
    const long k = static_cast<long>(std::floor((p.x[i] - prof.lo) / prof.width));
    if (k < 0 || k >= static_cast<long>(prof.size()))
      continue;
    const double dx = p.vx[i] - prof.ux[k], dy = p.vy[i] - prof.uy[k], dz = p.vz[i] - prof.uz[k];
    sum += dx * dx + dy * dy + dz * dz;
    ++n;
  }
  return n ? rho_p * sum / static_cast<double>(n) : 0.0;
}

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y)
{
  LineFit f;
  f.n = std::min(x.size(), y.size());
  if (f.n < 2)
    return f;
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < f.n; ++i)
  {
    mx += x[i];
    my += y[i];
  }
  mx /= static_cast<double>(f.n);
  my /= static_cast<double>(f.n);
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < f.n; ++i)
  {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  f.slope = sxx > 0 ? sxy / sxx : 0;
  f.intercept = my - f.slope * mx;
  return f;
}

LineFit velocity_gradient(const ParticleSet& p, double lo, double hi, int component)
{
  std::vector<double> xs, us;
  const std::vector<double>& v = component == 0 ? p.vx : (component == 1 ? p.vy : p.vz);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.group[i] < 0 && p.x[i] >= lo && p.x[i] < hi)
    {
      xs.push_back(p.x[i]);
      us.push_back(v[i]);
    }
  return fit_line(xs, us);
}

}  // namespace viscol::dem::measure
