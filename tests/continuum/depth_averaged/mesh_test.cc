// A channel mesh read from meshes/ with deal.II GridIn: graded cells, conservative transfer.
#include "continuum/depth_averaged/collapse.h"

#include <gtest/gtest.h>

using namespace viscol;
using namespace viscol::depth_averaged;

// meshes/channel_1d.msh is drawn for the 40 mm column's 0.2 m channel (the `column` default before
// it became 25 mm).
static ColumnGeometry column40()
{
  ColumnGeometry c;
  c.length = c.height = 0.04;
  c.channel_length = 0.2;
  return c;
}

TEST(Mesh, ChannelFromGmshFileRunsAndConservesMass)
{
  DepthAveragedSettings s;
  s.mesh_file = std::string(VISCOL_SOURCE_DIR) + "/meshes/channel_1d.msh";
  const auto law = rheology::RheologyLaw::paper_default();
  Solver graded(collapse_problem(s, column40(), Material{}, law), s.scheme);
  ASSERT_EQ(graded.n_cells(), 150);  // 100 cells of 1 mm, then 50 of 2 mm
  EXPECT_NEAR(graded.dx().front(), 1e-3, 1e-12);
  EXPECT_NEAR(graded.dx().back(), 2e-3, 1e-12);
  const double m0 = graded.mass();
  EXPECT_NEAR(m0, 0.04 * 0.04, 1e-15);
  EXPECT_NEAR(profile_volume(graded.profile()), m0, 1e-15);  // the profile integrates exactly
  s.mesh_file.clear();
  s.n_cells = 200;
  Solver uniform(collapse_problem(s, column40(), Material{}, law), s.scheme);
  graded.advance_to(0.3);
  uniform.advance_to(0.3);
  EXPECT_NEAR(graded.mass(), m0, 1e-13 * m0);
  EXPECT_NEAR(profile_volume(graded.profile()), graded.mass(), 1e-15);
  const double xg = front_position(graded.profile(), 1e-3), xu = front_position(uniform.profile(), 1e-3);
  EXPECT_NEAR(xg, xu, 0.005 * xu);
}
