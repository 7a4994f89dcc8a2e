// Neighbour list against brute force, periodic wrap, momentum conservation (tests/dem).

#include "dem/neighbour_list.h"
#include "helpers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

using namespace viscol::dem;
using namespace viscol::dem::test;

namespace
{
/// Random sequential addition of non-overlapping spheres, radii uniform in [r0, r1].
ParticleSet random_packing(const Domain& d, int n, double r0, double r1, unsigned seed)
{
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> U(0, 1);
  ParticleSet p;
  for (int tries = 0; static_cast<int>(p.size()) < n && tries < 200000; ++tries)
  {
    const double r = r0 + (r1 - r0) * U(gen);
    Vec3 x;
    for (int k = 0; k < 3; ++k)
      x[k] = d.lo[k] + (d.periodic[k] ? 0 : r) + U(gen) * (d.length(k) - (d.periodic[k] ? 0 : 2 * r));
    bool ok = true;
    for (std::size_t j = 0; j < p.size() && ok; ++j)
      ok = norm(d.separation(x, p.position(j))) > r + p.radius[j];
    if (ok)
      p.add(x, r, rho_grain);
  }
  return p;
}
}  // namespace

TEST(NeighbourList, EqualsBruteForceOnPolydispersePackings)
{
  const std::array<std::array<bool, 3>, 3> periodicities = {
      {{true, true, true}, {true, false, true}, {false, false, false}}};
  unsigned seed = 1;
  for (const auto& per : periodicities)
    for (double range : {0.0, 2.5e-3})
    {
      Domain d;
      d.lo = {0, 0, 0};
      d.hi = {0.03, 0.025, 0.035};
      d.periodic = per;
      const ParticleSet p = random_packing(d, 900, 0.5e-3, 1.5e-3, seed++);
      ASSERT_GT(p.size(), 800u);
      NeighbourList list;
      const double skin = 2e-4;
      list.build(p, d, range, skin);
      std::vector<std::array<std::uint32_t, 3>> from_list;
      for (std::uint32_t i = 0; i < p.size(); ++i)
        for (std::uint32_t e = list.offset[i]; e < list.offset[i + 1]; ++e)
          from_list.push_back({i, list.neighbour[e], list.image[e]});
      auto brute = NeighbourList::brute_force(p, d, range, skin);
      std::sort(from_list.begin(), from_list.end());
      std::sort(brute.begin(), brute.end());
      EXPECT_EQ(from_list, brute) << "range " << range;
      EXPECT_GT(brute.size(), range > 0 ? p.size() : 50u);
    }
}

TEST(NeighbourList, HistoryIsCarriedAcrossRebuilds)
{
  Domain d;
  d.hi = {0.02, 0.02, 0.02};
  ParticleSet p;
  p.add({0.005, 0.005, 0.005}, 1e-3, rho_grain);
  p.add({0.0069, 0.005, 0.005}, 1e-3, rho_grain);
  p.add({0.015, 0.015, 0.015}, 1e-3, rho_grain);
  p.add({0.015, 0.005, 0.015}, 1e-3, rho_grain);
  NeighbourList list;
  list.build(p, d, 0, 1e-4);
  ASSERT_EQ(list.n_entries(), 1u);
  list.hx[0] = 1.5e-7;
  p.set_position(3, {0.0051, 0.0069, 0.005});  // a new neighbour of particle 0
  list = NeighbourList(list);                   // copies keep the state
  list.build(p, d, 0, 1e-4);
  ASSERT_EQ(list.offset[1] - list.offset[0], 2u);
  EXPECT_EQ(list.neighbour[0], 1u);
  EXPECT_EQ(list.neighbour[1], 3u);
  EXPECT_EQ(list.hx[0], 1.5e-7);
  EXPECT_EQ(list.hx[1], 0);
}

TEST(Periodic, ParticleCrossesEveryFace)
{
  SimulationSettings s = two_sphere_settings(0.0, 2e-7);
  s.domain.lo = {0, 0, 0};
  s.domain.hi = {0.012, 0.012, 0.012};
  s.domain.periodic = {true, true, true};
  s.allow_unstable_time_step = true;
  s.dt = 1e-5;
  Simulation sim(s);
  const Vec3 x0{0.006, 0.006, 0.006}, v{3.1, -2.3, 1.7};  // m/s, crosses faces several times
  sim.particles().add(x0, 1e-3, rho_grain, v);
  sim.particles().add({0.001, 0.011, 0.011}, 1e-3, rho_grain, v);  // same v: never touch
  sim.run(2000);
  for (std::size_t i = 0; i < 2; ++i)
  {
    const Vec3 start = i == 0 ? x0 : Vec3{0.001, 0.011, 0.011};
    const Vec3 vel = v;
    for (int k = 0; k < 3; ++k)
    {
      double expected = std::fmod(start[k] + vel[k] * sim.time(), 0.012);
      if (expected < 0)
        expected += 0.012;
      double got = s.domain.wrap(k, sim.particles().position(i)[k]);
      double diff = std::abs(got - expected);
      diff = std::min(diff, 0.012 - diff);
      EXPECT_LT(diff, 1e-9) << i << " " << k;
    }
  }
}

TEST(Periodic, ContactAcrossAFaceEqualsInterior)
{
  // The same overlapping pair, once inside and once across the x face: the same forces.
  auto force_on_first = [](double shift) {
    SimulationSettings s = two_sphere_settings(0.5, 1e-8);
    s.domain.lo = {0, 0, 0};
    s.domain.hi = {0.02, 0.02, 0.02};
    s.domain.periodic = {true, true, false};
    Simulation sim(s);
    Domain d = s.domain;
    sim.particles().add({d.wrap(0, 0.010 + shift), 0.01, 0.01}, 1e-3, rho_grain, {0.05, 0.02, 0});
    sim.particles().add({d.wrap(0, 0.01199 + shift), 0.01, 0.01}, 1e-3, rho_grain, {-0.05, 0, 0});
    sim.initialise();
    return sim.particles().force(0);
  };
  const Vec3 a = force_on_first(0), b = force_on_first(0.009);
  EXPECT_GT(norm(a), 0);
  EXPECT_NEAR(a.x, b.x, 1e-9 * norm(a));
  EXPECT_NEAR(a.y, b.y, 1e-9 * norm(a));
}

TEST(Periodic, MomentumConservedToRoundOff)
{
  for (bool lubricated : {false, true})
  {
    SimulationSettings s = two_sphere_settings(0.9, 1e-7);
    s.domain.lo = {0, 0, 0};
    s.domain.hi = {0.016, 0.016, 0.016};
    s.domain.periodic = {true, true, true};
    if (lubricated)
    {
      s.lubrication.eta_f = 0.1;
      s.lubrication.gap_min = 2e-4;
      s.lubrication.gap_max = 2e-3;
    }
    Simulation sim(s);
    ParticleSet p = random_packing(s.domain, 250, 0.8e-3, 1.2e-3, 7);
    std::mt19937_64 gen(3);
    std::normal_distribution<double> N(0, 0.2);
    for (std::size_t i = 0; i < p.size(); ++i)
      sim.particles().add(p.position(i), p.radius[i], rho_grain, {N(gen), N(gen), N(gen)},
                          {100 * N(gen), 100 * N(gen), 100 * N(gen)});
    const Vec3 P0 = sim.particles().momentum();
    const double E0 = sim.particles().kinetic_energy();
    double scale = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      scale += sim.particles().mass[i] * norm(sim.particles().velocity(i));
    sim.run(3000);
    EXPECT_GT(sim.neighbour_list().n_builds(), 1u);
    const Vec3 P1 = sim.particles().momentum();
    EXPECT_LT(norm(P1 - P0), 1e-13 * scale) << "lubricated " << lubricated;
    EXPECT_LT(sim.particles().kinetic_energy(), 0.99 * E0);  // collisions happened
  }
}
