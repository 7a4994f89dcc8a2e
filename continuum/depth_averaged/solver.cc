#include "continuum/depth_averaged/solver.h"

#include "coupling/common/parameters.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace viscol::depth_averaged
{
namespace
{
/// Largest Courant number of a forward-Euler MUSCL-HLL stage that keeps depths non-negative
/// (each half cell is a Godunov average of the local Riemann problems).
constexpr double positivity_cfl = 0.5;
/// Round-off allowance on that limit and on negative depths (relative).
constexpr double roundoff = 1e-12;
}  // namespace

void ShallowProblem::validate() const
{
  if (mesh_file.empty() && !(x_max > x_min))
    throw InputError("column/channel_length: the channel must have positive length");
  if (mesh_file.empty() && n_cells < 2)
    throw InputError("depth_averaged/n_cells: need at least 2 cells");
  if (!(gravity > 0))
    throw InputError("depth_averaged/gravity: must be positive");
  if (!(std::abs(slope_rad) < 0.5 * M_PI))
    throw InputError("column/slope: must lie strictly between -90 and 90 degrees");
  if (!(earth_pressure > 0))
    throw InputError("depth_averaged/earth_pressure: must be positive");
  if (!initial_depth)
    throw InputError("depth_averaged: no initial depth given");
  if (friction.mode != Friction::none && friction.mode != Friction::coulomb &&
      !(friction.d > 0 && friction.rho_p > 0 && friction.eta_f >= 0))
    throw InputError("material: rate-dependent friction needs d > 0, rho_p > 0, eta_f >= 0");
  if (friction.static_mu() < 0)
    throw InputError("collapse/rheology: the static friction coefficient mu(0, 0) is negative");
}

void SchemeSettings::validate() const
{
  if (!(cfl > 0 && (cfl <= positivity_cfl || !positivity_guard)))
    throw InputError("depth_averaged/cfl: must lie in (0, 0.5], the positivity limit of a "
                     "MUSCL-HLL stage");
  if (!(max_dt > 0))
    throw InputError("depth_averaged/max_time_step: must be positive");
  if (!(dry_depth > 0))
    throw InputError("depth_averaged/dry_depth: must be positive");
  if (adaptive && (max_refinement < 0 || adapt_interval < 1))
    throw InputError("depth_averaged/max_refinement: must be >= 0 (adapt_interval >= 1)");
}

Solver::Solver(const ShallowProblem& problem, const SchemeSettings& scheme)
    : prm((problem.validate(), scheme.validate(), problem)),
      sch(scheme),
      mesh(problem.x_min, problem.x_max, problem.n_cells, problem.mesh_file)
{
  G = prm.gravity * std::cos(prm.slope_rad);
  g_sin = prm.gravity * std::sin(prm.slope_rad);
  kG = prm.earth_pressure * G;
  auto initialise = [this] {
    depth.resize(mesh.n_cells());
    discharge.assign(mesh.n_cells(), 0.0);
    for (int k = 0; k < mesh.n_cells(); ++k)
    {
      const double a = mesh.centres()[k] - 0.5 * mesh.widths()[k];
      depth[k] = prm.initial_depth(a, a + mesh.widths()[k]);
      if (!(depth[k] >= 0) || !std::isfinite(depth[k]))
        throw InputError("column: the initial depth must be finite and non-negative");
    }
  };
  initialise();
  resize_work();
  if (sch.adaptive)
    for (int level = 0; level < sch.max_refinement; ++level)
    {
      adapt();
      initialise();  // exact cell averages of the released column on the refined mesh
    }
  resize_work();
}

void Solver::resize_work()
{
  const std::size_t n = mesh.n_cells();
  for (auto* v : {&h1, &q1, &h2, &q2, &u_c, &slope_h, &slope_u})
    v->assign(n, 0.0);
  face_mass.assign(n + 1, 0.0);
  face_mom.assign(n + 1, 0.0);
  stuck.assign(n, 0);
  fr_cell.assign(n, 0);
  for (auto* v : {&fr_a, &fr_kc, &fr_kv, &fr_v})
    v->assign(n, 0.0);
  fr_ok.assign(n, 0);
  inv_width.resize(n);
  inv_spacing.assign(n + 1, 0.0);
  inv_face_width.assign(n + 1, 0.0);
  for (std::size_t k = 0; k < n; ++k)
  {
    inv_width[k] = 1 / mesh.widths()[k];
    if (k > 0)
      inv_spacing[k] = 1 / (mesh.centres()[k] - mesh.centres()[k - 1]);
  }
  for (std::size_t f = 0; f <= n; ++f)
  {
    const std::size_t L = f > 0 ? f - 1 : 0, R = f < n ? f : n - 1;
    inv_face_width[f] = 1 / std::min(mesh.widths()[L], mesh.widths()[R]);
  }
  fconst = FrictionConstants::of(prm.friction, G);
  mu_s = fconst.mu_s;
  measured.valid = false;  // a new mesh or state: the next step measures it itself
  win_lo = 0;
  win_hi = -1;
  update_window();
}

void Solver::update_window()
{
  if (measured.valid)
  {
    set_window(measured.first_wet, measured.last_wet);
    return;
  }
  const int n = mesh.n_cells();
  int a = 0, b = n - 1;
  while (a < n && depth[a] <= 0)
    ++a;
  while (b >= a && depth[b] <= 0)
    --b;
  set_window(a, b);
}

void Solver::set_window(int a, int b)
{
  // Margin: a stage moves the front by at most half a cell (CFL <= 1/2), so a step wets at most
  // two more cells; the reconstruction reads one neighbour beyond those.
  constexpr int margin = 3;
  const int n = mesh.n_cells();
  int lo = 0, hi = -1;
  if (a <= b)
  {
    lo = std::max(0, a - margin);
    hi = std::min(n - 1, b + margin);
  }
  // Cells leaving the window: their stage arrays must read dry from now on.
  for (int k = win_lo; k <= win_hi; ++k)
    if (k < lo || k > hi)
      h1[k] = q1[k] = h2[k] = q2[k] = 0;
  win_lo = lo;
  win_hi = hi;
}

double Solver::mass() const
{
  double m = 0;
  for (int k = 0; k < mesh.n_cells(); ++k)
    m += depth[k] * mesh.widths()[k];
  return m;
}

double Solver::max_velocity(double min_depth) const
{
  if (measured.valid && min_depth <= sch.dry_depth)
    return measured.max_u;  // the same cells, measured by the last step's final pass
  double u = 0;
  for (int k = win_lo; k <= win_hi; ++k)
    if (depth[k] > min_depth && depth[k] > sch.dry_depth)
      u = std::max(u, std::abs(discharge[k] / depth[k]));
  return u;
}

double Solver::cfl_rate() const
{
  // HLL signal speeds of the first-order face states: max(|u| + c) between wet cells, |u| + 2c
  // towards a dry neighbour (the dry-front speed). The stages check the speeds of the
  // reconstructed states and halve the step if the positivity limit is exceeded. Faces outside
  // the window lie between dry cells (speed 0).
  const int n = mesh.n_cells();
  const double* h = depth.data();
  const double* q = discharge.data();
  const double dry = sch.dry_depth;
  auto speed = [&](int k, bool dry_next) {
    const double hk = h[k];
    if (hk <= 0)
      return 0.0;
    const double u = hk > dry ? std::abs(q[k] / hk) : 0.0;
    return u + (dry_next ? 2.0 : 1.0) * std::sqrt(kG * hk);
  };
  double rate = 0;  // max speed / width
  for (int f = win_lo; f <= win_hi + 1; ++f)
  {
    const int L = f > 0 ? f - 1 : 0, R = f < n ? f : n - 1;
    const bool dryL = h[L] <= 0, dryR = h[R] <= 0;
    if (dryL && dryR)
      continue;
    const double sp = std::max(speed(L, dryR), speed(R, dryL));
    rate = std::max(rate, sp * inv_face_width[f]);
  }
  return rate;
}

double Solver::euler_stage(const double* h, const double* q, double dt, double* h_out,
                           double* q_out, double& mass_lost)
{
  const int n = mesh.n_cells();
  const int lo = win_lo, hi = win_hi;
  mass_lost = 0;
  if (hi < lo)
    return 0;  // all dry
  const double* dx = mesh.widths().data();
  const double* idx = inv_width.data();
  const double* idc = inv_spacing.data();
  const double* ifw = inv_face_width.data();
  const double dry = sch.dry_depth;
  const double wall_l = prm.left == Boundary::wall ? -1.0 : 1.0;
  const double wall_r = prm.right == Boundary::wall ? -1.0 : 1.0;
  double* u = u_c.data();
  double* sh = slope_h.data();
  double* su = slope_u.data();
  double* fm = face_mass.data();
  double* fq = face_mom.data();
  char* st = stuck.data();
  for (int k = lo; k <= hi; ++k)
    u[k] = h[k] > dry ? q[k] / h[k] : 0.0;

  // Limited slopes; ghost cells mirror the boundary cells (wall: u reversed); cells beyond the
  // window are dry (h = u = 0).
  const bool muscl = sch.reconstruction == Reconstruction::muscl && n > 1;
  const Limiter lim = sch.limiter;
  const bool one_sided = sch.one_sided_front;
  // Slopes of cell k from its neighbours' values and the inverse centre distances.
  auto slopes = [&](int k, double hl, double hr, double ul, double ur, double il, double ir,
                    bool dry_l, bool dry_r) {
    const double s_max = 2 * h[k] * idx[k];  // both face depths h -/+ dx/2 s_h stay >= 0
    sh[k] = std::clamp(limited_slope((h[k] - hl) * il, (hr - h[k]) * ir, lim), -s_max, s_max);
    const double gl = (u[k] - ul) * il, gr = (ur - u[k]) * ir;
    if (one_sided && h[k] > dry && (dry_l || dry_r))
      su[k] = dry_l && dry_r ? 0.0 : dry_r ? gl : gr;
    else
      su[k] = limited_slope(gl, gr, lim);
  };
  auto edge_slopes = [&](int k) {
    const bool in_l = k > lo, in_r = k < hi;
    const double hl = k > 0 ? (in_l ? h[k - 1] : 0.0) : h[0];
    const double hr = k < n - 1 ? (in_r ? h[k + 1] : 0.0) : h[n - 1];
    const double ul = k > 0 ? (in_l ? u[k - 1] : 0.0) : wall_l * u[0];
    const double ur = k < n - 1 ? (in_r ? u[k + 1] : 0.0) : wall_r * u[n - 1];
    // A mirrored ghost is not a dry neighbour (the one-sided slope looks at real cells only).
    slopes(k, hl, hr, ul, ur, k > 0 ? idc[k] : idx[0], k < n - 1 ? idc[k + 1] : idx[n - 1],
           k > 0 && hl <= dry, k < n - 1 && hr <= dry);
  };
  if (muscl)
  {
    edge_slopes(lo);
    for (int k = lo + 1; k < hi; ++k)
      slopes(k, h[k - 1], h[k + 1], u[k - 1], u[k + 1], idc[k], idc[k + 1], h[k - 1] <= dry,
             h[k + 1] <= dry);
    if (hi > lo)
      edge_slopes(hi);
  }
  else
    for (int k = lo; k <= hi; ++k)
      sh[k] = su[k] = 0;

  double cfl_used = 0;
  for (int f = lo; f <= hi + 1; ++f)
  {
    double hL = 0, uL = 0, hR = 0, uR = 0;
    if (f > lo)
    {
      hL = h[f - 1] + 0.5 * dx[f - 1] * sh[f - 1];
      uL = u[f - 1] + 0.5 * dx[f - 1] * su[f - 1];
    }
    if (f <= hi)
    {
      hR = h[f] - 0.5 * dx[f] * sh[f];
      uR = u[f] - 0.5 * dx[f] * su[f];
    }
    if (f == 0)
    {
      hL = hR;
      uL = wall_l * uR;
    }
    if (f == n)
    {
      hR = hL;
      uR = wall_r * uL;
    }
    if (hL <= dry)
      uL = 0;
    if (hR <= dry)
      uR = 0;
    const Flux F = hll_flux(hL, uL, hR, uR, kG);
    fm[f] = F.mass;
    fq[f] = F.momentum;
    cfl_used = std::max(cfl_used, F.max_speed * ifw[f]);
  }
  cfl_used *= dt;
  if (prm.left == Boundary::wall && lo == 0)
    fm[0] = 0;
  if (prm.right == Boundary::wall && hi == n - 1)
    fm[n] = 0;

  // Explicit momentum update with gravity along the bed; which cells friction holds at rest.
  const double hold = dt * G * mu_s;
  for (int k = lo; k <= hi; ++k)
  {
    q_out[k] = q[k] - dt * idx[k] * (fq[k + 1] - fq[k]) + dt * g_sin * h[k];
    st[k] = h[k] <= dry || (q[k] == 0 && std::abs(q_out[k]) <= hold * h[k]);
  }
  // No mass crosses a face between material at rest that stays at rest (no diffusive creep).
  for (int f = lo + 1; f <= hi; ++f)
    if (st[f - 1] && st[f] && q[f - 1] == 0 && q[f] == 0)
      fm[f] = 0;
  if (lo == 0 && prm.left == Boundary::outflow && st[0] && q[0] == 0)
    fm[0] = 0;
  if (hi == n - 1 && prm.right == Boundary::outflow && st[n - 1] && q[n - 1] == 0)
    fm[n] = 0;
  mass_lost = dt * ((hi == n - 1 ? fm[n] : 0.0) - (lo == 0 ? fm[0] : 0.0));

  const bool friction = prm.friction.mode != Friction::none;
  for (int k = lo; k <= hi; ++k)
  {
    double hn = h[k] - dt * idx[k] * (fm[k + 1] - fm[k]);
    if (hn < 0)
    {
      if (hn < -roundoff * std::max(h[k], dry))
      {
        if (sch.positivity_guard)
          return -1;  // the caller retries with a smaller step
        clipped -= hn * dx[k];
      }
      hn = 0;
    }
    h_out[k] = hn;
    // Friction acts once per step, on the averaged state (step()); within a stage it only holds
    // material at rest whose driving force it balances (the stop test of friction_update).
    if (hn <= dry || (friction && q[k] == 0 && std::abs(q_out[k]) <= hold * hn))
      q_out[k] = 0;
  }
  return cfl_used;
}

double Solver::step(double t_stop)
{
  const double rate = measured.valid ? measured.rate : cfl_rate();
  double dt = std::min({rate > 0 ? sch.cfl / rate : sch.max_dt, sch.max_dt, t_stop - t});
  constexpr int max_retries = 20;
  for (int attempt = 0; attempt <= max_retries; ++attempt)
  {
    double m1 = 0, m2 = 0;
    const bool guard = sch.positivity_guard;
    const double c1 = euler_stage(depth.data(), discharge.data(), dt, h1.data(), q1.data(), m1);
    const double c2 = guard && (c1 < 0 || c1 > positivity_cfl * (1 + roundoff))
                          ? -1.0
                          : euler_stage(h1.data(), q1.data(), dt, h2.data(), q2.data(), m2);
    if (guard && (c2 < 0 || c2 > positivity_cfl * (1 + roundoff)))
    {
      ++retries;
      dt *= 0.5;  // a stage broke the positivity limit (reconstructed speeds, or stage 2 faster)
      continue;
    }
    double* h = depth.data();
    double* q = discharge.data();
    const double dry = sch.dry_depth;
    const bool friction = prm.friction.mode != Friction::none;
    bool finite = true;
    const int lo = win_lo, hi = win_hi, n = mesh.n_cells();
    const FrictionModel& fmod = prm.friction;
    // Eq. 3.1a with Eq. 3.2: friction_update's pieces as passes over the moving cells (the
    // same operations, so the same numbers; independent cells in short loops run faster than one
    // cell's dependent chain after another). Other laws: friction_update per cell.
    const bool passes = friction && fconst.inline_mu && fconst.inline_phi && fconst.G == G &&
                        (fmod.mode == Friction::full || fmod.mode == Friction::mu_i);
    const double c = dt * G;
    int moving = 0;
    int* fk = fr_cell.data();
    for (int k = lo; k <= hi; ++k)
    {
      // Heun / SSP-RK2: the average of the start and the second stage.
      h[k] = 0.5 * (h[k] + h2[k]);
      // A cell that friction holds at rest in the last stage is at rest at the end of the step
      // (else the average would only halve its momentum each step and never stop it).
      q[k] = h[k] > dry && q2[k] != 0 ? 0.5 * (q[k] + q2[k]) : 0.0;
      // Implicit basal friction over the step (first-order splitting after the SSP-RK2 update).
      if (!friction || q[k] == 0)
        continue;
      if (!passes)
        q[k] = h[k] * friction_update(q[k], h[k], dt, G, fmod, fconst);
      else if (std::abs(q[k]) <= c * mu_s * h[k])  // friction_update's stop test: exact rest
        q[k] = 0;
      else
        fk[moving++] = k;
    }
    if (moving > 0)
    {
      const bool viscous = fmod.mode != Friction::mu_i;
      double* fa = fr_a.data();
      double* fkc = fr_kc.data();
      double* fkv = fr_kv.data();
      double* fv = fr_v.data();
      char* fok = fr_ok.data();
      for (int j = 0; j < moving; ++j)
      {
        const int k = fk[j];
        const PaperClosure kf = paper_closure(q[k], h[k], fconst, viscous);
        fa[j] = kf.a;
        fkc[j] = kf.kc;
        fkv[j] = kf.kv;
      }
      for (int j = 0; j < moving; ++j)
      {
        const OneStep s = paper_one_step(fa[j], c, fkc[j], fkv[j], fconst);
        fv[j] = s.v;
        fok[j] = s.accepted;
      }
      for (int j = 0; j < moving; ++j)
      {
        const int k = fk[j];
        const double v =
            fok[j] ? fv[j] : paper_newton_speed(fa[j], c, fkc[j], fkv[j], fconst, fv[j]);
        q[k] = h[k] * (q[k] < 0 ? -v : v);
      }
    }
    // The new state measured for the next step (cfl_rate(), max_velocity(), the wet range), face
    // by face: face k between k-1 and k, then the last face. A cell's speed towards a face is
    // |u| + c, or |u| + 2c towards a dry neighbour (as in cfl_rate).
    const double* ifw = inv_face_width.data();
    double rate_next = 0, max_u = 0;
    int first_wet = n, last_wet = -1;
    double u_prev = 0, c_prev = 0;  // the cell left of face k (lo - 1: dry, h = 0)
    bool wet_prev = false;
    for (int k = lo; k <= hi; ++k)
    {
      finite = finite && std::isfinite(h[k]) && std::isfinite(q[k]);
      const double hk = h[k];
      const bool wet = hk > 0;
      const double uk = hk > dry ? std::abs(q[k] / hk) : 0.0;
      const double ck = wet ? std::sqrt(kG * hk) : 0.0;
      if (hk > dry)
        max_u = std::max(max_u, uk);
      if (wet)
      {
        first_wet = std::min(first_wet, k);
        last_wet = k;
      }
      if (k == 0)  // the back face: the end cell against its mirror image
      {
        if (wet)
          rate_next = std::max(rate_next, (uk + ck) * ifw[0]);
      }
      else if (wet || wet_prev)
      {
        const double sl = wet_prev ? u_prev + (wet ? 1.0 : 2.0) * c_prev : 0.0;
        const double sr = wet ? uk + (wet_prev ? 1.0 : 2.0) * ck : 0.0;
        rate_next = std::max(rate_next, std::max(sl, sr) * ifw[k]);
      }
      u_prev = uk;
      c_prev = ck;
      wet_prev = wet;
    }
    if (hi >= lo && wet_prev)  // the face after the window: a dry cell, or the channel end
      rate_next = std::max(rate_next, (u_prev + (hi == n - 1 ? 1.0 : 2.0) * c_prev) * ifw[hi + 1]);
    if (!finite)
      for (int k = win_lo; k <= win_hi; ++k)
        if (!std::isfinite(h[k]) || !std::isfinite(q[k]))
        {
          std::ostringstream s;
          s << "depth-averaged solver: non-finite state at t = " << t << " s, x = " << x()[k]
            << " m (h = " << h[k] << ", q = " << q[k] << ")";
          throw std::runtime_error(s.str());
        }
    outflow_mass += 0.5 * (m1 + m2);
    t = dt >= t_stop - t ? t_stop : t + dt;
    ++steps;
    measured = {true, rate_next, max_u, first_wet, last_wet};
    update_window();
    if (sch.adaptive && steps % sch.adapt_interval == 0)
      adapt();
    return dt;
  }
  std::ostringstream s;
  s << "depth-averaged solver: no positive step found at t = " << t << " s (dt = " << dt << " s)";
  throw std::runtime_error(s.str());
}

void Solver::advance_to(double t_end)
{
  while (t < t_end)
    step(t_end);
}

void Solver::adapt()
{
  // Refine where the depth jumps by more than refine_fraction of its maximum and at wet/dry
  // transitions, plus a buffer of `buffer` cells so that the front stays in fine cells between
  // adaptations; coarsen elsewhere.
  constexpr int buffer = 4;
  const int n = mesh.n_cells();
  double h_max = 0;
  for (const double v : depth)
    h_max = std::max(h_max, v);
  const double jump_limit = sch.refine_fraction * h_max;
  std::vector<int> mark(n, 0), flags(n, -1);
  for (int k = 0; k + 1 < n; ++k)
  {
    const bool wet_a = depth[k] > sch.dry_depth, wet_b = depth[k + 1] > sch.dry_depth;
    if (wet_a != wet_b || std::abs(depth[k + 1] - depth[k]) > jump_limit)
      mark[k] = mark[k + 1] = 1;
  }
  for (int k = 0; k < n; ++k)
    if (mark[k])
      for (int j = std::max(0, k - buffer); j <= std::min(n - 1, k + buffer); ++j)
        flags[j] = 1;
  mesh.adapt(flags, {&depth, &discharge}, sch.max_refinement);
  for (int k = 0; k < mesh.n_cells(); ++k)
    if (depth[k] <= sch.dry_depth)
      discharge[k] = 0;
  resize_work();
}

SurfaceProfile Solver::profile() const
{
  // Samples at the centres of the finest cells (a coarser cell repeats its average over its
  // finest sub-cells) plus both channel ends: then the trapezoid rule of the metrics integrates
  // the piecewise-constant cell averages exactly, sum h dx, on any adapted mesh.
  SurfaceProfile p;
  p.time = t;
  const int n = mesh.n_cells();
  const std::vector<double>& dx = mesh.widths();
  const double finest = *std::min_element(dx.begin(), dx.end());
  p.x.push_back(mesh.x_min());
  p.h.push_back(depth.front());
  for (int k = 0; k < n; ++k)
  {
    const int m = std::max(1, static_cast<int>(std::lround(dx[k] / finest)));
    const double a = mesh.centres()[k] - 0.5 * dx[k], w = dx[k] / m;
    for (int j = 0; j < m; ++j)
    {
      p.x.push_back(a + (j + 0.5) * w);
      p.h.push_back(depth[k]);
    }
  }
  p.x.push_back(mesh.x_max());
  p.h.push_back(depth.back());
  return p;
}

void Solver::tally_range(rheology::RangeTally& tally, double dt, double min_speed) const
{
  const std::vector<double>& dx = mesh.widths();
  for (int k = win_lo; k <= win_hi; ++k)
  {
    const double h = depth[k];
    if (h <= sch.dry_depth || std::abs(discharge[k]) <= min_speed * h)
      continue;
    const BasalState b = basal_inertial_numbers(h, discharge[k] / h, G, prm.friction, fconst);
    tally.add(b.Ic, b.Iv, h * dx[k] * dt);
  }
}

Solver::State Solver::state() const
{
  State s;
  s.t = t;
  s.outflow_mass = outflow_mass;
  s.clipped = clipped;
  s.steps = steps;
  s.retries = retries;
  s.centres = mesh.centres();
  s.levels = mesh.levels();
  s.h = depth;
  s.q = discharge;
  return s;
}

bool Solver::restore(const State& s)
{
  const int top = sch.adaptive ? sch.max_refinement : 0;
  for (const int l : s.levels)
    if (l < 0 || l > top)
      return false;
  if (!(s.centres == mesh.centres() && s.levels == mesh.levels()) &&
      !mesh.refine_like(s.centres, s.levels))
    return false;
  const std::size_t n = mesh.n_cells();
  if (s.h.size() != n || s.q.size() != n || !std::isfinite(s.t) || s.t < 0 || s.steps < 0 ||
      s.retries < 0 || !std::isfinite(s.outflow_mass) || !std::isfinite(s.clipped))
    return false;
  for (std::size_t k = 0; k < n; ++k)
    if (!(s.h[k] >= 0) || !std::isfinite(s.h[k]) || !std::isfinite(s.q[k]))
      return false;
  t = s.t;
  outflow_mass = s.outflow_mass;
  clipped = s.clipped;
  steps = s.steps;
  retries = s.retries;
  depth = s.h;
  discharge = s.q;
  resize_work();
  return true;
}

std::string Solver::vtu() const
{
  const int n = mesh.n_cells();
  std::vector<double> u(n), mu(n), Ic(n), Iv(n), lev(n);
  for (int k = 0; k < n; ++k)
  {
    u[k] = depth[k] > sch.dry_depth ? discharge[k] / depth[k] : 0.0;
    const BasalState b = depth[k] > sch.dry_depth ? basal_state(depth[k], u[k], G, prm.friction)
                                                  : BasalState{};
    mu[k] = b.mu;
    Ic[k] = b.Ic;
    Iv[k] = b.Iv;
    lev[k] = mesh.levels()[k];
  }
  return mesh.vtu({{"h", &depth}, {"u", &u}, {"q", &discharge}, {"mu_eff", &mu}, {"I_c", &Ic},
                   {"I_v", &Iv}, {"level", &lev}},
                  t);
}

}  // namespace viscol::depth_averaged
