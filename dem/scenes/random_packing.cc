#include "dem/scenes/random_packing.h"

#include <cmath>
#include <optional>
#include <unordered_map>
#include <vector>

namespace viscol::dem
{
namespace
{
constexpr double pi = 3.14159265358979323846;
constexpr double separation_margin = 1e-6;   // relative: glued grains must never overlap
constexpr int base_saturation_failures = 3000;  // consecutive failed tries end the base layer
constexpr int fill_tries_per_grain = 400;

/// Spheres already placed, hashed on a cubic grid of edge 2 r_max.
class Grid
{
public:
  Grid(double cell, double width, bool periodic) : h(cell), W(width), per(periodic)
  {
    ny = std::max(1L, static_cast<long>(std::floor(W / h)));
  }

  bool fits(const Vec3& c, double r) const
  {
    const long ix = key(c.x), iy = ycell(c.y), iz = key(c.z);
    const bool all_y = per ? ny < 3 : false;
    for (long a = -1; a <= 1; ++a)
      for (long cz = -1; cz <= 1; ++cz)
      {
        auto check_cell = [&](long yy) {
          const auto it = cells.find(hash(ix + a, yy, iz + cz));
          if (it == cells.end())
            return true;
          for (const int k : it->second)
          {
            Vec3 d = c - pos[k];
            if (per)
              d.y -= W * std::round(d.y / W);
            const double s = (r + rad[k]) * (1 + separation_margin);
            if (norm2(d) < s * s)
              return false;
          }
          return true;
        };
        if (all_y)
        {
          for (long yy = 0; yy < ny; ++yy)
            if (!check_cell(yy))
              return false;
        }
        else
          for (long b = -1; b <= 1; ++b)
          {
            long yy = iy + b;
            if (per)
              yy = ((yy % ny) + ny) % ny;
            if (!check_cell(yy))
              return false;
          }
      }
    return true;
  }

  void insert(const Vec3& c, double r)
  {
    pos.push_back(c);
    rad.push_back(r);
    cells[hash(key(c.x), ycell(c.y), key(c.z))].push_back(static_cast<int>(pos.size()) - 1);
  }

private:
  long key(double v) const { return static_cast<long>(std::floor(v / h)); }
  long ycell(double y) const
  {
    const long k = static_cast<long>(std::floor(y / h));
    return per ? ((k % ny) + ny) % ny : k;
  }
  static long hash(long a, long b, long c) { return (a * 73856093L) ^ (b * 19349663L) ^ (c * 83492791L); }
  double h, W;
  bool per;
  long ny;
  std::vector<Vec3> pos;
  std::vector<double> rad;
  std::unordered_map<long, std::vector<int>> cells;
};

/// A layer by random sequential addition, saturated when base_saturation_failures tries in a
/// row do not fit: `draw()` gives a radius, `propose(r)` a centre (nothing: a try that does not
/// count).
template <class Draw, class Propose>
ParticleSet saturate(Grid& grid, double rho, Draw draw, Propose propose)
{
  ParticleSet p;
  int failures = 0;
  while (failures < base_saturation_failures)
  {
    const double r = draw();
    const std::optional<Vec3> c = propose(r);
    if (!c)
      continue;
    if (!grid.fits(*c, r))
    {
      ++failures;
      continue;
    }
    failures = 0;
    grid.insert(*c, r);
    p.add(*c, r, rho);
  }
  return p;
}
}  // namespace

RandomPacker::RandomPacker(unsigned seed, double d_min, double d_max, double w, bool periodic_y)
  : rng(seed), r_min(0.5 * d_min), r_max(0.5 * d_max), width(w), periodic(periodic_y)
{
}

double RandomPacker::draw_radius()
{
  // Diameters uniform in [d_min, d_max] (the paper's GSD).
  return std::uniform_real_distribution<double>(r_min, r_max)(rng);
}

ParticleSet RandomPacker::base_layer(double length, double rho)
{
  Grid grid(2 * r_max, width, periodic);
  std::uniform_real_distribution<double> u(0, 1);
  return saturate(grid, rho, [&] { return draw_radius(); }, [&](double r) {
    const double y = periodic ? u(rng) * width : r + u(rng) * (width - 2 * r);
    return std::optional<Vec3>(Vec3{r + u(rng) * (length - 2 * r), y, r});
  });
}

ParticleSet RandomPacker::side_layer(double length, double x_high, double z_low, double z_high,
                                     double y_plane, int inward, double rho)
{
  Grid grid(2 * r_max, width, false);
  std::uniform_real_distribution<double> u(0, 1);
  // Tries are drawn over the whole box and the corner beyond x_high above z_low left out; only
  // the tries inside count towards saturation.
  return saturate(grid, rho, [&] { return draw_radius(); }, [&](double r) {
    const Vec3 c{r + u(rng) * (length - 2 * r), y_plane + inward * r, r + u(rng) * (z_high - 2 * r)};
    return c.x + r > x_high && c.z + r > z_low ? std::nullopt : std::optional<Vec3>(c);
  });
}

ParticleSet RandomPacker::loose_fill(double length, double z_lo, double z_hi, double volume,
                                     double rho)
{
  ParticleSet p;
  Grid grid(2 * r_max, width, periodic);
  std::uniform_real_distribution<double> u(0, 1);
  double placed = 0;
  while (placed < volume)
  {
    const double r = draw_radius();
    bool done = false;
    for (int t = 0; t < fill_tries_per_grain && !done; ++t)
    {
      const double y = periodic ? u(rng) * width : r + u(rng) * (width - 2 * r);
      const Vec3 c{r + u(rng) * (length - 2 * r), y, z_lo + r + u(rng) * (z_hi - z_lo - 2 * r)};
      if (grid.fits(c, r))
      {
        grid.insert(c, r);
        p.add(c, r, rho);
        placed += 4.0 / 3.0 * pi * r * r * r;
        done = true;
      }
    }
    if (!done)
      z_hi += 2 * r_max;
  }
  return p;
}

ParticleSet gate_plate(double x0, double width, double z_lo, double z_hi, double d, double rho,
                       bool periodic_y)
{
  ParticleSet p;
  const double r = 0.5 * d;
  const double pitch = d * (1 + separation_margin);
  // Periodic: an integer number of grains across, spaced to fill the period (holes stay small).
  long ny = static_cast<long>(std::floor(width / pitch));
  const double sy = periodic_y ? width / ny : pitch;
  if (!periodic_y)
    ny = static_cast<long>(std::floor((width - d) / pitch)) + 1;
  const long nz = static_cast<long>(std::ceil((z_hi - z_lo) / pitch)) + 1;
  for (long k = 0; k < nz; ++k)
    for (long j = 0; j < ny; ++j)
      p.add({x0 + r, (periodic_y ? 0.5 * sy : r) + j * sy, z_lo + r + k * pitch}, r, rho);
  return p;
}

}  // namespace viscol::dem
