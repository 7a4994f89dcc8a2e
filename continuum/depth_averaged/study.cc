#include "continuum/depth_averaged/study.h"

#include "coupling/collapse/metrics.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <iomanip>
#include <sstream>

namespace viscol::depth_averaged
{
double CoulombColumn::exact_stop_time() const { return 2 / mu * std::sqrt(H0 / gravity); }

ShallowProblem CoulombColumn::problem(int n_cells) const
{
  ShallowProblem p;
  p.x_min = 0;
  p.x_max = channel;
  p.n_cells = n_cells;
  p.gravity = gravity;
  p.left = Boundary::wall;
  p.right = Boundary::wall;
  p.friction.mode = Friction::coulomb;
  rheology::PaperParameters pp;
  pp.mu_1c = mu;
  p.friction.law = rheology::RheologyLaw(rheology::MuLaw::coulomb, pp);
  const double L = L0(), H = H0;
  p.initial_depth = [L, H](double a, double b) {
    return H * std::max(0.0, std::min(b, L) - std::max(a, 0.0)) / (b - a);
  };
  return p;
}

double thread_cpu_seconds()
{
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

CoulombRun run_coulomb_column(const CoulombColumn& c, int n_cells, const SchemeSettings& scheme)
{
  const auto w0 = std::chrono::steady_clock::now();
  const double c0 = thread_cpu_seconds();
  Solver s(c.problem(n_cells), scheme);
  CoulombRun r;
  r.n_cells = n_cells;
  const double cap = 3 * c.exact_stop_time();
  while (s.time() < cap)
  {
    s.step(cap);
    r.cell_steps += s.n_cells();
    if (s.max_velocity(0) == 0)
    {
      r.stopped = true;
      break;
    }
  }
  r.n_steps = s.n_steps();
  r.stop_time = s.time();
  r.cpu_s = thread_cpu_seconds() - c0;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  const SurfaceProfile p = s.profile();
  r.runout_1e2 = front_position(p, 1e-2 * c.H0);
  r.runout_1e3 = front_position(p, 1e-3 * c.H0);
  return r;
}

Richardson richardson(const std::vector<double>& v)
{
  Richardson r;
  const std::size_t n = v.size();
  if (n == 0)
    return r;
  r.limit = v.back();
  if (n < 2)
    return r;
  const double d2 = v[n - 1] - v[n - 2];
  if (n >= 3)
  {
    const double d1 = v[n - 2] - v[n - 3];
    if (d1 * d2 > 0 && std::abs(d2) < std::abs(d1))
    {
      const double p = std::log2(d1 / d2);
      if (p >= 0.3 && p <= 4)
      {
        r.order = p;
        r.observed = true;
      }
    }
  }
  r.limit = v.back() + d2 / (std::pow(2.0, r.order) - 1);
  return r;
}

namespace
{
std::string pct(double x)
{
  std::ostringstream o;
  o << std::setprecision(x < 0.001 ? 1 : 2) << std::fixed << 100 * x << " %";
  return o.str();
}
}  // namespace

nlohmann::ordered_json coulomb_study(const std::vector<double>& aspects, const std::vector<double>& mus,
                                     const std::vector<StudyScheme>& schemes, int base_cells_per_H0,
                                     int levels, std::string& markdown)
{
  nlohmann::ordered_json out;
  out["reference"] =
      "stop time: exact 2/mu sqrt(H0/g); runouts: Richardson extrapolation of the finest three "
      "meshes of the last scheme (order observed, else 1); errors relative to L_inf - L0";
  out["H0_m"] = 0.025;
  out["base_dx_m"] = 0.025 / base_cells_per_H0;
  nlohmann::ordered_json cases = nlohmann::ordered_json::array();
  // worst[scheme][level] = {err 1e-2, err 1e-3, stop err, cpu (a = 1, mu = first), cell-steps}
  struct Worst
  {
    double e2 = 0, e3 = 0, et = 0, cpu = 0, wall = 0;
    long cell_steps = 0;
    int cells_per_H0 = 0;
  };
  std::vector<std::vector<Worst>> worst(schemes.size(), std::vector<Worst>(levels));
  std::ostringstream refs;
  refs << "| a | mu | t* (s) | scheme | L_inf - L0 at 1e-2 H0 (m) | order | at 1e-3 H0 (m) | order |\n"
          "|---|---|---|---|---|---|---|---|\n";
  for (const double a : aspects)
    for (const double mu : mus)
    {
      CoulombColumn col;
      col.aspect = a;
      col.mu = mu;
      col.channel = col.L0() + 0.25;
      const double dx0 = col.H0 / base_cells_per_H0;
      const int n0 = static_cast<int>(std::lround(col.channel / dx0));
      // All schemes' runs first: the reference runouts are the Richardson limits of the last
      // scheme (the most accurate one), the same for every scheme.
      std::vector<std::vector<CoulombRun>> all(schemes.size());
      std::vector<std::vector<double>> all2(schemes.size()), all3(schemes.size());
      for (std::size_t si = 0; si < schemes.size(); ++si)
        for (int l = 0; l < levels; ++l)
        {
          all[si].push_back(run_coulomb_column(col, n0 << l, schemes[si].scheme));
          all2[si].push_back(all[si].back().runout_1e2 - col.L0());
          all3[si].push_back(all[si].back().runout_1e3 - col.L0());
        }
      const Richardson x2 = richardson(all2.back()), x3 = richardson(all3.back());
      for (std::size_t si = 0; si < schemes.size(); ++si)
      {
        const std::vector<CoulombRun>& runs = all[si];
        const std::vector<double>& r2 = all2[si];
        const std::vector<double>& r3 = all3[si];
        const Richardson own2 = richardson(r2), own3 = richardson(r3);
        const double ts = col.exact_stop_time();
        nlohmann::ordered_json rows = nlohmann::ordered_json::array();
        for (int l = 0; l < levels; ++l)
        {
          const CoulombRun& r = runs[l];
          const double e2 = std::abs(r2[l] - x2.limit) / x2.limit;
          const double e3 = std::abs(r3[l] - x3.limit) / x3.limit;
          const double et = std::abs(r.stop_time - ts) / ts;
          rows.push_back({{"n_cells", r.n_cells}, {"cells_per_H0", base_cells_per_H0 << l},
                          {"n_steps", r.n_steps}, {"cell_steps", r.cell_steps},
                          {"cpu_s", r.cpu_s}, {"wall_s", r.wall_s}, {"stopped", r.stopped},
                          {"stop_time_s", r.stop_time}, {"runout_minus_L0_1e2_m", r2[l]},
                          {"runout_minus_L0_1e3_m", r3[l]}, {"error_1e2", e2}, {"error_1e3", e3},
                          {"stop_time_error", et}});
          Worst& w = worst[si][l];
          w.e2 = std::max(w.e2, e2);
          w.e3 = std::max(w.e3, e3);
          w.et = std::max(w.et, et);
          w.cells_per_H0 = base_cells_per_H0 << l;
          if (a == 1 && mu == mus.front())
          {
            w.cpu = r.cpu_s;
            w.wall = r.wall_s;
            w.cell_steps = r.cell_steps;
          }
        }
        cases.push_back({{"aspect", a}, {"mu", mu}, {"L0_m", col.L0()}, {"channel_m", col.channel},
                         {"scheme", schemes[si].name}, {"exact_stop_time_s", ts},
                         {"reference_1e2_m", x2.limit}, {"reference_1e3_m", x3.limit},
                         {"richardson_1e2", {{"limit_m", own2.limit}, {"order", own2.order}, {"observed", own2.observed}}},
                         {"richardson_1e3", {{"limit_m", own3.limit}, {"order", own3.order}, {"observed", own3.observed}}},
                         {"runs", rows}});
        refs << std::setprecision(4) << "| " << a << " | " << mu << " | " << ts << " | "
             << schemes[si].name << " | " << own2.limit << " | " << std::setprecision(2) << own2.order
             << (own2.observed ? "" : " (assumed)") << " | " << std::setprecision(4) << own3.limit << " | "
             << std::setprecision(2) << own3.order << (own3.observed ? "" : " (assumed)") << " |\n";
      }
    }
  out["cases"] = cases;
  std::ostringstream md;
  md << "| scheme | cells per H0 | dx (mm) | runout error, h = 1e-2 H0 | h = 1e-3 H0 | stop-time error "
        "| cost a = 1, mu = "
     << mus.front() << ": CPU (s) | cell-steps |\n|---|---|---|---|---|---|---|---|\n";
  nlohmann::ordered_json summary = nlohmann::ordered_json::array();
  for (std::size_t si = 0; si < schemes.size(); ++si)
    for (int l = 0; l < levels; ++l)
    {
      const Worst& w = worst[si][l];
      md << "| " << schemes[si].name << " | " << w.cells_per_H0 << " | " << std::setprecision(3)
         << 25.0 / w.cells_per_H0 << " | " << pct(w.e2) << " | " << pct(w.e3) << " | " << pct(w.et)
         << " | " << std::setprecision(3) << w.cpu << " | " << w.cell_steps << " |\n";
      summary.push_back({{"scheme", schemes[si].name}, {"cells_per_H0", w.cells_per_H0},
                         {"max_error_1e2", w.e2}, {"max_error_1e3", w.e3}, {"max_stop_time_error", w.et},
                         {"cpu_s", w.cpu}, {"wall_s", w.wall}, {"cell_steps", w.cell_steps}});
    }
  out["worst_over_cases"] = summary;
  markdown = md.str() + "\n" + refs.str();
  return out;
}

}  // namespace viscol::depth_averaged
