// The batched dry pair kernel (dem/dry_pair_batch.h) against the reference contact kernels.

#include "dem/contact/hertz_mindlin.h"
#include "dem/dry_pair_batch.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

using namespace viscol::dem;

TEST(DryPairBatch, GivesTheReferenceForcesTorquesAndHistories)
{
  // 400 grains in a small box, one of them ten times larger (its row has more entries than a
  // batch holds), a half list of every pair within 10 % of contact, random velocities, spins and
  // histories (some zero, some tilted out of the tangent plane). The batch's forces, torques,
  // histories and overlap flag equal those of hertz_tsuji_normal and mindlin_tangential applied
  // pair by pair in list order (as pair_interaction does), to rounding.
  const int n = 400;
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> x(n), y(n), z(n), vx(n), vy(n), vz(n), wx(n), wy(n), wz(n), rad(n);
  const double box = 0.012;
  for (int i = 0; i < n; ++i)
  {
    x[i] = box * u(gen);
    y[i] = box * u(gen);
    z[i] = box * u(gen);
    rad[i] = 1e-3 * (0.5 + 0.25 * u(gen));
    vx[i] = 0.1 * (2 * u(gen) - 1);
    vy[i] = 0.1 * (2 * u(gen) - 1);
    vz[i] = 0.1 * (2 * u(gen) - 1);
    wx[i] = 100 * (2 * u(gen) - 1);
    wy[i] = 100 * (2 * u(gen) - 1);
    wz[i] = 100 * (2 * u(gen) - 1);
  }
  rad[3] = 5e-3;
  const HertzMindlinCoefficients hm =
      HertzMindlinCoefficients::from({29e9, 0.2, 0.1, 0.5, false});
  std::vector<std::uint32_t> off{0}, nb;
  std::vector<std::uint8_t> img;
  std::vector<double> kn, eta, hx, hy, hz;
  for (int i = 0; i < n; ++i)
  {
    for (int j = i + 1; j < n; ++j)
    {
      const Vec3 d{x[i] - x[j], y[i] - y[j], z[i] - z[j]};
      if (norm(d) > 1.1 * (rad[i] + rad[j]))
        continue;
      nb.push_back(j);
      img.push_back(0);
      const double R_eff = rad[i] * rad[j] / (rad[i] + rad[j]);
      const HertzMindlinPair p = hertz_mindlin_pair(hm, R_eff, 2e-5 * (0.5 + u(gen)));
      kn.push_back(p.k_n);
      eta.push_back(p.eta_n);
      // Spring forces of 0-2.5 times the Coulomb cap, or none.
      const double len = u(gen) < 0.2 ? 0.0 : 0.15 * std::abs(rad[i] + rad[j] - norm(d)) * u(gen);
      Vec3 h{2 * u(gen) - 1, 2 * u(gen) - 1, 2 * u(gen) - 1};
      const Vec3 nrm = (1.0 / norm(d)) * d;
      h -= (1 - std::pow(1e-6, u(gen))) * dot(h, nrm) * nrm;  // tilted by 1e-6..1
      h = (len / norm(h)) * h;
      hx.push_back(h.x);
      hy.push_back(h.y);
      hz.push_back(h.z);
    }
    off.push_back(static_cast<std::uint32_t>(nb.size()));
  }
  ASSERT_GT(off[4] - off[3], DryPairBatch::size);
  const Vec3 shift[1] = {{0, 0, 0}};
  const double dt = 2e-7, frac = 0.01;

  // Reference: pair by pair in list order.
  std::vector<double> rx(hx), ry(hy), rz(hz), F(6 * n, 0.0);
  double ratio = 0, max_force = 0;
  std::size_t flag_i = 0;
  int touching = 0, sliding = 0;
  for (int i = 0; i < n; ++i)
  {
    Vec3 fi, ti;
    for (std::uint32_t e = off[i]; e < off[i + 1]; ++e)
    {
      const std::uint32_t j = nb[e];
      const Vec3 d{x[i] - x[j], y[i] - y[j], z[i] - z[j]};
      const double dist = norm(d), overlap = rad[i] + rad[j] - dist;
      if (overlap <= 0)
      {
        rx[e] = ry[e] = rz[e] = 0;
        continue;
      }
      ++touching;
      const Vec3 nrm = (1.0 / dist) * d;
      const double ai = rad[i] - 0.5 * overlap, aj = rad[j] - 0.5 * overlap;
      const Vec3 v = Vec3{vx[i], vy[i], vz[i]} - Vec3{vx[j], vy[j], vz[j]} -
                     cross(ai * Vec3{wx[i], wy[i], wz[i]} + aj * Vec3{wx[j], wy[j], wz[j]}, nrm);
      const double vn = dot(v, nrm);
      const HertzMindlinPair p = hertz_mindlin_pair_from(hm, kn[e], eta[e]);
      const double sd = std::sqrt(overlap);
      const double fn = hertz_tsuji_normal(p, overlap, sd, -vn, false);
      Vec3 h{rx[e], ry[e], rz[e]};
      const Vec3 ft = mindlin_tangential(p, hm, h, nrm, v - vn * nrm, sd, fn, dt);
      sliding += norm(ft) >= hm.mu_p * std::max(fn, 0.0) * (1 - 1e-12);
      rx[e] = h.x;
      ry[e] = h.y;
      rz[e] = h.z;
      const Vec3 fc = fn * nrm + ft, nf = cross(nrm, ft);
      max_force = std::max(max_force, norm(fc));
      fi += fc;
      ti -= ai * nf;
      F[j] -= fc.x; F[n + j] -= fc.y; F[2 * n + j] -= fc.z;
      F[3 * n + j] -= aj * nf.x; F[4 * n + j] -= aj * nf.y; F[5 * n + j] -= aj * nf.z;
      const double mn = std::min(rad[i], rad[j]);
      if (overlap > frac * mn && overlap > ratio * mn)
      {
        ratio = overlap / mn;
        flag_i = i;
      }
    }
    F[i] += fi.x; F[n + i] += fi.y; F[2 * n + i] += fi.z;
    F[3 * n + i] += ti.x; F[4 * n + i] += ti.y; F[5 * n + i] += ti.z;
  }
  ASSERT_GT(touching, 300);
  ASSERT_GT(sliding, 50);
  ASSERT_GT(touching - sliding, 50);

  // The batch.
  std::vector<double> G(6 * n, 0.0);
  const DryPairInput in{x.data(),   y.data(),  z.data(),  vx.data(),  vy.data(), vz.data(),
                        wx.data(),  wy.data(), wz.data(), rad.data(), kn.data(), eta.data(),
                        off.data(), nb.data(), img.data(), shift,     hx.data(), hy.data(),
                        hz.data(),  hm,        dt,        frac};
  double batch_ratio = 0;
  std::size_t batch_i = 0;
  const DryPairOutput out{G.data(),         G.data() + n,     G.data() + 2 * n, G.data() + 3 * n,
                          G.data() + 4 * n, G.data() + 5 * n, &batch_ratio,     &batch_i};
  DryPairBatch batch;
  for (int i = 0; i < n; ++i)
    batch.add_row(in, static_cast<std::uint32_t>(i), out);
  batch.finish(in, out);

  double max_torque = 0;
  for (int i = 0; i < n; ++i)
    for (int c = 3; c < 6; ++c)
      max_torque = std::max(max_torque, std::abs(F[c * n + i]));
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 6; ++c)
      EXPECT_NEAR(G[c * n + i], F[c * n + i], 1e-13 * (c < 3 ? max_force : max_torque))
          << "grain " << i << " component " << c;
  for (std::size_t e = 0; e < nb.size(); ++e)
  {
    const double scale = 1e-13 * std::max(norm(Vec3{rx[e], ry[e], rz[e]}), 1e-300);
    EXPECT_NEAR(hx[e], rx[e], scale) << e;
    EXPECT_NEAR(hy[e], ry[e], scale) << e;
    EXPECT_NEAR(hz[e], rz[e], scale) << e;
  }
  EXPECT_NEAR(batch_ratio, ratio, 1e-12 * ratio);
  EXPECT_EQ(batch_i, flag_i);
}
