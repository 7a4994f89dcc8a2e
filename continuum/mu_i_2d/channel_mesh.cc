#include "continuum/mu_i_2d/channel_mesh.h"

#include "coupling/common/parameters.h"

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace viscol::mu_i_2d
{
using namespace dealii;

namespace
{
[[noreturn]] void refuse(const std::string& file, const std::string& why)
{
  throw InputError("mu_i_2d/mesh_file: '" + file + "' " + why);
}
}  // namespace

double read_channel_mesh(const ChannelMeshSpec& spec, Triangulation<2>& out)
{
  Triangulation<2> in;
  {
    std::ifstream stream(spec.file);
    if (!stream)
      throw InputError("mu_i_2d/mesh_file: cannot open '" + spec.file + "'");
    GridIn<2> grid_in;
    grid_in.attach_triangulation(in);
    try
    {
      const std::string ext = spec.file.substr(spec.file.find_last_of('.') + 1);
      grid_in.read(stream, GridIn<2>::parse_format(ext));
    }
    catch (const std::exception&)
    {
      refuse(spec.file, "cannot be read as a 2-D quadrilateral mesh");
    }
  }
  const double tol = 1e-9 * spec.length;
  double x_min = std::numeric_limits<double>::max(), x_max = -x_min, z_min = x_min, z_max = -x_min;
  double largest = 0;
  for (const auto& cell : in.active_cell_iterators())
  {
    const Point<2> v0 = cell->vertex(0), v1 = cell->vertex(1), v2 = cell->vertex(2),
                   v3 = cell->vertex(3);
    const bool rectangle = std::abs(v0[0] - v2[0]) < tol && std::abs(v1[0] - v3[0]) < tol &&
                           std::abs(v0[1] - v1[1]) < tol && std::abs(v2[1] - v3[1]) < tol &&
                           v3[0] > v0[0] + tol && v3[1] > v0[1] + tol;
    if (!rectangle)
    {
      std::ostringstream m;
      m << "has a cell that is not an axis-aligned rectangle with its first vertex lower left (at "
        << v0[0] << ", " << v0[1] << " m)";
      refuse(spec.file, m.str());
    }
    x_min = std::min(x_min, v0[0]);
    z_min = std::min(z_min, v0[1]);
    x_max = std::max(x_max, v3[0]);
    z_max = std::max(z_max, v3[1]);
    largest = std::max({largest, v3[0] - v0[0], v3[1] - v0[1]});
    for (const unsigned int f : cell->face_indices())
    {
      if (!cell->face(f)->at_boundary())
        continue;
      const types::boundary_id id = cell->face(f)->boundary_id();
      const bool vertical = f < 2;  // faces 0, 1: x = const; 2, 3: z = const
      if (id > 3)
        refuse(spec.file, "has boundary id " + std::to_string(id) +
                              "; allowed: 0 or 1 wall, 2 bed, 3 open top");
      if (id == 2 && vertical)
        refuse(spec.file, "has a vertical bed face (id 2): the bed condition needs horizontal faces");
      if (id <= 1 && spec.walls_free_slip && !vertical)
        refuse(spec.file, "has a horizontal wall face (id 0/1): free-slip walls must be vertical");
    }
  }
  if (std::abs(x_min) > tol || std::abs(x_max - spec.length) > tol)
  {
    std::ostringstream m;
    m << "spans x from " << x_min << " to " << x_max << " m; column/channel_length is "
      << spec.length << " m and the mesh must start at x = 0";
    refuse(spec.file, m.str());
  }
  if (std::abs(z_min) > tol)
    refuse(spec.file, "must have its lowest point at z = 0");
  if (z_max < 1.05 * spec.min_height)
    refuse(spec.file, "is not higher than 1.05 column heights: the free surface needs room");
  unsigned int refinements = 0;
  for (double h = largest; h > spec.max_cell * (1 + 1e-9); h /= 2)
    ++refinements;
  in.refine_global(refinements);
  GridGenerator::flatten_triangulation(in, out);
  return z_max;
}

}  // namespace viscol::mu_i_2d
