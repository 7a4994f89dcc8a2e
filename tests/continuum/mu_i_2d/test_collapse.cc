// Column collapses on coarse meshes: phase volume kept, a heap above repose relaxes to it,
// settings that cannot work are refused.
#include "continuum/mu_i_2d/collapse.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace viscol;
using namespace viscol::mu_i_2d;

namespace
{
/// Largest x with h >= threshold.
double front(const SurfaceProfile& p, double threshold)
{
  double xf = 0;
  for (std::size_t j = 0; j < p.x.size(); ++j)
    if (p.h[j] >= threshold)
      xf = p.x[j];
  return xf;
}

Settings coarse()
{
  Settings s;
  s.cells_per_height = 8;
  s.adaptive_levels = 1;
  s.end_time = 0.3;
  s.vtu_interval = 0;
  return s;
}
}  // namespace

TEST(MuI2dCollapse, DefaultColumnKeepsItsVolume)
{
  Settings s = coarse();
  ColumnGeometry column;
  Material material;
  CollapseIO io;
  io.log = [](const std::string& l) { std::printf("%s\n", l.c_str()); };
  const CollapseRun r = run_collapse(s, material, column, rheology::RheologyLaw::paper_default(),
                                     MPI_COMM_WORLD, io);
  std::printf("collapse: %lu steps, t = %.3f s, rest %d, %.1f s wall, volume error %.2e, front "
              "%.4f m\n", r.steps, r.final_time, int(r.reached_rest), r.wall_seconds,
              r.max_phase_volume_error, front(r.history.back(), 1e-3));
  std::printf("timings: assemble %.1f solve %.1f phase %.1f adapt %.1f s\n", r.time_assemble,
              r.time_solve, r.time_phase, r.time_adapt);
  for (const auto& p : r.history)
    if (std::fmod(p.time + 1e-9, 0.1) < 0.011)
      std::printf("  t %.3f front %.4f\n", p.time, front(p, 1e-3));
  EXPECT_LT(r.max_phase_volume_error, 5e-3);
  // The depth integral of c: its midpoint sum over the columns is int c (the Q2 phase varies
  // within a cell, so the midpoint rule in x is not exact); the default thickness drops the
  // halo (m <= eps ln 2) and keeps the rest; the c = 1/2 contour misses the thin front.
  ASSERT_EQ(r.final_profiles.size(), 3u);
  EXPECT_EQ(r.final_profiles[0].first, "thickness");
  EXPECT_EQ(r.final_profiles[1].first, "depth-integral");
  EXPECT_EQ(r.final_profiles[2].first, "contour");
  const auto midpoint_volume = [](const SurfaceProfile& p) {
    double v = 0;
    for (double h : p.h)
      v += h * (p.x[1] - p.x[0]);
    return v;
  };
  const double V = r.phase_volume.back();
  double e[3];
  for (int k = 0; k < 3; ++k)
    e[k] = std::abs(midpoint_volume(r.final_profiles[k].second) - V) / V;
  std::printf("profile volume vs int c at %.2f s: thickness %.2e, depth integral %.2e, "
              "c = 1/2 contour %.2e\n", r.final_time, e[0], e[1], e[2]);
  EXPECT_LT(e[1], 1e-3);
  EXPECT_LT(e[0], e[2]);
  for (std::size_t j = 0; j < r.history.back().h.size(); ++j)
  {
    EXPECT_LE(r.final_profiles[0].second.h[j], r.final_profiles[1].second.h[j]);
    EXPECT_GE(r.final_profiles[0].second.h[j], 0.0);
  }
}

TEST(MuI2dCollapse, SettingsThatCannotWorkAreRefused)
{
  ColumnGeometry column;
  Material material;
  Settings s;
  s.cfl = 1.5;
  EXPECT_THROW(validate(s, column, material), InputError);
  s = Settings();
  s.cells_per_height = 1000;  // 40 um cells for 1 mm grains
  EXPECT_THROW(validate(s, column, material), InputError);
  s = Settings();
  s.adaptive_levels = 6;
  s.cells_per_height = 8;  // coarse cells larger than the domain
  EXPECT_THROW(validate(s, column, material), InputError);
  column.channel_length = 0.9 * column.length;  // shorter than the column
  EXPECT_THROW(validate(Settings(), column, material), InputError);
}

TEST(MuI2dCollapse, IterativeFlowSolverGivesTheDirectAnswer)
{
  Settings s = coarse();
  s.end_time = 0.05;
  ColumnGeometry column;
  Material material;
  CollapseIO io;
  io.monitor_range = false;
  const auto law = rheology::RheologyLaw::paper_default();
  s.linear_solver = "direct";
  const CollapseRun direct = run_collapse(s, material, column, law, MPI_COMM_WORLD, io);
  s.linear_solver = "iterative";
  const CollapseRun iterative = run_collapse(s, material, column, law, MPI_COMM_WORLD, io);
  std::printf("direct: solve %.2f s; iterative: solve %.2f s, %lu solves, %.1f FGMRES iterations "
              "mean, %lu max\n", direct.time_solve, iterative.time_solve, iterative.flow_solves,
              double(iterative.flow_iterations) / double(iterative.flow_solves),
              iterative.flow_max_iterations);
  ASSERT_EQ(direct.steps, iterative.steps);
  EXPECT_EQ(direct.flow_solves, 0u);
  EXPECT_EQ(iterative.flow_solves, iterative.nonlinear_iterations);  // one solve per iterate
  EXPECT_GE(iterative.nonlinear_iterations, iterative.steps);
  const auto& a = direct.history.back().h;
  const auto& b = iterative.history.back().h;
  for (std::size_t j = 0; j < a.size(); ++j)
    EXPECT_NEAR(a[j], b[j], 1e-6) << "column " << j;
}

TEST(MuI2dCollapse, WarnsWhereTheCapCannotHoldTheDeposit)
{
  // Creep bound mu_s rho_g g H0^2 / (2 eta_max) against rest_speed (2e-3 m/s): the default
  // 25 mm FAM column with the paper's law (mu_s 0.265, rho_g 1998 kg/m^3) needs eta_max >= 812.
  Settings s;
  const ColumnGeometry column;
  const Material material;
  const auto law = rheology::RheologyLaw::paper_default();
  EXPECT_EQ(viscosity_cap_warning(s, material, column, law), "");  // default 1e4
  s.viscosity_cap = 1e2;
  const std::string w = viscosity_cap_warning(s, material, column, law);
  std::printf("%s\n", w.c_str());
  EXPECT_NE(w.find("mu_i_2d/viscosity_cap = 100 Pa s"), std::string::npos);
  EXPECT_NE(w.find("0.0162 m/s"), std::string::npos);
  EXPECT_NE(w.find("a cap >= 812 Pa s"), std::string::npos);
}
