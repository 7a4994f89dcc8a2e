#include "dem/neighbour_list.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace viscol::dem
{
namespace
{
void compute_shifts(const Domain& d, std::array<Vec3, 27>& shift)
{
  for (int mz = -1; mz <= 1; ++mz)
    for (int my = -1; my <= 1; ++my)
      for (int mx = -1; mx <= 1; ++mx)
        shift[image_code(mx, my, mz)] = {-mx * (d.periodic[0] ? d.length(0) : 0.0),
                                         -my * (d.periodic[1] ? d.length(1) : 0.0),
                                         -mz * (d.periodic[2] ? d.length(2) : 0.0)};
}
}  // namespace

void NeighbourList::build(const ParticleSet& p, const Domain& d, double range, double skin)
{
  const std::size_t n = p.size();
  range_plus_skin = range + skin;
  compute_shifts(d, shift);
  double r_max = 0;
  for (double r : p.radius)
    r_max = std::max(r_max, r);
  const double cell = 2 * r_max + range_plus_skin;

  int nc[3];
  double inv_h[3];
  for (int k = 0; k < 3; ++k)
  {
    const double L = d.length(k);
    nc[k] = std::max(1, static_cast<int>(std::floor(L / cell)));
    if (d.periodic[k] && nc[k] < 3)
      throw std::invalid_argument("periodic box length " + std::to_string(L) + " m in direction " +
                                  std::to_string(k) + " is below 3 pair cut-offs (" +
                                  std::to_string(3 * cell) + " m)");
    nc[k] = std::min(nc[k], 1024);
    inv_h[k] = nc[k] / L;
  }
  const std::size_t n_cells = static_cast<std::size_t>(nc[0]) * nc[1] * nc[2];

  // Counting sort of particles into cells (positions outside a bounded direction clamp).
  cell_of.resize(n);
  cell_start.assign(n_cells + 1, 0);
  auto cell_index = [&](int k, double v) {
    const int c = static_cast<int>(std::floor((v - d.lo[k]) * inv_h[k]));
    return std::clamp(c, 0, nc[k] - 1);
  };
  for (std::size_t i = 0; i < n; ++i)
  {
    const std::uint32_t c = cell_index(0, p.x[i]) + nc[0] * (cell_index(1, p.y[i]) +
                                                             nc[1] * cell_index(2, p.z[i]));
    cell_of[i] = c;
    ++cell_start[c + 1];
  }
  for (std::size_t c = 0; c < n_cells; ++c)
    cell_start[c + 1] += cell_start[c];
  cell_particles.resize(n);
  cell_fill.assign(cell_start.begin(), cell_start.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    cell_particles[cell_fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);

  // Keep the previous list for the history carry-over.
  old_offset.swap(offset);
  old_neighbour.swap(neighbour);
  old_hx.swap(hx);
  old_hy.swap(hy);
  old_hz.swap(hz);
  const bool carry = old_offset.size() == n + 1;
  offset.resize(n + 1);
  neighbour.clear();
  image.clear();
  hx.clear();
  hy.clear();
  hz.clear();

  offset[0] = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    const int c0 = cell_of[i] % nc[0];
    const int c1 = (cell_of[i] / nc[0]) % nc[1];
    const int c2 = cell_of[i] / (nc[0] * nc[1]);
    const double xi = p.x[i], yi = p.y[i], zi = p.z[i], ri = p.radius[i] + range_plus_skin;
    const bool i_glued = p.group[i] != free_particle;
    row.clear();
    for (int oz = -1; oz <= 1; ++oz)
    {
      int cz = c2 + oz, mz = 0;
      if (cz < 0 || cz >= nc[2])
      {
        if (!d.periodic[2]) continue;
        mz = cz < 0 ? -1 : 1;
        cz -= mz * nc[2];
      }
      for (int oy = -1; oy <= 1; ++oy)
      {
        int cy = c1 + oy, my = 0;
        if (cy < 0 || cy >= nc[1])
        {
          if (!d.periodic[1]) continue;
          my = cy < 0 ? -1 : 1;
          cy -= my * nc[1];
        }
        for (int ox = -1; ox <= 1; ++ox)
        {
          int cx = c0 + ox, mx = 0;
          if (cx < 0 || cx >= nc[0])
          {
            if (!d.periodic[0]) continue;
            mx = cx < 0 ? -1 : 1;
            cx -= mx * nc[0];
          }
          const std::uint8_t code = image_code(mx, my, mz);
          const Vec3& s = shift[code];
          const std::size_t c = cx + static_cast<std::size_t>(nc[0]) * (cy + nc[1] * cz);
          for (std::uint32_t q = cell_start[c]; q < cell_start[c + 1]; ++q)
          {
            const std::uint32_t j = cell_particles[q];
            if (j <= i || (i_glued && p.group[j] != free_particle))
              continue;
            const double dx = xi - p.x[j] + s.x, dy = yi - p.y[j] + s.y, dz = zi - p.z[j] + s.z;
            const double cut = ri + p.radius[j];
            if (dx * dx + dy * dy + dz * dz < cut * cut)
              row.emplace_back(j, code);
          }
        }
      }
    }
    std::sort(row.begin(), row.end());
    // Merge with the old row (both sorted by j) to carry the history.
    std::uint32_t e_old = carry ? old_offset[i] : 0;
    const std::uint32_t e_end = carry ? old_offset[i + 1] : 0;
    for (const auto& [j, code] : row)
    {
      while (e_old < e_end && old_neighbour[e_old] < j)
        ++e_old;
      neighbour.push_back(j);
      image.push_back(code);
      if (e_old < e_end && old_neighbour[e_old] == j)
      {
        hx.push_back(old_hx[e_old]);
        hy.push_back(old_hy[e_old]);
        hz.push_back(old_hz[e_old]);
      }
      else
      {
        hx.push_back(0);
        hy.push_back(0);
        hz.push_back(0);
      }
    }
    offset[i + 1] = static_cast<std::uint32_t>(neighbour.size());
  }
  ++builds;
}

std::vector<std::array<std::uint32_t, 3>> NeighbourList::brute_force(const ParticleSet& p,
                                                                     const Domain& d, double range,
                                                                     double skin)
{
  std::array<Vec3, 27> shift;
  compute_shifts(d, shift);
  std::vector<std::array<std::uint32_t, 3>> pairs;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j)
      if (p.group[i] == free_particle || p.group[j] == free_particle)
        for (std::uint32_t code = 0; code < 27; ++code)
      {
        const int m[3] = {int(code % 3) - 1, int(code / 3 % 3) - 1, int(code / 9) - 1};
        bool allowed = true;
        for (int k = 0; k < 3; ++k)
          allowed = allowed && (m[k] == 0 || d.periodic[k]);
        if (!allowed)
          continue;
        const Vec3 s = p.position(i) - p.position(j) + shift[code];
        const double cut = p.radius[i] + p.radius[j] + range + skin;
        if (norm2(s) < cut * cut)
          pairs.push_back({i, j, code});
      }
  return pairs;
}

}  // namespace viscol::dem
