// The batched lubricated near-pair kernel (dem/lubricated_pair_batch.h) against the per-row
// kernel, and its branch-free lubrication twins (dem/contact/lubrication.h) against the
// references.

#include "dem/contact/lubrication.h"
#include "dem/simulation.h"
#include "helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

using namespace viscol::dem;

TEST(Lubrication, BranchFreeTwinsMatchTheReference)
{
  // log_branch_free_fused against std::log and log_branch_free; lubrication_coefficients_select
  // against lubrication_coefficients (the formulas of Eq. 2.2a,b / 2.3 / 2.5) for random radii
  // and gaps from 1e-3 gap_min to gap_max, for every reading of the keys.
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 20000; ++k)
  {
    const double x = std::exp(-30 + 40 * u(gen));
    EXPECT_NEAR(log_branch_free_fused(x), std::log(x), 1e-15 * std::max(1.0, std::abs(std::log(x))));
    EXPECT_NEAR(log_branch_free_fused(x), log_branch_free(x), 1e-15 * std::max(1.0, std::abs(std::log(x))));
  }
  int n_checked = 0;
  for (const bool use_G_f : {true, false})
    for (const bool tangential : {true, false})
      for (const bool tangential_G_f : {true, false})
        for (const auto form :
             {TangentialLubricationForm::sphere_wall, TangentialLubricationForm::sphere_sphere})
        {
          Lubrication l;
          l.eta_f = 0.3;
          l.gap_min = 2.5e-5;
          l.gap_max = 2.5e-3;
          l.use_G_f = use_G_f;
          l.tangential = tangential;
          l.tangential_G_f = tangential_G_f;
          l.tangential_form = form;
          const double V = l.volume();
          for (int k = 0; k < 2000; ++k)
          {
            const double ri = 1e-3 * (1 + 0.5 * u(gen)), rj = 1e-3 * (1 + 0.5 * u(gen));
            const double gap = l.gap_min * std::pow(10.0, -3 + 5 * u(gen));
            if (gap >= l.gap_max)
              continue;
            const LubricationPairConstants c = LubricationPairConstants::from(l, V, ri, rj);
            const LubricationCoefficients ref = lubrication_coefficients(l, V, ri, rj, gap);
            const LubricationCoefficients sel =
                lubrication_coefficients_select(c, l.gap_min, gap, tangential, tangential_G_f);
            const LubricationCoefficients cached =
                lubrication_coefficients_cached(c, l.gap_min, gap, tangential, tangential_G_f);
            EXPECT_NEAR(sel.normal, ref.normal, 1e-13 * ref.normal);
            EXPECT_NEAR(sel.tangential, ref.tangential, 1e-13 * std::abs(ref.normal));
            EXPECT_NEAR(sel.normal, cached.normal, 1e-15 * cached.normal);
            EXPECT_NEAR(sel.tangential, cached.tangential, 1e-15 * std::abs(cached.normal));
            if (!tangential)
            {
              EXPECT_EQ(sel.tangential, 0.0);
            }
            ++n_checked;
          }
        }
  EXPECT_GT(n_checked, 30000);
}

namespace
{
// 1210 grains on a compressed lattice in a periodic box with random sizes (0.94-1 d) and
// velocities: about half of the near pairs touch, the others lubricate across gaps from 0 to
// ~6 % of d (gap_min 1 % d), grains approach, separate and slide; the list rebuilds.
Simulation wet_lattice(const Lubrication& l)
{
  SimulationSettings s;
  const double d = 2e-3, a = 0.985 * d;
  const int nx = 11, ny = 11, nz = 10;
  s.domain.lo = {0, 0, 0};
  s.domain.hi = {nx * a, ny * a, nz * a};
  s.domain.periodic = {true, true, true};
  s.contact.youngs_modulus = test::E_grain;
  s.contact.poisson_ratio = test::nu_grain;
  s.contact.mu_p = 0.3;
  s.contact.alpha = 0.5;
  s.dt = 1.5e-7;
  s.lubrication = l;
  Simulation sim(s);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> r(0.47 * d, 0.5 * d), v(-2.5, 2.5);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k)
        sim.particles().add({(i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a}, r(rng), test::rho_grain,
                            {v(rng), v(rng), v(rng)}, {500 * v(rng), 500 * v(rng), 500 * v(rng)});
  return sim;
}
}  // namespace

TEST(LubricatedPairBatch, GivesThePerRowTrajectoryBitForBit)
{
  // Every reading of the lubrication keys, the far pairs every step or held (interval 5, held
  // geometry): 300 steps with the batched near kernel and with the per-row one give the same
  // positions, velocities, spins and wall-free forces to the bit.
  struct Reading
  {
    const char* name;
    bool tangential, tangential_G_f, in_contact, use_G_f;
    TangentialLubricationForm form;
    int far_interval;
    double geometry_accuracy;
  };
  const auto paper = TangentialLubricationForm::sphere_wall;
  const auto spheres = TangentialLubricationForm::sphere_sphere;
  const Reading readings[] = {
      {"default (G_f^2 on F_t, paper form, held far pairs)", true, true, true, true, paper, 5, 0.01},
      {"Eq. 2.2b as printed", true, false, true, true, paper, 5, 0.01},
      {"sphere_sphere form", true, true, true, true, spheres, 5, 0.01},
      {"sphere_sphere, no G_f on F_t", true, false, true, true, spheres, 1, 0.0},
      {"no lubrication in contact", true, true, false, true, paper, 5, 0.01},
      {"G_f = 1", true, true, true, false, paper, 5, 0.0},
      {"normal only", false, true, true, true, paper, 5, 0.01},
      {"normal only, G_f = 1, none in contact, every step", false, false, false, false, paper, 1,
       0.0},
  };
  for (const Reading& r : readings)
  {
    Lubrication l;
    l.eta_f = 2e-2;
    l.gap_min = 0.01 * 2e-3;
    l.gap_max = 0.2 * 2e-3;
    l.tangential = r.tangential;
    l.tangential_G_f = r.tangential_G_f;
    l.in_contact = r.in_contact;
    l.use_G_f = r.use_G_f;
    l.tangential_form = r.form;
    l.far_interval = r.far_interval;
    l.far_geometry_accuracy = r.geometry_accuracy;
    Simulation batched = wet_lattice(l), per_row = wet_lattice(l);
    per_row.set_per_row_lubricated_kernel(true);
    batched.initialise();
    per_row.initialise();
    int touching = 0, apart = 0;
    for (const PairRecord& q : batched.pairs())
      (q.overlap > 0 ? touching : apart) += 1;
    EXPECT_GT(touching, 300) << r.name;
    EXPECT_GT(apart, 3000) << r.name;
    for (int k = 0; k < 300; ++k)
    {
      batched.step();
      per_row.step();
    }
    EXPECT_GT(batched.neighbour_list().n_builds(), 1) << r.name << ": the run should rebuild";
    const ParticleSet& a = batched.particles();
    const ParticleSet& b = per_row.particles();
    int differ = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
      differ += a.x[i] != b.x[i] || a.y[i] != b.y[i] || a.z[i] != b.z[i] || a.vx[i] != b.vx[i] ||
                a.vy[i] != b.vy[i] || a.vz[i] != b.vz[i] || a.wx[i] != b.wx[i] ||
                a.wy[i] != b.wy[i] || a.wz[i] != b.wz[i] || a.fx[i] != b.fx[i] ||
                a.tz[i] != b.tz[i];
    EXPECT_EQ(differ, 0) << r.name << ": grains whose state differs";
    EXPECT_NE(a.vx[5], 0.0);
  }
}
