// The coarse mesh read from meshes/ (mu_i_2d/mesh_file): the channel rectangle as a file gives
// the generated mesh's collapse; a sill on the bed shortens the runout; meshes that do not fit
// the channel are refused.
#include "continuum/mu_i_2d/collapse.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

using namespace viscol;
using namespace viscol::mu_i_2d;

namespace
{
const std::string meshes = std::string(VISCOL_SOURCE_DIR) + "/meshes/";

/// 8 cells per H0 with one level: coarse 1 cm cells, as in the mesh files.
Settings coarse(double end_time)
{
  Settings s;
  s.cells_per_height = 8;
  s.adaptive_levels = 1;
  s.end_time = end_time;
  s.vtu_interval = 0;
  return s;
}

// The meshes of meshes/ are drawn for the 40 mm column's 0.2 m channel (the default column is
// 25 mm in a 0.125 m channel).
ColumnGeometry column40()
{
  ColumnGeometry c;
  c.length = c.height = 0.04;
  c.channel_length = 0.2;
  return c;
}

CollapseRun collapse(const Settings& s, const ColumnGeometry& column = column40())
{
  CollapseIO io;
  io.monitor_range = false;
  return run_collapse(s, Material(), column, rheology::RheologyLaw::paper_default(),
                      MPI_COMM_WORLD, io);
}

/// Largest x with h >= 1 mm.
double front(const SurfaceProfile& p)
{
  double xf = 0;
  for (std::size_t j = 0; j < p.x.size(); ++j)
    if (p.h[j] >= 1e-3)
      xf = p.x[j];
  return xf;
}
}  // namespace

TEST(MuI2dMesh, RectangleFromFileGivesTheGeneratedCollapse)
{
  Settings s = coarse(0.1);
  const CollapseRun generated = collapse(s);
  s.mesh_file = meshes + "channel_rectangle.msh";
  const CollapseRun file = collapse(s);
  std::printf("front at 0.1 s: generated %.12g m, file %.12g m; cells %lu / %lu\n",
              front(generated.history.back()), front(file.history.back()), generated.max_cells,
              file.max_cells);
  EXPECT_EQ(generated.steps, file.steps);
  EXPECT_EQ(generated.max_cells, file.max_cells);
  EXPECT_NEAR(generated.h_fine, file.h_fine, 1e-15);  // the file's coordinates are rounded
  ASSERT_EQ(generated.history.back().h.size(), file.history.back().h.size());
  for (std::size_t j = 0; j < file.history.back().h.size(); ++j)
    EXPECT_NEAR(generated.history.back().h[j], file.history.back().h[j], 1e-9) << "column " << j;
}

TEST(MuI2dMesh, SillOnTheBedShortensTheRunout)
{
  // The flat bed's front at 0.3 s is 0.0938 m (MuI2dCollapse.DefaultColumnKeepsItsVolume), with
  // the sill 0.0762 m (default thickness profile; the c = 1/2 contour gave 0.0887 and 0.0713 m).
  Settings s = coarse(0.3);
  s.mesh_file = meshes + "channel_step.msh";
  const CollapseRun sill = collapse(s);
  const double xf_sill = front(sill.history.back());
  std::printf("front at 0.3 s: 1 cm sill at 0.07-0.08 m %.4f m (flat bed 0.0938 m); int c error %.2e\n",
              xf_sill, sill.max_phase_volume_error);
  EXPECT_LT(xf_sill, 0.085);  // held back by the sill
  EXPECT_GT(xf_sill, 0.07);   // but it reached it
  EXPECT_LT(sill.max_phase_volume_error, 5e-3);
}

TEST(MuI2dMesh, MeshesThatDoNotFitAreRefused)
{
  Settings s = coarse(0.01);
  s.mesh_file = meshes + "channel_step.msh";
  ColumnGeometry longer = column40();
  longer.channel_length = 0.3;  // the mesh ends at 0.2 m
  EXPECT_THROW(collapse(s, longer), InputError);
  ColumnGeometry taller = column40();
  taller.height = 0.05;  // the mesh is 0.05 m high: no room above the column
  EXPECT_THROW(collapse(s, taller), InputError);
  s.mesh_file = meshes + "no_such_mesh.msh";
  EXPECT_THROW(collapse(s), InputError);
  s.mesh_file = meshes + "channel_1d.msh";  // a 1-D mesh
  EXPECT_THROW(collapse(s), InputError);
}
