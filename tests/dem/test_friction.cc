// Oblique impact, sliding and the tangential history (tests/dem).

#include "dem/contact/hertz_mindlin.h"
#include "helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace viscol::dem;
using namespace viscol::dem::test;

namespace
{
constexpr double R = 1.25e-3;

Vec3 angular_momentum(const ParticleSet& p)
{
  Vec3 L;
  for (std::size_t i = 0; i < p.size(); ++i)
    L += p.mass[i] * cross(p.position(i), p.velocity(i)) + (1.0 / p.inv_inertia[i]) * p.omega(i);
  return L;
}
}  // namespace

TEST(Friction, HistoryRotatesWithTheContact)
{
  // A history spring in the tangent plane follows a rotating normal with its length kept.
  Vec3 xi{0, 2e-7, 0};
  const int steps = 900;
  const double total = 0.5 * pi;
  for (int k = 1; k <= steps; ++k)
  {
    const double a = total * k / steps;
    project_history(xi, {std::cos(a), std::sin(a), 0});
  }
  // Kept to rounding: about 1e-16 of the length per step while the normal turns (the factor is
  // computed from the analytic length after projection, hertz_mindlin.h): 8e-14 after 900.
  EXPECT_NEAR(norm(xi), 2e-7, 2e-7 * 2e-13);
  EXPECT_NEAR(xi.x, -2e-7, 1e-12);  // rotated by 90 degrees with the normal
  EXPECT_NEAR(xi.y, 0, 1e-12);
  // A component along the new normal is removed, the length is kept.
  Vec3 h{1, 1, 0};
  project_history(h, {1, 0, 0});
  EXPECT_NEAR(h.x, 0, 1e-15);
  EXPECT_NEAR(h.y, std::sqrt(2.0), 1e-15);
}

TEST(Friction, CoulombCapAndTruncation)
{
  HertzMindlinCoefficients c = HertzMindlinCoefficients::from({29e9, 0.2, 0.1, 0.5, false});
  const HertzMindlinPair p = hertz_mindlin_pair(c, 6.25e-4, 1e-5);
  Vec3 xi{1e-6, 0, 0};
  const double d = 1e-7, sd = std::sqrt(d);
  const double fn = hertz_tsuji_normal(p, d, sd, 0, false);
  const Vec3 ft = mindlin_tangential(p, c, xi, {0, 0, 1}, {0.01, 0, 0}, sd, fn, 1e-8);
  EXPECT_NEAR(norm(ft), 0.1 * fn, 1e-12 * fn);
  EXPECT_LT(ft.x, 0);
  // The truncated spring plus the dashpot reproduce the capped force.
  const Vec3 again = -p.k_t * sd * xi - p.eta_t * std::sqrt(sd) * Vec3{0.01, 0, 0};
  EXPECT_NEAR(again.x, ft.x, 1e-12 * fn);
}

TEST(Friction, BranchFreeKernelsMatchTheReference)
{
  // The twins the dry pair kernel vectorises (hertz_tsuji_normal_select, project_history_select,
  // mindlin_tangential_select) give the reference kernels' forces and histories on random
  // contacts: sticking and sliding, a zero history, the series and the exact length factor,
  // attractive normal forces. (They differ from the reference only in which products are fused,
  // so by rounding; the batched pair loop is compared with the per-row one on whole runs.)
  const HertzMindlinCoefficients c = HertzMindlinCoefficients::from({29e9, 0.2, 0.1, 0.5, false});
  std::mt19937_64 gen(33);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto unit = [&] {
    const double ct = 2 * u(gen) - 1, ph = 2 * pi * u(gen), st = std::sqrt(1 - ct * ct);
    return Vec3{st * std::cos(ph), st * std::sin(ph), ct};
  };
  const auto tangent = [&](const Vec3& n) {
    const Vec3 a = unit();
    return a - dot(a, n) * n;
  };
  const auto close = [](const Vec3& a, const Vec3& b) {
    const double scale = std::max(norm(b), 1e-300);
    return std::abs(a.x - b.x) <= 1e-14 * scale && std::abs(a.y - b.y) <= 1e-14 * scale &&
           std::abs(a.z - b.z) <= 1e-14 * scale;
  };
  int sliding = 0, sticking = 0, zero = 0, exact_factor = 0, series = 0;
  const int contacts = 20000;
  for (int k = 0; k < contacts; ++k)
  {
    const HertzMindlinPair p = hertz_mindlin_pair(c, 6e-4 * (0.5 + u(gen)), 1e-5 * (0.5 + u(gen)));
    const Vec3 n = unit();
    const double d = 1e-8 * std::pow(1e3, u(gen)), sd = std::sqrt(d);
    // Damping of up to half the elastic force either way (no cancellation beyond a factor 2),
    // or a normal force pulling at twice the elastic one (no tangential force then).
    const double elastic = p.k_n * d * sd, damping_rate = p.eta_n * std::sqrt(sd);
    const double d_dot =
        (u(gen) < 0.9 ? 0.5 * (2 * u(gen) - 1) : -3.0) * elastic / damping_rate;
    const double fn = hertz_tsuji_normal(p, d, sd, d_dot, false);
    EXPECT_NEAR(hertz_tsuji_normal_select(p, d, sd, d_dot, false), fn, 1e-14 * std::abs(fn));
    EXPECT_EQ(hertz_tsuji_normal_select(p, d, sd, -1e3, true), 0.0);
    const double dt = 2e-7;
    const Vec3 vt = (0.3 * u(gen)) * tangent(n);
    // A history whose spring force is 0-2 times the Coulomb cap, with a normal component
    // (the contact turned) of relative size 1e-8..1 (s below and above the series' 1e-4).
    Vec3 xi0;
    if (u(gen) < 0.1)
      ++zero;
    else
    {
      const double len = 2 * u(gen) * c.mu_p * std::abs(fn) / (p.k_t * sd);
      const Vec3 t = tangent(n);
      xi0 = (len / std::max(norm(t), 1e-300)) * (t + (std::pow(1e-8, u(gen))) * n);
      const double pn = dot(xi0, n);
      (pn * pn / norm2(xi0) < 1e-4 ? series : exact_factor)++;
    }
    Vec3 xa = xi0, xb = xi0;
    const Vec3 fa = mindlin_tangential(p, c, xa, n, vt, sd, fn, dt);
    const Vec3 fb = mindlin_tangential_select(p, c, xb, n, vt, sd, fn, dt);
    const double f_max = c.mu_p * std::max(fn, 0.0);
    (norm2(fa) >= f_max * f_max * (1 - 1e-12) ? sliding : sticking)++;
    EXPECT_TRUE(close(fb, fa)) << k;
    EXPECT_TRUE(close(xb, xa)) << k;
    Vec3 ha = xi0, hb = xi0;
    project_history(ha, n);
    project_history_select(hb, n);
    EXPECT_TRUE(close(hb, ha)) << k;
  }
  // Every branch was taken, many times.
  EXPECT_GT(sliding, 1000);
  EXPECT_GT(sticking, 1000);
  EXPECT_GT(zero, 1000);
  EXPECT_GT(series, 1000);
  EXPECT_GT(exact_factor, 1000);
}

TEST(Friction, ObliqueSlidingImpact)
{
  // Elastic normal (alpha = 0) so the normal force is never attractive; the tangential speed is
  // large enough for sliding throughout: tangential impulse = mu_p x normal impulse, and the
  // angular momentum of the pair is conserved to round-off.
  const double un = 0.1, ut = 1.0, mu = 0.1;
  SimulationSettings s = two_sphere_settings(0.0, 5e-9);
  s.contact.mu_p = mu;
  Simulation sim(s);
  sim.particles().add({-R - 1e-9, 0, 0}, R, rho_grain, {0.5 * un, 0.5 * ut, 0});
  sim.particles().add({R + 1e-9, 0, 0}, R, rho_grain, {-0.5 * un, -0.5 * ut, 0});
  sim.initialise();
  const Vec3 L0 = angular_momentum(sim.particles());
  const Vec3 p0 = sim.particles().velocity(0);
  double worst_ratio = 0, max_L_err = 0, Jn = 0, Jt = 0;
  for (int k = 0; k < 20000 && (k < 10 || overlap01(sim) > 0); ++k)
  {
    sim.step();
    for (const auto& pr : sim.pairs())
    {
      const Vec3 n = (1.0 / norm(pr.branch)) * pr.branch;
      const double fn = dot(pr.contact_force, n);
      const double ft = norm(pr.contact_force - fn * n);
      if (fn > 0)
        worst_ratio = std::max(worst_ratio, ft / (mu * fn));
      Jn += s.dt * fn;
      Jt += s.dt * ft;
    }
    max_L_err = std::max(max_L_err, norm(angular_momentum(sim.particles()) - L0));
  }
  const double m = sim.particles().mass[0];
  const Vec3 J = m * (sim.particles().velocity(0) - p0);  // impulse on 0
  // e = 1 would reverse the normal velocity (J_n = m un) for a fixed normal; the normal turns
  // during the contact, which takes a few per cent of it here.
  EXPECT_NEAR(J.x, -m * un, 0.05 * m * un);
  // In the contact frame (the normal turns by ~0.007 rad as the grains slide past each other).
  EXPECT_NEAR(Jt / Jn, mu, 1e-3 * mu);
  EXPECT_NEAR(Jn, -J.x, 1e-3 * m * un);
  EXPECT_LE(worst_ratio, 1.0 + 1e-12);
  EXPECT_LT(max_L_err, 1e-12 * m * R * ut);
}

TEST(Friction, SlidingBallOnFlatWallRollsAtFiveSevenths)
{
  // A ball launched without spin on a flat wall under gravity slides (deceleration mu g) until
  // v = 5/7 v0 and then rolls without slip (solid sphere, I = 2/5 m R^2).
  const double v0 = 0.2, mu = 0.3, g = 9.81;
  SimulationSettings s = two_sphere_settings(1.0, 4e-7);
  s.impact_speed = 0.01;  // resting on the wall
  s.gravity = {0, 0, -g};
  Simulation sim(s);
  const double r = R;
  const double m = rho_grain * 4.0 / 3.0 * pi * r * r * r;
  const double k_n = 4.0 / 3.0 * std::sqrt(r) * effective_youngs_modulus(E_grain, nu_grain);
  const double d_static = std::pow(m * g / k_n, 2.0 / 3.0);
  sim.particles().add({0, 0, r - d_static}, r, rho_grain, {v0, 0, 0});
  FlatWall w;
  w.point = {0, 0, 0};
  w.normal = {0, 0, 1};
  w.mu = mu;
  sim.add_flat_wall(w);
  const double t_slide = 2.0 * v0 / (7.0 * mu * g);
  sim.run(static_cast<long>(0.5 * t_slide / s.dt));
  EXPECT_NEAR(sim.particles().vx[0], v0 - mu * g * sim.time(), 0.01 * v0);
  sim.run(static_cast<long>(1.0 * t_slide / s.dt));
  EXPECT_NEAR(sim.particles().vx[0], 5.0 / 7.0 * v0, 0.005 * v0);
  EXPECT_NEAR(sim.particles().wy[0] * r, 5.0 / 7.0 * v0, 0.005 * v0);
  EXPECT_NEAR(sim.flat_wall(0).force.z, -m * g, 0.01 * m * g);
}
