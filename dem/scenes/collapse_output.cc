#include "dem/scenes/collapse_output.h"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace viscol::dem
{
namespace
{
void header(std::ostringstream& s, std::size_t n_points, std::size_t n_lines)
{
  s << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
    << "<PolyData>\n<Piece NumberOfPoints=\"" << n_points << "\" NumberOfVerts=\"0\" NumberOfLines=\""
    << n_lines << "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
}

template <typename F>
void array(std::ostringstream& s, const char* name, int components, std::size_t n, F value)
{
  s << "<DataArray type=\"Float64\" Name=\"" << name << "\" NumberOfComponents=\"" << components
    << "\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i)
  {
    for (int c = 0; c < components; ++c)
      s << value(i, c) << ' ';
    s << '\n';
  }
  s << "</DataArray>\n";
}
}  // namespace

std::string surface_vtp(const SurfaceProfile& prof, double base_level, double y0)
{
  std::ostringstream s;
  s << std::setprecision(9);
  const std::size_t n = prof.x.size();
  header(s, n, n > 1 ? 1 : 0);
  s << "<Points>\n";
  array(s, "position", 3, n, [&](std::size_t i, int c) {
    return c == 0 ? prof.x[i] : (c == 1 ? y0 : base_level + prof.h[i]);
  });
  s << "</Points>\n<PointData Scalars=\"h\">\n";
  array(s, "h", 1, n, [&](std::size_t i, int) { return prof.h[i]; });
  s << "</PointData>\n";
  if (n > 1)
  {
    s << "<Lines>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < n; ++i)
      s << i << ' ';
    s << "\n</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n" << n
      << "\n</DataArray>\n</Lines>\n";
  }
  s << "</Piece>\n</PolyData>\n</VTKFile>\n";
  return s.str();
}

std::string pvd(const std::vector<std::pair<double, std::string>>& entries)
{
  std::ostringstream s;
  s << std::setprecision(9)
    << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (const auto& [t, f] : entries)
    s << "<DataSet timestep=\"" << t << "\" file=\"" << f << "\"/>\n";
  s << "</Collection>\n</VTKFile>\n";
  return s.str();
}

std::string surface_csv(const std::vector<SurfaceProfile>& profiles)
{
  std::ostringstream s;
  s << std::setprecision(9) << "time_s,x_m,h_m\n";
  for (const auto& p : profiles)
    for (std::size_t i = 0; i < p.x.size(); ++i)
      s << p.time << ',' << p.x[i] << ',' << p.h[i] << '\n';
  return s.str();
}

void CollapseWriter::surface(const SurfaceProfile& sp)
{
  std::ostringstream name;
  name << "surface_" << std::setw(4) << std::setfill('0') << surface_files.size() << ".vtp";
  out.write(name.str(), surface_vtp(sp, base, y0));
  surface_files.emplace_back(sp.time, name.str());
  out.write("surface.pvd", pvd(surface_files));
}

void CollapseWriter::finish(const std::vector<SurfaceProfile>& profiles) const
{
  out.write("surface.csv", surface_csv(profiles));
}

}  // namespace viscol::dem
