// viscol bench --target depth-averaged (docs/depth_averaged.md, "Kernel cost" and "Convergence
// study"): wires continuum/depth_averaged/{collapse,study}.h.
#include "apps/commands/bench_depth_averaged.h"

#include "continuum/depth_averaged/collapse.h"
#include "continuum/depth_averaged/study.h"
#include "coupling/common/summary.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace viscol::app
{
namespace
{
std::vector<int> parse_cells(const std::string& text)
{
  std::vector<int> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ','))
  {
    try
    {
      std::size_t used = 0;
      const int n = std::stoi(item, &used);
      if (used != item.size() || n < 2 || n > 1000000)
        throw std::out_of_range("cells");
      v.push_back(n);
    }
    catch (const std::exception&)
    {
      throw InputError("bench/da_cells: '" + text + "' is not a comma-separated list of cell counts in [2, 1e6]");
    }
  }
  if (v.empty())
    throw InputError("bench/da_cells: empty");
  return v;
}

std::string load_average()
{
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  f >> a >> b >> c;
  return a + " " + b + " " + c;
}
}  // namespace

void declare_depth_averaged_bench(Parameters& prm)
{
  prm.declare("bench/da_cells", "100,400,1600", Pattern::text(), "-",
              "depth-averaged target: comma-separated n_cells of the default collapse to time");
  prm.declare("bench/da_study", "false", Pattern::boolean(), "",
              "depth-averaged target: also run the Coulomb convergence study (a = 0.5, 1, 2; mu = 0.3, "
              "0.45; meshes 1x .. 2^(da_study_levels - 1) x of 20 cells per H0): study.md, study.json");
  prm.declare("bench/da_study_levels", "7", Pattern::integer(3, 10), "-",
              "depth-averaged target: meshes of the study (7: 1x to 64x)");
  depth_averaged::DepthAveragedSettings::declare(prm);  // the scheme of the timed runs
}

void run_depth_averaged_bench(RunContext& ctx)
{
  using namespace depth_averaged;
  const Parameters& prm = ctx.prm;
  const std::vector<int> cells = parse_cells(prm.get("bench/da_cells"));
  // The default collapse: every section but depth_averaged at its default (the bench's own
  // material defaults are the DEM scene's and do not apply).
  Parameters p;
  Material::declare(p);
  ColumnGeometry::declare(p);
  MetricsSettings::declare(p);
  const Material material = Material::parse(p);
  const ColumnGeometry column = ColumnGeometry::parse(p);
  const MetricsSettings metrics = MetricsSettings::parse(p, material.d_mean());
  DepthAveragedSettings da = DepthAveragedSettings::parse(prm);
  da.vtu = false;
  const rheology::RheologyLaw law = rheology::RheologyLaw::paper_default();
  auto say = [&](const std::string& line) {
    std::cout << line << "\n";
    ctx.out.log(line);
  };
  say("load average before: " + load_average());
  Json results;
  Json speed = Json::array();
  for (const int n : cells)
  {
    DepthAveragedSettings s = da;
    s.n_cells = n;
    const double c0 = thread_cpu_seconds();
    const CollapseRun run = run_collapse(s, column, material, law, metrics, nullptr);
    const double cpu = thread_cpu_seconds() - c0;
    const double cell_steps = static_cast<double>(run.n_cells) * run.n_steps;
    // The same mesh with the law's static friction (Coulomb): stop time against the exact one.
    CoulombColumn col;
    col.aspect = column.height / column.length;
    col.H0 = column.height;
    col.mu = law.mu_static();
    // A channel long enough for the Coulomb deposit (runout ~ 7 H0 / mu beyond L0), same cells.
    col.channel = col.L0() + 2 * col.H0 / col.mu;
    const int nc = static_cast<int>(std::lround(n * col.channel / column.channel_length));
    const CoulombRun cr = run_coulomb_column(col, nc, da.scheme);
    const double t_err = (cr.stop_time - col.exact_stop_time()) / col.exact_stop_time();
    std::ostringstream line;
    line << std::setprecision(3) << "depth-averaged n_cells " << n << ": " << run.n_steps
         << " steps, solver " << run.wall_time << " s wall (" << cpu << " s CPU): "
         << cell_steps / run.wall_time << " cell-steps/s wall, " << cell_steps / cpu
         << " per CPU s; runout " << std::setprecision(5) << run.metrics.runout << " m; Coulomb mu = "
         << col.mu << ": stop time " << cr.stop_time << " s against the exact "
         << col.exact_stop_time() << " s (" << std::setprecision(2) << 100 * t_err << " %), "
         << std::setprecision(3) << cr.cell_steps / cr.cpu_s << " cell-steps per CPU s";
    say(line.str());
    speed.push_back({{"n_cells", n},
                     {"n_steps", run.n_steps},
                     {"solver_wall_s", run.wall_time},
                     {"solver_cpu_s", cpu},
                     {"cell_steps", cell_steps},
                     {"cell_steps_per_s", cell_steps / run.wall_time},
                     {"cell_steps_per_cpu_s", cell_steps / cpu},
                     {"runout_m", run.metrics.runout},
                     {"final_height_m", run.metrics.final_height},
                     {"repose_angle_deg", run.metrics.repose_angle_deg},
                     {"coulomb_mu", col.mu},
                     {"coulomb_stop_time_s", cr.stop_time},
                     {"exact_stop_time_s", col.exact_stop_time()},
                     {"coulomb_stop_time_error", t_err},
                     {"coulomb_cell_steps_per_cpu_s", cr.cell_steps / cr.cpu_s}});
  }
  results["default_collapse"] = speed;
  if (prm.get_bool("bench/da_study"))
  {
    SchemeSettings minmod = da.scheme;
    minmod.limiter = Limiter::minmod;
    minmod.one_sided_front = false;
    SchemeSettings mc = da.scheme;
    mc.limiter = Limiter::mc;
    mc.one_sided_front = false;
    SchemeSettings mc1 = mc;
    mc1.one_sided_front = true;
    std::string md;
    // The last scheme is the reference's (its Richardson limits serve every scheme).
    const Json study = coulomb_study({0.5, 1, 2}, {0.3, 0.45},
                                     {{"minmod", minmod}, {"mc", mc}, {"mc + one-sided front", mc1}}, 20,
                                     static_cast<int>(prm.get_integer("bench/da_study_levels")), md);
    ctx.out.write("study.json", study.dump(2) + "\n");
    ctx.out.write("study.md", md);
    std::cout << md;
    results["study"] = study["worst_over_cases"];
  }
  say("load average after: " + load_average());
  write_summary(ctx.out, "bench", prm, results);
  say("summary: " + ctx.out.path("summary.json"));
}
}  // namespace viscol::app
