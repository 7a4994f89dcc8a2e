#include "dem/measure/surface_profile.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace viscol::dem
{
namespace
{
constexpr double pi = 3.14159265358979323846;

std::size_t n_bins(const SurfaceBinning& b)
{
  if (!(b.bin_width > 0 && b.x_max > b.x_min))
    throw std::invalid_argument("surface_profile: need bin_width > 0 and x_max > x_min");
  return static_cast<std::size_t>(std::ceil((b.x_max - b.x_min) / b.bin_width - 1e-9));
}

long bin_of(const SurfaceBinning& b, double x)
{
  return static_cast<long>(std::floor((x - b.x_min) / b.bin_width));
}
}  // namespace

std::vector<double> running_median3(const std::vector<double>& v)
{
  const std::size_t n = v.size();
  if (n < 3)
    return v;
  auto med = [](double a, double b, double c) { return std::max(std::min(a, b), std::min(std::max(a, b), c)); };
  std::vector<double> m(n);
  for (std::size_t i = 1; i + 1 < n; ++i)
    m[i] = med(v[i - 1], v[i], v[i + 1]);
  m[0] = v[0];
  m[n - 1] = v[n - 1];
  return m;
}

SurfaceProfile surface_profile(const ParticleSet& p, const SurfaceBinning& b, double time)
{
  const std::size_t nb = n_bins(b);
  // Grains per bin, as (bottom, top) pairs.
  std::vector<std::vector<std::pair<double, double>>> bins(nb);
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    if (p.group[i] != free_particle)
      continue;
    const long k = bin_of(b, p.x[i]);
    if (k < 0 || k >= static_cast<long>(nb))
      continue;
    bins[k].emplace_back(p.z[i] - p.radius[i], p.z[i] + p.radius[i]);
  }
  for (auto& v : bins)
    std::sort(v.begin(), v.end());

  SurfaceProfile prof;
  prof.time = time;
  prof.x.resize(nb);
  prof.h.resize(nb);
  // (bottom, top, own bin?) of the three bins, merged per bin.
  std::vector<std::pair<std::pair<double, double>, bool>> merged;
  for (std::size_t k = 0; k < nb; ++k)
  {
    prof.x[k] = b.x_min + (k + 0.5) * b.bin_width;
    merged.clear();
    for (long q = static_cast<long>(k) - 1; q <= static_cast<long>(k) + 1; ++q)
      if (q >= 0 && q < static_cast<long>(nb))
        for (const auto& g : bins[q])
          merged.push_back({g, q == static_cast<long>(k)});
    std::sort(merged.begin(), merged.end(),
              [](const auto& a, const auto& c) { return a.first.first < c.first.first; });
    double reached = b.base_level, top = b.base_level;
    for (const auto& [g, own] : merged)
    {
      if (g.first > reached + b.connect_gap)
        break;
      reached = std::max(reached, g.second);
      if (own)
        top = std::max(top, g.second);
    }
    prof.h[k] = top - b.base_level;
  }
  if (b.median_filter)
    prof.h = running_median3(prof.h);
  for (double& h : prof.h)
    h = std::max(h, 0.0);
  return prof;
}

DepositSolidFraction deposit_solid_fraction(const ParticleSet& p, const SurfaceProfile& profile,
                                            const SurfaceBinning& b, double width, double d_mean)
{
  DepositSolidFraction f;
  const std::size_t nb = profile.h.size();
  if (nb == 0 || n_bins(b) != nb)
    throw std::invalid_argument("deposit_solid_fraction: profile does not match the binning");
  const double lo_off = d_mean, hi_off = 1.5 * d_mean, min_thick = 2 * d_mean;
  double grain_volume = 0, interior_grains = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    if (p.group[i] != free_particle)
      continue;
    const double r = p.radius[i];
    const double v = 4.0 / 3.0 * pi * r * r * r;
    grain_volume += v;
    const long k = bin_of(b, p.x[i]);
    if (k < 0 || k >= static_cast<long>(nb))
      continue;
    const double z = p.z[i] - b.base_level;
    const double top = profile.h[k] - hi_off;
    if (top - lo_off >= min_thick && z > lo_off && z < top)
      interior_grains += v;
  }
  double envelope = 0;
  for (std::size_t k = 0; k < nb; ++k)
  {
    envelope += profile.h[k] * b.bin_width;
    const double thick = profile.h[k] - hi_off - lo_off;
    if (thick >= min_thick)
      f.interior_volume += thick * b.bin_width * width;
  }
  f.envelope = envelope > 0 ? grain_volume / (envelope * width) : 0;
  f.bulk = f.interior_volume > 0 ? interior_grains / f.interior_volume : 0;
  return f;
}

}  // namespace viscol::dem
