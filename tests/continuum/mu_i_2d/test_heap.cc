// A heap above its repose angle relaxes to within 2 degrees of atan(mu_s) and comes to rest:
// a wedge of dry grains with the paper's mu(I_c) against the back wall, 25 degrees,
// 2 cm high, on a coarse mesh (2.5 mm at the interface).
#include "continuum/mu_i_2d/two_phase_solver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mpi.h>

using namespace viscol;
using namespace viscol::mu_i_2d;

namespace
{
constexpr double pi = 3.14159265358979323846;
constexpr double heap_height = 0.02;     // m, at the back wall
constexpr double initial_angle_deg = 25;

/// Least-squares slope angle (deg, positive downhill) of h(x) over 0.2 h_max < h < 0.8 h_max.
double surface_angle_deg(const SurfaceProfile& p)
{
  const double h_max = *std::max_element(p.h.begin(), p.h.end());
  double n = 0, sx = 0, sz = 0, sxx = 0, sxz = 0;
  for (std::size_t j = 0; j < p.x.size(); ++j)
    if (p.h[j] > 0.2 * h_max && p.h[j] < 0.8 * h_max)
    {
      n += 1;
      sx += p.x[j];
      sz += p.h[j];
      sxx += p.x[j] * p.x[j];
      sxz += p.x[j] * p.h[j];
    }
  const double slope = (n * sxz - sx * sz) / (n * sxx - sx * sx);
  return -std::atan(slope) * 180 / pi;
}
struct HeapRun
{
  double angle0 = 0, angle = 0, time = 0, speed = 0, volume_error = 0, repose = 0;
  unsigned int steps = 0;
};

HeapRun relax_heap(double eta_max = 1e4, unsigned int iterations = 1, double tolerance = 0)
{
  FlowConfig c;
  c.length = 0.08;
  c.height = 0.025;
  c.coarse_nx = 16;  // 5 mm coarse cells, 2.5 mm at the interface and in the flowing layer
  c.coarse_nz = 5;
  c.adaptive_levels = 1;
  // Dry grains (eta_f = 0: no I_v term): the heap relaxes in about 0.5 s. With the FAM fluid
  // (eta_f = 0.12 Pa s) the viscous friction slows the relaxation to seconds (docs/mu_i_2d.md).
  c.granular.eta_f = 0;
  c.granular.eta_max = eta_max;
  c.nonlinear_iterations = iterations;
  c.nonlinear_tolerance = tolerance;
  const double phi = c.law.phi(0, 0).value;
  c.rho_granular = phi * c.granular.rho_p + (1 - phi) * 1000;
  TwoPhaseSolver solver(c, MPI_COMM_WORLD);
  const double t0 = std::tan(initial_angle_deg * pi / 180), c0 = std::cos(initial_angle_deg * pi / 180);
  solver.setup([t0, c0](double x, double z) { return (heap_height - x * t0 - z) * c0; });

  const unsigned int columns = static_cast<unsigned int>(std::lround(c.length / (0.5 * solver.finest_cell_size())));
  HeapRun r;
  r.angle0 = surface_angle_deg(solver.surface_profile(columns, 0));
  const double V0 = solver.phase_volume();
  constexpr double end_time = 1.0, rest_speed = 2e-3;
  double& t = r.time;
  while (t < end_time)
  {
    const double dt = std::min(2e-3, solver.advective_time_step(0.4));
    r.speed = solver.step(dt).max_speed;
    t += dt;
    if (++r.steps % 4 == 0)
      solver.adapt_mesh();
    if (r.steps % 50 == 0)
      std::printf("  t %.3f s  speed %.4f m/s  angle %.2f deg\n", t, r.speed,
                  surface_angle_deg(solver.surface_profile(columns, t)));
    if (t > 0.2 && r.speed < rest_speed)
      break;
  }
  r.angle = surface_angle_deg(solver.surface_profile(columns, t));
  r.repose = std::atan(c.law.mu_static()) * 180 / pi;
  r.volume_error = std::abs(solver.phase_volume() - V0) / V0;
  std::printf("heap (cap %.0e Pa s, %u iterates, tolerance %.0e): %.1f deg -> %.2f deg at t = "
              "%.3f s (%u steps, speed %.2e m/s), atan(mu_s) = %.2f deg, volume error %.1e\n",
              eta_max, iterations, tolerance, r.angle0, r.angle, t, r.steps, r.speed, r.repose,
              r.volume_error);
  return r;
}
}  // namespace

TEST(MuI2dHeap, RelaxesToTheReposeAngle)
{
  const HeapRun r = relax_heap();
  EXPECT_NEAR(r.angle0, initial_angle_deg, 1.0);
  EXPECT_NEAR(r.angle, r.repose, 2.0);
  EXPECT_LT(r.speed, 2e-3);  // came to rest before end_time
  EXPECT_LT(r.volume_error, 5e-3);
}

TEST(MuI2dHeap, ViscosityCapDoesNotChangeTheHeapAtRest)
{
  // The regularisation eta <= eta_max over two decades: the same angle and stop; one lagged
  // iterate per step (the default) and iterates to a relative change of 1e-2 (docs/mu_i_2d.md).
  const HeapRun a = relax_heap(1e4), b = relax_heap(1e6);
  const HeapRun c = relax_heap(1e4, 20, 1e-2), d = relax_heap(1e6, 20, 1e-2);
  for (const HeapRun* r : {&a, &b, &c, &d})
  {
    EXPECT_LT(r->speed, 2e-3);
    EXPECT_NEAR(r->angle, r->repose, 2.0);
  }
  EXPECT_NEAR(a.angle, b.angle, 0.3);
  EXPECT_NEAR(c.angle, d.angle, 0.3);
  EXPECT_NEAR(a.time, b.time, 0.1 * a.time);
  EXPECT_NEAR(c.time, d.time, 0.1 * c.time);
}
