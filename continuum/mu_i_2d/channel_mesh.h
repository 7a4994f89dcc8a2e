#pragma once
// The coarse mesh of the 2-D collapse read from a file (`mu_i_2d/mesh_file`, e.g.
// meshes/channel_step.msh) instead of the generated rectangle. deal.II GridIn, format by the
// file's extension (Gmsh .msh, version 2 or 4 ASCII).
//
// What the solver needs of it (each checked, InputError "mu_i_2d/mesh_file: why" otherwise):
//  * quadrilaterals that are axis-aligned rectangles with deal.II's vertex order (vertex 0 lower
//    left, 3 upper right): the surface profile and point probes map cells that way;
//  * x from 0 to column/channel_length, lowest z = 0, highest z above the column height;
//  * boundary ids (Gmsh physical line tags): 0 (untagged) or 1 wall (no slip, or free slip with
//    side_walls_free_slip: then vertical), 2 bed (mu_i_2d/bottom; horizontal faces only),
//    3 open top (traction free; the ambient may leave or enter). No other ids.
// Cells larger than `max_cell` (the coarse size H0/cells_per_height x 2^adaptive_levels) are
// refined globally until none is; the result is flattened into one coarse level.

#include <deal.II/grid/tria.h>

#include <string>

namespace viscol::mu_i_2d
{
struct ChannelMeshSpec
{
  std::string file;
  double length = 0.2;      // m, column/channel_length: the mesh's x extent
  double min_height = 0.04; // m: the mesh must reach above this (the column height H0)
  double max_cell = 0.01;   // m: refine globally until no cell side is longer
  bool walls_free_slip = false;
};

/// Reads, checks and refines the mesh into `out` (empty on entry). Returns the highest z (m).
double read_channel_mesh(const ChannelMeshSpec& spec, dealii::Triangulation<2>& out);

}  // namespace viscol::mu_i_2d
