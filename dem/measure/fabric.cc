#include "dem/measure/fabric.h"

#include <algorithm>
#include <sstream>

namespace viscol::dem::measure
{
Coordination coordination(const ParticleSet& p, const std::vector<int>& contacts, double lo,
                          double hi, double area)
{
  constexpr double four_thirds_pi = 4.18879020478639098;
  Coordination c;
  double sum = 0, non_rattlers = 0, volume_NR = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    if (p.group[i] >= 0 || p.x[i] < lo || p.x[i] >= hi)
      continue;
    sum += contacts[i];
    if (contacts[i] >= 2)
    {
      non_rattlers += 1;
      volume_NR += four_thirds_pi * p.radius[i] * p.radius[i] * p.radius[i];
    }
    ++c.n;
  }
  if (c.n)
  {
    c.Z_c = sum / static_cast<double>(c.n);
    c.x_NR = non_rattlers / static_cast<double>(c.n);
  }
  const double volume = (hi - lo) * area;
  if (volume > 0)
    c.phi_NR = volume_NR / volume;
  return c;
}

StrongNetwork strong_network_measures(const ParticleSet& p, const std::vector<PairRecord>& pairs,
                                      double lo, double hi)
{
  StrongNetwork s;
  const auto in_slab = [&](std::size_t i) { return p.group[i] < 0 && p.x[i] >= lo && p.x[i] < hi; };
  double sum = 0;
  for (const auto& r : pairs)
    if (r.overlap > 0 && (in_slab(r.i) || in_slab(r.j)))
    {
      sum += norm(r.contact_force);
      ++s.contacts;
    }
  if (s.contacts == 0)
    return s;
  const double mean = sum / static_cast<double>(s.contacts);
  // Union-find over the grains of the strong contacts (path halving).
  std::vector<std::size_t> parent(p.size());
  for (std::size_t i = 0; i < parent.size(); ++i)
    parent[i] = i;
  const auto find = [&](std::size_t i) {
    while (parent[i] != i)
      i = parent[i] = parent[parent[i]];
    return i;
  };
  std::vector<char> member(p.size(), 0);
  double strong_sum = 0;
  for (const auto& r : pairs)
  {
    if (!(r.overlap > 0 && (in_slab(r.i) || in_slab(r.j))))
      continue;
    const double f = norm(r.contact_force);
    if (f < mean)
      continue;
    ++s.strong;
    strong_sum += f;
    member[r.i] = member[r.j] = 1;
    parent[find(r.i)] = find(r.j);
  }
  std::vector<std::size_t> size(p.size(), 0);
  std::size_t grains = 0, largest = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (member[i])
    {
      ++grains;
      largest = std::max(largest, ++size[find(i)]);
    }
  s.contact_share = static_cast<double>(s.strong) / static_cast<double>(s.contacts);
  s.force_share = sum > 0 ? strong_sum / sum : 0;
  s.largest_cluster = grains ? static_cast<double>(largest) / static_cast<double>(grains) : 0;
  s.strong_degree = grains ? 2.0 * static_cast<double>(s.strong) / static_cast<double>(grains) : 0;
  return s;
}

std::vector<ForceChain> strong_network(const ParticleSet& p, const std::vector<PairRecord>& pairs,
                                       double& mean_force)
{
  double sum = 0;
  std::size_t n = 0;
  for (const auto& r : pairs)
    if (r.overlap > 0)
    {
      sum += norm(r.contact_force);
      ++n;
    }
  mean_force = n ? sum / static_cast<double>(n) : 0;
  std::vector<ForceChain> out;
  for (const auto& r : pairs)
  {
    const double f = norm(r.contact_force);
    if (r.overlap > 0 && f >= mean_force)
    {
      const Vec3 a = p.position(r.i);
      out.push_back({a, a - r.branch, f});
    }
  }
  return out;
}

namespace
{
void points_block(std::ostringstream& s, const std::vector<Vec3>& pts)
{
  s << "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto& q : pts)
    s << q.x << ' ' << q.y << ' ' << q.z << '\n';
  s << "</DataArray></Points>\n";
}
}  // namespace

std::string force_network_vtp(const std::vector<ForceChain>& chains)
{
  std::ostringstream s;
  s.precision(9);
  std::vector<Vec3> pts;
  for (const auto& c : chains)
  {
    pts.push_back(c.a);
    pts.push_back(c.b);
  }
  s << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\">\n<PolyData>\n"
    << "<Piece NumberOfPoints=\"" << pts.size() << "\" NumberOfLines=\"" << chains.size()
    << "\">\n";
  points_block(s, pts);
  s << "<Lines><DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < chains.size(); ++k)
    s << 2 * k << ' ' << 2 * k + 1 << '\n';
  s << "</DataArray><DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < chains.size(); ++k)
    s << 2 * (k + 1) << '\n';
  s << "</DataArray></Lines>\n<CellData Scalars=\"force\">"
    << "<DataArray type=\"Float64\" Name=\"force\" format=\"ascii\">\n";
  for (const auto& c : chains)
    s << c.force << '\n';
  s << "</DataArray></CellData>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  return s.str();
}

std::string particles_vtp(const ParticleSet& p)
{
  std::ostringstream s;
  s.precision(9);
  std::vector<Vec3> pts(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    pts[i] = p.position(i);
  s << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\">\n<PolyData>\n"
    << "<Piece NumberOfPoints=\"" << p.size() << "\" NumberOfVerts=\"" << p.size() << "\">\n";
  points_block(s, pts);
  s << "<Verts><DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < p.size(); ++i)
    s << i << '\n';
  s << "</DataArray><DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < p.size(); ++i)
    s << i + 1 << '\n';
  s << "</DataArray></Verts>\n<PointData Scalars=\"radius\">"
    << "<DataArray type=\"Float64\" Name=\"radius\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < p.size(); ++i)
    s << p.radius[i] << '\n';
  s << "</DataArray><DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" "
       "format=\"ascii\">\n";
  for (std::size_t i = 0; i < p.size(); ++i)
    s << p.vx[i] << ' ' << p.vy[i] << ' ' << p.vz[i] << '\n';
  s << "</DataArray><DataArray type=\"Int32\" Name=\"group\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < p.size(); ++i)
    s << p.group[i] << '\n';
  s << "</DataArray></PointData>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  return s.str();
}

}  // namespace viscol::dem::measure
