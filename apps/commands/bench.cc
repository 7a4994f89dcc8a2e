// viscol bench: the DEM reference scene (docs/dem.md), particle-steps per second per configuration.
#include "apps/command.h"
#include "apps/commands/bench_depth_averaged.h"
#include "apps/commands/bench_stability.h"
#include "coupling/common/material.h"
#include "coupling/common/summary.h"
#include "dem/dem_parameters.h"
#include "dem/scenes/bed.h"

#include <omp.h>

#include <chrono>
#include <ctime>
#include <fstream>
#include <iostream>
#include <sstream>

namespace viscol::app
{
namespace
{
std::string load_average()
{
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  f >> a >> b >> c;
  return a + " " + b + " " + c;
}

double cpu_seconds()
{
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

std::vector<int> parse_threads(const std::string& text)
{
  std::vector<int> t;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ','))
  {
    try
    {
      const int n = std::stoi(item);
      if (n < 1 || n > 256)
        throw std::out_of_range("threads");
      t.push_back(n);
    }
    catch (const std::exception&)
    {
      throw InputError("bench/threads: '" + text + "' is not a comma-separated list of counts");
    }
  }
  if (t.empty())
    throw InputError("bench/threads: empty");
  return t;
}

void run_dem_bench(RunContext& ctx)
{
  const Parameters& prm = ctx.prm;
  const Material material = Material::parse(prm);
  material.validate();
  const dem::DemParameters dp = dem::DemParameters::parse(prm);
  dem::BedSpec spec;
  spec.n_particles = static_cast<std::size_t>(prm.get_integer("bench/particles"));
  spec.d_min = material.d_min;
  spec.d_max = material.d_max;
  spec.rho = material.rho_p;
  spec.gravity = prm.get_double("bench/gravity_g") * 9.81;
  spec.wall_mu = material.mu_p;
  spec.lateral_size = prm.get_double("bench/lateral_size");
  spec.lateral_diameters = prm.get_double("bench/lateral_diameters");
  const long steps = prm.get_integer("bench/steps");
  const double eta_lub = prm.get_double("bench/eta_f_lubricated");
  const std::vector<int> threads = parse_threads(prm.get("bench/threads"));
  const std::string which = prm.get("bench/configurations");
  std::vector<bool> lubrication_cases;
  if (which != "lubricated")
    lubrication_cases.push_back(false);
  if (which != "dry")
    lubrication_cases.push_back(true);

  Material dry_material = material;
  dry_material.eta_f = 0;
  const dem::SimulationSettings dry = dem::make_settings(dry_material, dp);
  Material wet_material = material;
  wet_material.eta_f = eta_lub;
  const dem::SimulationSettings wet = dem::make_settings(wet_material, dp);

  auto say = [&](const std::string& s) {
    std::cout << s << std::endl;
    ctx.out.log(s);
  };
  const auto t_prep0 = std::chrono::steady_clock::now();
  dem::Bed bed;
  const std::string csv = prm.get("bench/initial_csv");
  if (csv.empty())
  {
    omp_set_num_threads(ctx.threads);
    bed = dem::prepare_bed(spec, dry, say);
    ctx.out.write("bed.csv", dem::bed_csv(bed));
  }
  else
    bed = dem::read_bed_csv(csv, spec);
  const double prep_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_prep0).count();

  Json results;
  results["scene"] = {{"particles", bed.particles.size()},
                      {"d_min_m", spec.d_min},
                      {"d_max_m", spec.d_max},
                      {"box_m", {bed.domain.length(0), bed.domain.length(1), bed.top - bed.bottom}},
                      {"lateral_size_m", bed.domain.length(0)},
                      {"solid_fraction", bed.solid_fraction},
                      {"contacts_per_grain", bed.mean_contacts},
                      {"gravity_m_s2", spec.gravity},
                      {"alpha", dry.contact.alpha},
                      {"time_step_s", dry.dt},
                      {"preparation_steps", bed.preparation_steps},
                      {"preparation_seconds", prep_seconds},
                      {"source", csv.empty() ? "prepared (bed.csv)" : csv}};
  Json configs = Json::array();
  for (const bool lubricated : lubrication_cases)
    for (const int nt : threads)
    {
      omp_set_num_threads(nt);
      dem::Simulation sim = dem::make_bed_simulation(bed, spec, lubricated ? wet : dry);
      sim.initialise();
      const long warm = std::min<long>(200, steps / 10 + 1);
      sim.run(warm);
      const std::size_t builds0 = sim.neighbour_list().n_builds();
      const std::string load_before = load_average();
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = cpu_seconds();
      sim.run(steps);
      const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double cpu = cpu_seconds() - c0;
      dem::Bed state = bed;
      dem::measure_bed(sim, state);
      const double rate = static_cast<double>(sim.particles().size()) * steps / sec;
      std::ostringstream line;
      line << (lubricated ? "lubricated" : "dry       ") << " threads " << nt << ": " << steps
           << " steps in " << sec << " s, " << rate << " particle-steps/s (CPU " << cpu
           << " s over all threads; list "
           << sim.neighbour_list().n_entries() << " entries, "
           << sim.neighbour_list().n_builds() - builds0 << " rebuilds, "
           << (lubricated ? "far pairs every " + std::to_string(sim.far_interval_in_use()) +
                                " steps, "
                          : std::string())
           << (sim.thread_partitions() > 1
                   ? "steps on one thread " +
                         std::to_string(sim.thread_governor().steps_on_one_thread()) + " of " +
                         std::to_string(sim.thread_governor().steps_on_one_thread() +
                                        sim.thread_governor().steps_on_team()) +
                         " (" + std::to_string(sim.thread_governor().switches()) +
                         " switches), "
                   : std::string())
           << "contacts/grain "
           << state.mean_contacts << ", solid fraction " << state.solid_fraction
           << "; load average " << load_before << ")";
      say(line.str());
      configs.push_back({{"lubricated", lubricated},
                         {"eta_f_Pa_s", lubricated ? eta_lub : 0.0},
                         {"threads", nt},
                         {"steps", steps},
                         {"run_seconds", sec},
                         {"cpu_seconds", cpu},
                         {"particle_steps_per_cpu_second",
                          static_cast<double>(sim.particles().size()) * steps / cpu},
                         {"particle_steps_per_second", rate},
                         {"list_entries", sim.neighbour_list().n_entries()},
                         {"rebuilds", sim.neighbour_list().n_builds() - builds0},
                         {"far_lubrication_interval_steps", lubricated ? sim.far_interval_in_use() : 0},
                         {"steps_on_one_thread", sim.thread_governor().steps_on_one_thread()},
                         {"thread_switches", sim.thread_governor().switches()},
                         {"contacts_per_grain", state.mean_contacts},
                         {"solid_fraction", state.solid_fraction},
                         {"load_average_before", load_before},
                         {"load_average_after", load_average()}});
    }
  results["configurations"] = configs;
  write_summary(ctx.out, "bench", prm, results);
  say("summary: " + ctx.out.path("summary.json"));
}
}  // namespace

Command bench_command()
{
  Command c;
  c.name = "bench";
  c.summary = "Benchmarks: particle-steps per second, error against cost";
  c.description =
      "viscol bench --target dem runs the DEM reference scene (dense bed under 50 g between flat "
      "walls, periodic in x and y), dry and lubricated, for each thread count. viscol bench "
      "--target stability maps the largest stable step of the DEM, depth-averaged and 2-D "
      "solvers (stability_map.md/json, docs/stability.md). viscol bench --target depth-averaged "
      "times the depth-averaged kernel (cell-steps per second) on the default collapse, with its "
      "errors against the exact Coulomb stopping time, and with bench/da_study=true runs the "
      "convergence study of docs/depth_averaged.md (study.md).";
  c.declare = [](Parameters& prm) {
    prm.declare("bench/target", "dem", Pattern::choice({"dem", "stability", "depth-averaged"}), "",
                "Which benchmark to run: dem (particle-steps per second), stability (the largest "
                "stable step of each solver, docs/stability.md) or depth-averaged (cell-steps per "
                "second and errors against exact references, docs/depth_averaged.md)");
    prm.declare("bench/particles", "6400", Pattern::integer(10, 10000000), "-",
                "Grains in the reference bed");
    prm.declare("bench/steps", "20000", Pattern::integer(1, 100000000), "-",
                "Timed steps per configuration");
    prm.declare("bench/threads", "1,2", Pattern::text(), "-",
                "Comma-separated OpenMP thread counts to time");
    prm.declare("bench/configurations", "both", Pattern::choice({"both", "dry", "lubricated"}),
                "", "Which configurations to time: dry, lubricated (eta_f_lubricated) or both");
    prm.declare("bench/eta_f_lubricated", "1e-3", Pattern::real(1e-9, 1e3), "Pa s",
                "Fluid viscosity of the lubricated configurations");
    prm.declare("bench/gravity_g", "50", Pattern::real(0, 1e4), "g",
                "Gravity compacting the bed, in units of 9.81 m/s^2");
    prm.declare("bench/initial_csv", "", Pattern::text(), "",
                "Load the bed from a CSV x,y,z,radius (SI) instead of preparing it");
    prm.declare("bench/lateral_diameters", "16", Pattern::real(3, 1000), "mean diameters",
                "Periodic box size in x and y of a prepared bed (rounded to the FCC lattice)");
    prm.declare("bench/lateral_size", "0", Pattern::real(0, 100), "m",
                "Periodic box size in x and y for a CSV bed (0: from the particle extents)");
    Material::declare(prm);
    // The reference scene's grains: d in [2, 3] mm, mu_p 0.1, e 0.2, dry.
    prm.set("material/d_min", "2e-3", "bench default");
    prm.set("material/d_max", "3e-3", "bench default");
    prm.set("material/mu_p", "0.1", "bench default");
    prm.set("material/eta_f", "0", "bench default");
    dem::DemParameters::declare(prm);
    declare_stability_bench(prm);
    declare_depth_averaged_bench(prm);
  };
  c.run = [](RunContext& ctx) {
    if (ctx.prm.get("bench/target") == "stability")
      run_stability_bench(ctx);
    else if (ctx.prm.get("bench/target") == "depth-averaged")
      run_depth_averaged_bench(ctx);
    else
      run_dem_bench(ctx);
  };
  c.shortcuts = {{"--target", "bench/target", "", "benchmark to run"},
                 {"--quick", "bench/steps", "1000", "1000 timed steps per configuration"}};
  return c;
}
}  // namespace viscol::app
