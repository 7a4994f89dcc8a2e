// The paper's granite in the cheap screening cell of docs/paper_reproduction.md (1000 grains,
// 8 d x 8 d periodic, kappa 1e3, target I_c 0.1, the command's defaults otherwise): dry, and wet
// at I_v 0.01 with the reading that reproduces the paper's wet laws (dem/tangential_G_f). The
// bands are the spread of three packings (seeds 1-3: dry mu_eff 0.342-0.347, phi_s 0.601-0.602;
// wet mu_eff 0.532-0.538, phi_s 0.574-0.577) widened to about three standard deviations, so a
// change of the physics that moves the cell out of them fails here. One thread: ~20 s dry,
// ~40 s wet on an idle core.

#include "coupling/common/material.h"
#include "coupling/common/parameters.h"
#include "dem/scenes/shear_cell.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

using namespace viscol;
using namespace viscol::dem;

namespace
{
/// The paper's Fig. 4a fit (Jop form) and Eqs. 3.1a, 3.2 with the paper's coefficients.
double mu_inert(double I_c) { return 0.265 + (0.625 - 0.265) / (1 + 0.35 / I_c); }
double eq_3_1a(double I_c, double I_v) { return mu_inert(I_c) + 1.1 / (1 + 0.05 / I_v); }
double eq_3_2(double I_c, double I_v)
{
  return 0.605 / ((1 + 0.25 * I_c) * (1 + 0.78 * std::pow(I_v, 0.5 + I_c)));
}

ShearCellResult granite_cell(double I_v, const std::vector<std::pair<std::string, std::string>>& extra)
{
  Parameters prm;
  Material::declare(prm);
  ShearCellSettings::declare(prm);
  const std::vector<std::pair<std::string, std::string>> base = {
      {"material/d_min", "2e-3"},           {"material/d_max", "3e-3"},
      {"material/mu_p", "0.1"},             {"material/restitution", "0.2"},
      {"material/eta_f", "0"},              {"shear_cell/n_particles", "1000"},
      {"shear_cell/lateral_size", "8"},     {"shear_cell/inertial_number", "0.1"},
      {"shear_cell/viscous_number", std::to_string(I_v)},
      {"shear_cell/stiffness_number", "1e3"}, {"shear_cell/min_stiffness_number", "1e3"}};
  for (const auto& [k, v] : base)
    prm.set(k, v);
  for (const auto& [k, v] : extra)
    prm.set(k, v);
  prm.check();
  // One thread, as the bands were measured (and ctest runs two tests at a time on two cores).
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const ShearCellResult r = run_shear_cell(ShearCellSettings::parse(prm), Material::parse(prm));
  omp_set_num_threads(threads);
  return r;
}
}  // namespace

TEST(PaperGranite, DryCellStaysInItsPackingBand)
{
  const ShearCellResult r = granite_cell(0, {});
  EXPECT_TRUE(r.steady);
  EXPECT_NEAR(r.mu_eff.value, 0.345, 0.012);
  EXPECT_NEAR(r.phi_s.value, 0.6014, 0.003);
  EXPECT_GT(r.I_c.value, 0.10);
  EXPECT_LT(r.I_c.value, 0.14);
  // Against the paper's dry fits at the measured I_c: this small cell reads mu 0.015 low and
  // phi 0.015 high.
  EXPECT_NEAR(r.mu_eff.value - mu_inert(r.I_c.value), -0.015, 0.015);
  EXPECT_NEAR(r.phi_s.value - 0.605 / (1 + 0.25 * r.I_c.value), 0.015, 0.005);
}

TEST(PaperGranite, WetCellWithGfOnTheTangentialTermMeetsEq31a)
{
  const ShearCellResult r = granite_cell(0.01, {{"dem/tangential_G_f", "true"}});
  EXPECT_TRUE(r.steady);
  EXPECT_NEAR(r.mu_eff.value, 0.536, 0.015);
  EXPECT_NEAR(r.phi_s.value, 0.5748, 0.004);
  // The paper's laws at the measured I_c, I_v, with the dry cell's own offsets (-0.015, +0.015).
  EXPECT_NEAR(r.mu_eff.value - eq_3_1a(r.I_c.value, r.I_v.value), -0.015, 0.02);
  EXPECT_NEAR(r.phi_s.value - eq_3_2(r.I_c.value, r.I_v.value), 0.015, 0.006);
  EXPECT_GT(r.tau_v.value, 0.05 * r.tau.value);
}
