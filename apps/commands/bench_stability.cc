// viscol bench --target stability: wires the DEM probes (dem/scenes/stability.h), the
// two continuum collapses and the step search (coupling/common/step_search.h) into the
// stability map; writes stability_map.{json,md} and summary.json. See docs/stability.md.
#include "apps/commands/bench_stability.h"

#include "continuum/depth_averaged/collapse.h"
#include "continuum/mu_i_2d/collapse.h"
#include "coupling/collapse/column.h"
#include "coupling/collapse/metrics.h"
#include "coupling/common/material.h"
#include "coupling/common/step_search.h"
#include "coupling/common/summary.h"
#include "coupling/rheology/rheology_law.h"
#include "dem/dem_parameters.h"
#include "dem/scenes/stability.h"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

namespace viscol::app
{
namespace
{
std::string fmt(double v, int precision = 3)
{
  if (!std::isfinite(v))
    return "-";
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

double seconds_since(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct MapRow
{
  std::string solver, scene, setting;
  Json setting_json;
  std::string ratio_name;         // what the ratio is
  double estimate = NAN;          // s, the step the ratio multiplies (DEM: unit-safety estimate)
  std::string estimate_limited_by;
  double default_ratio = NAN;     // the ratio of the current default
  std::vector<StepTolerance> tolerances;
  StepSearchResult search;
  double seconds = 0;

  std::string table_line() const
  {
    std::ostringstream s;
    s << "| " << solver << " | " << scene << " | " << setting << " | " << fmt(estimate) << " | "
      << (estimate_limited_by.empty() ? "-" : estimate_limited_by) << " | "
      << fmt(search.largest_stable) << " | " << fmt(search.largest_stable * estimate) << " | "
      << fmt(search.smallest_unstable) << " | " << search.limited_by << " | "
      << fmt(default_ratio) << " | " << search.trials.size() << " | " << fmt(seconds, 2) << " |";
    return s.str();
  }

  Json to_json() const
  {
    Json tol = Json::array();
    for (const auto& t : tolerances)
      tol.push_back({{"quantity", t.name}, {"relative", t.relative}, {"absolute", t.absolute}});
    Json j = {{"solver", solver},
              {"scene", scene},
              {"setting", setting_json},
              {"ratio", ratio_name},
              {"estimate_s", std::isfinite(estimate) ? Json(estimate) : Json(nullptr)},
              {"estimate_limited_by", estimate_limited_by},
              {"default_ratio", default_ratio},
              {"tolerances", tol},
              {"seconds", seconds}};
    j["search"] = search.to_json();
    return j;
  }
};

const char* table_header =
    "| solver | scene | setting | step the ratio multiplies (s) | its limit | largest stable "
    "ratio | largest stable step (s) | first unstable ratio | limited by | default ratio | "
    "trials | wall s |\n|---|---|---|---|---|---|---|---|---|---|---|---|";

/// A solver's failure message reduced to its criterion (the trials keep the values).
std::string short_failure(const std::string& what)
{
  if (what.find("non-finite") != std::string::npos || what.find("NaN") != std::string::npos)
    return "NaN / non-finite state";
  if (what.find("no positive step") != std::string::npos)
    return "no positive step";
  return what.size() > 80 ? what.substr(0, 80) + "..." : what;
}

bool wanted(const std::vector<std::string>& scenes, const std::string& s)
{
  for (const auto& w : scenes)
    if (w == s)
      return true;
  return false;
}

// ---- DEM ------------------------------------------------------------------------------------
struct DemCase
{
  double d, E, e, eta, gap_min;
  bool exact;
  std::string text() const
  {
    std::ostringstream s;
    s << "d " << fmt(d * 1e3) << " mm, E " << fmt(E) << " Pa, e " << fmt(e) << ", eta_f "
      << fmt(eta) << " Pa s";
    if (eta > 0)
      s << ", " << (exact ? "exact" : "explicit") << ", gap_min " << fmt(gap_min) << " d";
    return s.str();
  }
  Json json() const
  {
    return {{"diameter_m", d},   {"youngs_modulus_Pa", E},
            {"restitution", e},  {"eta_f_Pa_s", eta},
            {"lubrication_integration", eta > 0 ? (exact ? "exact" : "explicit") : "-"},
            {"gap_min_d", gap_min}};
  }
};

dem::SimulationSettings dem_settings(const Parameters& prm, const DemCase& c, double d_min,
                                     double d_max)
{
  Material m = Material::parse(prm);
  m.d_min = d_min;
  m.d_max = d_max;
  m.youngs_modulus = c.E;
  m.restitution = c.e;
  m.eta_f = c.eta;
  dem::DemParameters dp = dem::DemParameters::parse(prm);
  dp.gap_min = c.gap_min;
  dp.lubrication_integration = c.exact ? dem::LubricationIntegration::exact
                                       : dem::LubricationIntegration::explicit_forces;
  return dem::make_settings(m, dp);
}

std::vector<DemCase> dem_cases(const Parameters& prm, double d, double E)
{
  const auto es = parse_number_list(prm.get("stability/restitutions"), "stability/restitutions");
  const auto etas = parse_number_list(prm.get("stability/viscosities"), "stability/viscosities");
  const auto gaps = parse_number_list(prm.get("stability/gap_min"), "stability/gap_min");
  std::vector<bool> schemes;
  for (const auto& w : parse_word_list(prm.get("stability/schemes")))
  {
    if (w != "explicit" && w != "exact")
      throw InputError("stability/schemes: '" + w + "' is neither explicit nor exact");
    schemes.push_back(w == "exact");
  }
  if (schemes.empty())
    throw InputError("stability/schemes: empty");
  std::vector<DemCase> out;
  for (double e : es)
    for (double eta : etas)
    {
      if (eta == 0)
      {
        out.push_back({d, E, e, 0, gaps.front(), false});
        continue;
      }
      for (double g : gaps)
        for (bool exact : schemes)
          out.push_back({d, E, e, eta, g, exact});
    }
  return out;
}

template <class Probe>
MapRow dem_row(const std::string& scene, const DemCase& c, const Probe& probe, double resolution,
               double default_safety)
{
  const auto t0 = std::chrono::steady_clock::now();
  MapRow row;
  row.solver = "DEM";
  row.scene = scene;
  row.setting = c.text();
  row.setting_json = c.json();
  row.ratio_name = "dt / unit-safety estimate min(t_R, t_H/10[, t_L explicit])";
  row.estimate = probe.estimate().stable;
  row.estimate_limited_by = probe.estimate().limited_by;
  row.default_ratio = default_safety;
  row.tolerances = probe.tolerances();
  StepSearchSettings ss = probe.search_settings();
  ss.resolution = resolution;
  row.search = find_largest_stable_ratio([&](double r) { return probe(r); }, row.tolerances, ss);
  row.seconds = seconds_since(t0);
  row.setting_json["duration_s"] = probe.duration();
  return row;
}

// ---- continuum ------------------------------------------------------------------------------
/// The collapse defaults (FAM material, the 40 mm column, paper law), read from a fresh set of
/// the collapse's own declarations: `viscol collapse` with no input.
struct CollapseDefaults
{
  Material material;
  ColumnGeometry column;
  MetricsSettings metrics;
  depth_averaged::DepthAveragedSettings da;
  mu_i_2d::Settings two_d;
  CollapseDefaults()
  {
    Parameters p;
    Material::declare(p);
    ColumnGeometry::declare(p);
    MetricsSettings::declare(p);
    depth_averaged::DepthAveragedSettings::declare(p);
    mu_i_2d::Settings::declare(p);
    material = Material::parse(p);
    column = ColumnGeometry::parse(p);
    // The map's continuum scenes are the 40 mm FAM column it was measured on (docs/stability.md),
    // not the `column` default.
    column.length = column.height = 0.04;
    column.channel_length = 0.2;
    metrics = MetricsSettings::parse(p, material.d_mean());
    da = depth_averaged::DepthAveragedSettings::parse(p);
    two_d = mu_i_2d::Settings::parse(p);
  }
};

StepProbe da_probe(const CollapseDefaults& c, depth_averaged::DepthAveragedSettings s, double cfl)
{
  StepProbe out;
  s.scheme.cfl = cfl;
  s.vtu = false;
  try
  {
    const auto run = depth_averaged::run_collapse(s, c.column, c.material,
                                                  rheology::RheologyLaw::paper_default(),
                                                  c.metrics, nullptr);
    out.values = {run.metrics.runout, run.metrics.final_height, run.mass_error};
    out.finished = true;
    out.seconds = run.wall_time;
  }
  catch (const InputError&)
  {
    throw;
  }
  catch (const std::runtime_error& e)
  {
    out.failure = short_failure(e.what());
  }
  return out;
}

MapRow da_row(const CollapseDefaults& c, const std::string& scene, bool guard, double resolution)
{
  const auto t0 = std::chrono::steady_clock::now();
  depth_averaged::DepthAveragedSettings s = c.da;
  s.scheme.positivity_guard = guard;
  Json setting = {{"n_cells", s.n_cells}, {"positivity_guard", guard}};
  if (scene == "dam break")
  {
    s.friction = depth_averaged::Friction::none;
    s.end_time = 0.1;  // the front 2 c0 t stays inside the channel
    setting["friction"] = "none";
    setting["end_time_s"] = s.end_time;
  }
  MapRow row;
  row.solver = "depth-averaged";
  row.scene = scene;
  row.setting = std::string(guard ? "positivity guard on (production)" : "guard off (the scheme alone)") +
                ", " + std::to_string(s.n_cells) + " cells, MUSCL-HLL SSP-RK2";
  row.setting_json = setting;
  row.ratio_name = "CFL number";
  row.default_ratio = c.da.scheme.cfl;
  row.tolerances = {{"runout_m", 0.01, 0}, {"final_height_m", 0.01, 0}, {"mass_error", 0, 1e-9}};
  StepSearchSettings ss;
  ss.reference_ratio = 0.05;
  ss.start_ratio = 0.1;
  ss.max_ratio = guard ? 0.5 : 4;  // 0.5: the bound of depth_averaged/cfl with the guard
  ss.resolution = resolution;
  row.search = find_largest_stable_ratio([&](double r) { return da_probe(c, s, r); },
                                         row.tolerances, ss);
  row.seconds = seconds_since(t0);
  return row;
}

/// Cost against CFL with the guard on: steps, halved steps, runout.
Json da_cost_table(const CollapseDefaults& c, std::ostream& md)
{
  Json rows = Json::array();
  md << "\n| CFL | steps | steps halved by the guard | runout (m) | wall s |\n|---|---|---|---|---|\n";
  for (double cfl : {0.1, 0.2, 0.3, 0.4, 0.45, 0.5})
  {
    depth_averaged::DepthAveragedSettings s = c.da;
    s.scheme.cfl = cfl;
    s.vtu = false;
    const auto run = depth_averaged::run_collapse(s, c.column, c.material,
                                                  rheology::RheologyLaw::paper_default(),
                                                  c.metrics, nullptr);
    rows.push_back({{"cfl", cfl},
                    {"steps", run.n_steps},
                    {"retries", run.retries},
                    {"runout_m", run.metrics.runout},
                    {"wall_seconds", run.wall_time}});
    md << "| " << cfl << " | " << run.n_steps << " | " << run.retries << " | "
       << fmt(run.metrics.runout, 6) << " | " << fmt(run.wall_time, 2) << " |\n";
  }
  return rows;
}

/// x of the centroid of h(x) (trapezoid rule), m: a continuous measure of how far the mass moved
/// (the front of a coarse 2-D profile jumps by one profile column).
double centroid(const SurfaceProfile& p)
{
  double m = 0, mx = 0;
  for (std::size_t k = 1; k < p.x.size(); ++k)
  {
    const double dx = p.x[k] - p.x[k - 1];
    m += 0.5 * dx * (p.h[k] + p.h[k - 1]);
    mx += 0.5 * dx * (p.x[k] * p.h[k] + p.x[k - 1] * p.h[k - 1]);
  }
  return m > 0 ? mx / m : 0.0;
}

StepProbe two_d_probe(const CollapseDefaults& c, mu_i_2d::Settings s, double factor)
{
  StepProbe out;
  s.cfl = c.two_d.cfl * factor;
  s.max_time_step = c.two_d.max_time_step * factor;
  s.allow_large_cfl = true;
  const auto t0 = std::chrono::steady_clock::now();
  try
  {
    mu_i_2d::CollapseIO io;
    io.monitor_range = false;
    const auto run = mu_i_2d::run_collapse(s, c.material, c.column,
                                           rheology::RheologyLaw::paper_default(), MPI_COMM_WORLD, io);
    const CollapseMetrics m = measure_collapse(c.column, run.history, c.metrics);
    out.values = {m.runout, centroid(run.history.back()) - centroid(run.history.front()),
                  run.max_phase_volume_error};
    out.finished = true;
  }
  catch (const InputError&)
  {
    throw;
  }
  catch (const std::runtime_error& e)
  {
    out.failure = short_failure(e.what());
  }
  out.seconds = seconds_since(t0);
  return out;
}

MapRow two_d_row(const CollapseDefaults& c, double resolution)
{
  const auto t0 = std::chrono::steady_clock::now();
  mu_i_2d::Settings s = c.two_d;
  s.cells_per_height = 4;
  s.adaptive_levels = 0;
  s.end_time = 0.25;
  s.vtu_interval = 0;
  MapRow row;
  row.solver = "2-D mu(I)";
  row.scene = "collapse, small and short";
  row.setting = "4 cells per H0, no adaptivity, to t = 0.25 s; cfl = 0.4 f, max_time_step = 2e-3 f";
  row.setting_json = {{"cells_per_height", s.cells_per_height},
                      {"adaptive_levels", s.adaptive_levels},
                      {"end_time_s", s.end_time},
                      {"default_cfl", c.two_d.cfl},
                      {"default_max_time_step_s", c.two_d.max_time_step}};
  row.ratio_name = "factor f on the step rule dt = min(f max_time_step, f cfl h/|u|)";
  row.default_ratio = 1;
  // The front of the c = 1/2 profile moves in steps of one profile column (half a cell): the
  // runout is compared to 0.6 cells, the centroid shift (continuous) to 5 %: it moves by 3-4 %
  // between f = 0.25, 0.5 and 1, not monotonically (the noise floor of this small mesh).
  const double h_fine = c.column.height / s.cells_per_height;
  row.tolerances = {{"runout_m", 0, 0.6 * h_fine}, {"centroid_shift_m", 0.05, 0},
                    {"phase_volume_error", 1.0, 5e-3}};
  StepSearchSettings ss;
  ss.reference_ratio = 0.25;
  ss.start_ratio = 1;
  ss.max_ratio = 64;
  ss.resolution = std::max(resolution, 0.1);
  row.search = find_largest_stable_ratio([&](double r) { return two_d_probe(c, s, r); },
                                         row.tolerances, ss);
  row.seconds = seconds_since(t0);
  return row;
}

/// The smallest largest-stable ratio of each solver's rows: the factor that is safe over the map.
Json conclusions(const std::vector<MapRow>& rows, std::ostream& md)
{
  std::map<std::string, const MapRow*> worst;
  for (const MapRow& r : rows)
  {
    std::string key = r.solver + " / " + r.scene;
    if (r.solver == "DEM")  // dry and exact apart from explicit lubrication
      key += r.setting_json.value("lubrication_integration", "-") == "explicit" ? " / explicit"
                                                                              : " / dry or exact";
    if (!worst.count(key) || r.search.largest_stable < worst[key]->search.largest_stable)
      worst[key] = &r;
  }
  Json j = Json::array();
  md << "\n| solver / scene | smallest largest-stable ratio over the map | at | limited by | "
        "default |\n|---|---|---|---|---|\n";
  for (const auto& [key, r] : worst)
  {
    j.push_back({{"solver_scene", key},
                 {"smallest_largest_stable_ratio", r->search.largest_stable},
                 {"at", r->setting},
                 {"limited_by", r->search.limited_by},
                 {"default_ratio", r->default_ratio}});
    md << "| " << key << " | " << fmt(r->search.largest_stable) << " | " << r->setting << " | "
       << r->search.limited_by << " | " << fmt(r->default_ratio) << " |\n";
  }
  return j;
}
}  // namespace

void declare_stability_bench(Parameters& prm)
{
  prm.declare("stability/scenes", "collision,packing,depth-averaged,mu-i-2d", Pattern::text(), "",
              "Comma-separated parts of the map: collision, packing (DEM), depth-averaged, mu-i-2d");
  prm.declare("stability/youngs_moduli", "2e6,29e9", Pattern::text(), "Pa",
              "DEM grid: Young's moduli (comma-separated)");
  prm.declare("stability/restitutions", "0.2,0.9", Pattern::text(), "-",
              "DEM grid: normal restitution coefficients");
  prm.declare("stability/viscosities", "0,1e-3,0.12,1,10", Pattern::text(), "Pa s",
              "DEM grid: fluid viscosities eta_f (0: dry)");
  prm.declare("stability/schemes", "explicit,exact", Pattern::text(), "",
              "DEM grid: dem/lubrication_integration values for eta_f > 0");
  prm.declare("stability/diameters", "1e-3,2.5e-3", Pattern::text(), "m",
              "DEM grid: grain diameters (collision: exact; packing: uniform in [0.9 d, 1.1 d])");
  prm.declare("stability/gap_min", "0.1,0.01", Pattern::text(), "mean diameters",
              "DEM grid: lubrication roughness cut-offs gap_min (dem/gap_min)");
  prm.declare("stability/packing_particles", "300", Pattern::integer(20, 100000), "-",
              "Grains of the agitated packing");
  prm.declare("stability/resolution", "0.05", Pattern::real(1e-3, 1), "-",
              "Relative width of the final bisection bracket");
  // The lists are checked with the other parameters, before the output folder exists.
  prm.add_check([](const Parameters& p) {
    for (const auto& s : parse_word_list(p.get("stability/scenes")))
      if (s != "collision" && s != "packing" && s != "depth-averaged" && s != "mu-i-2d")
        throw InputError("stability/scenes: unknown part '" + s +
                         "' (allowed: collision, packing, depth-averaged, mu-i-2d)");
    auto positive = [&](const std::string& key, double hi, bool zero_ok) {
      for (double v : parse_number_list(p.get(key), key))
        if (!(zero_ok ? v >= 0 : v > 0) || v > hi)
          throw InputError(key + ": " + std::to_string(v) + " is outside " +
                           (zero_ok ? "[0, " : "(0, ") + std::to_string(hi) + "]");
    };
    positive("stability/youngs_moduli", 1e13, false);
    positive("stability/restitutions", 1, false);
    positive("stability/viscosities", 1e3, true);
    positive("stability/diameters", 1, false);
    positive("stability/gap_min", 1, false);
    (void)dem_cases(p, 1e-3, 1e9);  // the scheme list
  });
}

void run_stability_bench(RunContext& ctx)
{
  const Parameters& prm = ctx.prm;
  omp_set_num_threads(ctx.threads);
  const auto scenes = parse_word_list(prm.get("stability/scenes"));
  for (const auto& s : scenes)
    if (s != "collision" && s != "packing" && s != "depth-averaged" && s != "mu-i-2d")
      throw InputError("stability/scenes: unknown part '" + s + "'");
  const double resolution = prm.get_double("stability/resolution");
  const double default_safety = dem::DemParameters::parse(prm).time_step_safety;
  const auto t_all = std::chrono::steady_clock::now();
  std::vector<MapRow> rows;
  auto add = [&](MapRow row) {
    std::cout << row.table_line() << std::endl;
    ctx.out.log(row.table_line());
    rows.push_back(std::move(row));
  };
  std::cout << table_header << std::endl;

  const auto diameters = parse_number_list(prm.get("stability/diameters"), "stability/diameters");
  const auto moduli = parse_number_list(prm.get("stability/youngs_moduli"), "stability/youngs_moduli");
  const double rho = Material::parse(prm).rho_p;
  if (wanted(scenes, "collision"))
    for (double d : diameters)
      for (double E : moduli)
        for (const DemCase& c : dem_cases(prm, d, E))
        {
          const dem::CollisionProbe probe(dem_settings(prm, c, d, d), d, rho);
          add(dem_row("head-on collision", c, probe, resolution, default_safety));
        }
  Json beds = Json::array();
  if (wanted(scenes, "packing"))
    for (double d : diameters)
      for (double E : moduli)
      {
        const auto cases = dem_cases(prm, d, E);
        dem::BedSpec spec;
        const auto t0 = std::chrono::steady_clock::now();
        const dem::Bed bed = dem::stability_bed(dem_settings(prm, cases.front(), 0.9 * d, 1.1 * d),
                                                static_cast<std::size_t>(prm.get_integer("stability/packing_particles")),
                                                d, rho, spec);
        beds.push_back({{"diameter_m", d},
                        {"youngs_modulus_Pa", E},
                        {"particles", bed.particles.size()},
                        {"solid_fraction", bed.solid_fraction},
                        {"contacts_per_grain", bed.mean_contacts},
                        {"preparation_steps", bed.preparation_steps},
                        {"preparation_seconds", seconds_since(t0)}});
        for (const DemCase& c : cases)
        {
          const dem::PackingProbe probe(dem_settings(prm, c, 0.9 * d, 1.1 * d), bed, spec);
          MapRow row = dem_row("agitated packing", c, probe, resolution, default_safety);
          if (c.eta > 0)
          {
            // The lubrication stiffness of the bed, per pair and summed per grain.
            const auto damping = probe.lubrication_damping();
            row.setting_json["lubricated_pairs_per_grain"] = damping.pairs_per_grain;
            row.setting_json["pair_damping_time_s"] = damping.pair_time;
            row.setting_json["grain_damping_time_s"] = damping.grain_time;
          }
          add(std::move(row));
        }
      }

  std::ostringstream cost_md;
  Json da_cost;
  if (wanted(scenes, "depth-averaged") || wanted(scenes, "mu-i-2d"))
  {
    const CollapseDefaults defaults;
    if (wanted(scenes, "depth-averaged"))
    {
      for (const char* scene : {"default collapse", "dam break"})
        for (bool guard : {true, false})
          add(da_row(defaults, scene, guard, resolution));
      da_cost = da_cost_table(defaults, cost_md);
    }
    if (wanted(scenes, "mu-i-2d"))
    {
      mu_i_2d::MpiSession mpi;
      add(two_d_row(defaults, resolution));
    }
  }

  std::ostringstream md;
  md << "# Stability map (viscol bench --target stability)\n\n"
     << "Revision " << git_revision() << ", " << utc_timestamp() << ", command: `"
     << ctx.out.command_line() << "`, " << seconds_since(t_all) << " s.\n\n"
     << "A ratio is stable when the run finishes without the solver's blow-up detection and "
        "every measured quantity is within its tolerance of the small-step reference "
        "(stability_map.json: tolerances, reference values, every trial).\n\n"
     << table_header << "\n";
  for (const MapRow& r : rows)
    md << r.table_line() << "\n";
  std::ostringstream concl;
  const Json summary_rows = conclusions(rows, concl);
  md << "\n## Smallest largest-stable ratio per solver and scene\n" << concl.str();
  if (!da_cost.is_null())
    md << "\n## Depth-averaged: cost against CFL (guard on, default collapse)\n" << cost_md.str();
  std::cout << concl.str() << cost_md.str();

  Json map;
  map["viscol"] = provenance(ctx.out);
  map["definition"] =
      "stable: finished without blow-up detection and every quantity within max(relative |ref|, "
      "absolute) of the reference ratio's value";
  Json jr = Json::array();
  for (const MapRow& r : rows)
    jr.push_back(r.to_json());
  map["rows"] = jr;
  map["smallest_per_solver"] = summary_rows;
  map["packing_beds"] = beds;
  map["depth_averaged_cost"] = da_cost;
  map["wall_seconds"] = seconds_since(t_all);
  ctx.out.write("stability_map.json", map.dump(2) + "\n");
  ctx.out.write("stability_map.md", md.str());
  Json results;
  results["stability_map"] = "stability_map.json";
  results["rows"] = rows.size();
  results["smallest_per_solver"] = summary_rows;
  results["wall_seconds"] = seconds_since(t_all);
  write_summary(ctx.out, "bench", prm, results);
  std::cout << "stability map: " << ctx.out.path("stability_map.md") << std::endl;
}

}  // namespace viscol::app
