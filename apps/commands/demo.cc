// viscol demo: the whole chain on the embedded default, each stage a subcommand run into its own
// folder: calibrate -> rheology.json -> collapses (depth-averaged, mu-i-2d, dem) -> compare,
// then report.md. A stage that is not built yet, or fails, is reported and the chain goes on.

#include "apps/command.h"
#include "coupling/collapse/compare.h"
#include "coupling/common/summary.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iomanip>
#include <map>
#include <sstream>

namespace viscol::app
{
namespace
{
struct Stage
{
  std::string id, command;
  std::vector<std::string> sets;
  std::string folder = "";  // empty: <root>/<id>
};

// Sizes of each stage for demo/size (quick | default | full). The accuracy each buys is in the
// solvers' docs pages and in the report.
std::vector<std::string> size_sets(const std::string& size, const std::string& stage)
{
  static const std::map<std::string, std::map<std::string, std::vector<std::string>>> table = {
      // quick: a 6 mm column (about 250 grains in the DEM, soft, stopped early) so that the chain
      // runs in seconds; a smoke run of every stage, not a measurement (docs/dem_collapse.md).
      // default: a 12 mm column, the DEM run to rest (at most 1 s). full: a 40 mm column (the
      // `column` default is 25 mm: the DEM default's size; 40 mm has 2.6x its grains).
      // Every collapse stage of one size uses the same column, so compare compares like with like.
      {"quick",
       {{"calibrate",  // four tiny dry cells; the viscous parameters stay the paper's
         // (a box of 9 d holds 3 lubrication cut-offs: the loop's lubricated cells share the
         // sweep's cell settings, so that its points are kept)
         {"sweep/targets=0.05:0, 0.1:0, 0.2:0, 0.4:0", "calibrate/hold=I_c0, mu_3v, I_v0, beta_v",
          "shear_cell/n_particles=500", "shear_cell/lateral_size=9", "shear_cell/bulk_exclusion=2",
          "shear_cell/max_wall_time=120"}},  // a safety cap: the strain budget (12) ends them, whatever the load
        {"collapse-mu-i-2d",
         {"column/length=0.006", "column/height=0.006", "column/channel_length=0.03",
          "mu_i_2d/cells_per_height=6", "mu_i_2d/adaptive_levels=0", "mu_i_2d/end_time=0.2",
          "mu_i_2d/vtu_interval=0"}},
        {"collapse-depth-averaged",
         {"column/length=0.006", "column/height=0.006", "column/channel_length=0.03",
          "depth_averaged/vtu=false"}},
        {"collapse-dem",
         {"column/length=0.006", "column/height=0.006", "column/channel_length=0.03",
          "dem_collapse/youngs_modulus=1e6", "dem_collapse/vtk_every=0",
          // two packings: the ensemble's band in compare.json (a smoke run of it)
          "dem_collapse/seeds=2", "dem_collapse/strict_rest_speed=0.1"}},
        // the loop's cells: the sweep's cell settings (its points are kept), capped at 10 s
        // (the cap is not part of a point's key); a smoke run of the loop, not a calibration
        {"calibrate-round", {"shear_cell/max_wall_time=10", "calibrate/target_Ic_min=0.02"}}}},
      {"default",
       // calibrate's default sweep; a safety cap far above its viscous cells' cost (the strain
       // budget ends them): a cap that binds makes the fitted points depend on the host's load
       {{"calibrate", {"shear_cell/max_wall_time=2400"}},
        {"collapse-mu-i-2d",
         {"column/length=0.012", "column/height=0.012", "column/channel_length=0.05",
          // 24 cells per H0: the coarsest mesh whose deposit angle at this rest test agrees
          // with the next finer one's within 1 deg (the resolution study of docs/mu_i_2d.md)
          "mu_i_2d/cells_per_height=24", "mu_i_2d/adaptive_levels=1", "mu_i_2d/end_time=1.5",
          // at rest by the DEM's own test, 0.1 sqrt(g d_mean) = 9.9 mm/s for the FAM's 1 mm
          // (dem_collapse/rest_speed): both deposits are compared at the same definition of rest
          "mu_i_2d/rest_speed=0.0099"}},
        {"collapse-depth-averaged",
         {"column/length=0.012", "column/height=0.012", "column/channel_length=0.05",
          // at rest, and flowing in its range report, by the same speed as the 2-D and DEM runs
          // (0.1 sqrt(g d_mean)): the creep below it is neither flow nor a later deposit
          "depth_averaged/stop_velocity=0.0099"}},
        {"collapse-dem",
         {"column/length=0.012", "column/height=0.012", "column/channel_length=0.05",
          "dem_collapse/max_time=1.0",
          // three packings: the DEM's band (mean +- standard error) in compare.json and the
          // verdicts; at rest by the test the 2-D run uses (0.1 sqrt(g d_mean)), so both deposits
          // are compared at one definition of rest
          "dem_collapse/seeds=3", "dem_collapse/strict_rest_speed=0.1"}},
        // the loop's cells: a cell's steps per strain grow as 1/I_c, so none below I_c 0.005
        // (about twice the cost of the sweep's viscous cells at 0.01, by that rule); flow below is served there
        {"calibrate-round", {"calibrate/target_Ic_min=0.005"}}}},
      {"full",
       {{"calibrate",
         // the default's targets but its two viscous cells: at 2500 grains and kappa 1e4 they
         // would cost hours each (12x the steps per strain of the default's); the viscous end
         // at this size is examples/calibrate_viscous.prm's job
         {"sweep/targets=0.02:0, 0.06:0, 0.2:0, 0.5:0, 0.06:0.01, 0.1:0.02, 0.2:0.03, 0.1:0.05, 0.2:0.1",
          "shear_cell/n_particles=2500", "shear_cell/lateral_size=10",
          "shear_cell/stiffness_number=1e4", "shear_cell/min_stiffness_number=1e4",
          "shear_cell/strain_budget=40", "shear_cell/tolerance_mu=0.01",
          "shear_cell/tolerance_phi=0.002"}},
        {"collapse-mu-i-2d",
         {"column/length=0.04", "column/height=0.04", "column/channel_length=0.2",
          "mu_i_2d/cells_per_height=16", "mu_i_2d/adaptive_levels=2", "mu_i_2d/end_time=1.5"}},
        {"collapse-depth-averaged",
         {"column/length=0.04", "column/height=0.04", "column/channel_length=0.2",
          "depth_averaged/n_cells=800"}},
        {"collapse-dem",
         {"column/length=0.04", "column/height=0.04", "column/channel_length=0.2"}}}},
  };
  const auto& by_stage = table.at(size);
  const auto it = by_stage.find(stage);
  return it == by_stage.end() ? std::vector<std::string>{} : it->second;
}

// How an interrupted demo continues a stage (checkpoint/restart): kept when its folder holds the
// summary.json of a run with the same command and settings; from its checkpoint when it has one
// (the sweep: its points folder, where finished points are kept and interrupted ones resume).
struct StageResume
{
  bool kept = false, from_checkpoint = false;
  double wall_time = 0;  // s, of the kept run where its summary gives it
};

StageResume stage_resume(const std::string& dir, const std::string& command,
                          const std::vector<std::string>& sets)
{
  namespace fs = std::filesystem;
  StageResume r;
  std::string line = " -> viscol " + command;
  for (const auto& s : sets)
    line += " --set " + s;
  const std::string restarted = line + " --set checkpoint/restart=true";
  if (fs::exists(dir + "/summary.json"))
  {
    try
    {
      std::ifstream in(dir + "/summary.json");
      const Json j = Json::parse(in);
      const std::string cmd = j.at("viscol").at("command").get<std::string>();
      const auto ends_with = [&](const std::string& tail) {
        return cmd.size() >= tail.size() && cmd.compare(cmd.size() - tail.size(), tail.size(), tail) == 0;
      };
      if (ends_with(line) || ends_with(restarted))
      {
        r.kept = true;
        const Json& res = j.value("results", Json::object());
        if (res.contains("wall_time") && res["wall_time"].is_number())
          r.wall_time = res["wall_time"].get<double>();
        return r;
      }
    }
    catch (const std::exception&)
    {
      // unreadable: run the stage again
    }
  }
  r.from_checkpoint = command == "calibrate" ? fs::is_directory(dir + "/points")
                                             : fs::exists(dir + "/checkpoint.h5") ||
                                                   fs::exists(dir + "/checkpoint.json") ||
                                                   fs::is_directory(dir + "/checkpoint");
  return r;
}

std::string read_text(const std::string& path)
{
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string size_note(const std::string& size)
{
  if (size == "quick")
    return "a smoke run of every stage, not a measurement: four 500-grain dry shear cells at "
           "I_c 0.05-0.4 fit mu_1c, mu_2c, phi_m, beta_c (I_c0 and the viscous parameters mu_3v, "
           "I_v0, beta_v stay the paper's: that range cannot constrain them), a 6 mm column "
           "(256 DEM grains: it barely flows, its angle means nothing); one round of the "
           "calibration loop with two lubricated cells capped at 10 s (not steady, so not fitted).";
  if (size == "default")
    return "calibrate's default sweep (small soft cells: kappa 1e3, a few hundred grains; "
           "mu_eff to about +-0.015, phi_s to +-0.003 per point, cell-size effects of the order "
           "of 0.02 in mu, docs/shear_cell.md), a 12 mm column in every collapse model; the 2-D "
           "collapse at 24 cells per H0 (at the DEM's rest test, 9.9 mm/s, its repose angle is 0.5 "
           "deg from 32 cells' and its runout 0.3 %; 16 cells read the angle 4.4 deg lower). The "
           "continuum is still slumping at that test: stopped at 2 mm/s the 32-cell deposit "
           "reads 28.9 deg and 24.6 mm (docs/mu_i_2d.md, \"The demo's column\").";
  return "2500-grain cells at kappa 1e4 and a 40 mm column (12 500 DEM grains) in every collapse model.";
}

Json read_json_file(const std::string& path)
{
  std::ifstream in(path);
  if (!in)
    return Json();
  try
  {
    return Json::parse(in);
  }
  catch (const std::exception&)
  {
    return Json();
  }
}

std::string number_text(const Json& v, int precision = 3)
{
  if (!v.is_number())
    return "-";
  std::ostringstream o;
  o << std::setprecision(precision) << v.get<double>();
  return o.str();
}

/// The friction laws fitted beside the chosen one (rheology.json other_laws with status ok) that
/// a continuum solver can use (collapse/rheology_law's choices).
std::vector<std::string> fitted_friction_laws(const std::string& rheology)
{
  std::vector<std::string> out;
  const Json r = read_json_file(rheology);
  if (!r.is_object() || !r.contains("other_laws"))
    return out;
  for (const char* law : {"jop_mu", "boyer_mu", "trulsson_mu", "tapia_mu", "ge_mu", "eq3_1a_mu", "eq3_1b_mu"})
    if (r["other_laws"].contains(law) && r["other_laws"][law].value("status", "") == "ok")
      out.push_back(law);
  return out;
}

/// Depth-averaged runs of the same column with every fitted friction law, against the DEM.
struct LawRun
{
  std::string law, dir, message;  // message: why the run did not finish (empty when it did)
};

std::string law_section(const std::string& root, const std::vector<LawRun>& runs)
{
  if (runs.empty())
    return "";
  const Json dem = read_json_file(root + "/collapse-dem/summary.json");
  const Json* dm = dem.is_object() && dem.contains("results") ? &dem["results"]["metrics"] : nullptr;
  const double dem_runout = dm && (*dm)["runout_m"].is_number() ? (*dm)["runout_m"].get<double>() : NAN;
  const double dem_angle =
      dm && (*dm)["repose_angle_deg"].is_number() ? (*dm)["repose_angle_deg"].get<double>() : NAN;
  std::ostringstream md;
  md << "\n## Which fitted law? (depth-averaged, same column)\n\n"
     << "Every friction law the calibration fitted (rheology.json `other_laws`, with its own phi_s "
        "law), used in turn by the depth-averaged solver (`collapse/rheology_law`, 0.1-0.3 s "
        "each); differences against the DEM collapse. A law that could not be used says why.\n\n"
     << "| law | runout [mm] | vs DEM | repose [deg] | vs DEM [deg] | note |\n|---|---|---|---|---|---|\n";
  for (const auto& [law, dir, message] : runs)
  {
    const Json s = read_json_file(dir + "/summary.json");
    if (!message.empty() || !s.is_object() || !s.contains("results"))
    {
      md << "| " << law << " | - | - | - | - | " << (message.empty() ? "did not run" : message) << " |\n";
      continue;
    }
    const Json& m = s["results"]["metrics"];
    const double runout = m.value("runout_m", NAN), angle = m.value("repose_angle_deg", NAN);
    std::ostringstream row;
    row << std::fixed << std::setprecision(1) << "| " << law << (law == "chosen" ? " (rheology.json `law`)" : "")
        << " | " << 1e3 * runout << " | ";
    if (std::isfinite(dem_runout))
      row << std::showpos << 100 * (runout - dem_runout) / dem_runout << std::noshowpos << " %";
    else
      row << "-";
    row << " | " << angle << " | ";
    if (std::isfinite(dem_angle))
      row << std::showpos << angle - dem_angle << std::noshowpos;
    else
      row << "-";
    row << " | |\n";
    md << row.str();
  }
  return md.str();
}

/// The sweep's points and the fitted law against the paper's values.
std::string calibration_section(const std::string& dir, const std::string& rheology)
{
  const Json summary = read_json_file(dir + "/summary.json");
  if (summary.is_null())
    return "\n## Calibration\n\nThe calibration did not finish (see `calibrate/log.txt`).\n";
  std::ostringstream md;
  const Json& r = summary["results"];
  md << "\n## Calibration\n\n";
  if (r.contains("sweep"))
  {
    const auto csv = read_text(dir + "/points.csv");
    md << r["sweep"]["n_points"].get<long>() << " shear cells (" << r["sweep"]["n_run"].get<long>()
       << " run, " << r["sweep"]["n_kept"].get<long>() << " kept from an earlier run) in "
       << number_text(r["sweep"]["wall_time_s"], 4) << " s; " << r["n_fitted"].get<long>()
       << " fitted. Table: `calibrate/points.csv`, `calibrate/points.h5`.\n\n"
       << "| point | status | steady | strain | wall [s] | stop |\n|---|---|---|---|---|---|\n";
    for (const auto& p : r["sweep"]["points"])
      md << "| " << p["label"].get<std::string>() << " | " << p.value("status", "") << " | "
         << (p.value("steady", false) ? "yes" : "**no**") << " | "
         << number_text(p.value("total_strain", Json())) << " | "
         << number_text(p.value("wall_time_s", Json())) << " | "
         << p.value("stop_reason", p.value("message", "")) << " |\n";
  }
  if (!rheology.empty() && r.contains("rheology"))
  {
    const Json& law = r["rheology"];
    md << "\nFitted `" << law["law"].get<std::string>() << "` (paper's values for its material in "
       << "brackets; held parameters: "
       << (r["held_parameters"].empty() ? std::string("none") : r["held_parameters"].dump()) << "):\n\n"
       << "| parameter | fitted | +- | paper |\n|---|---|---|---|\n";
    static const std::map<std::string, double> paper = {
        {"mu_1c", 0.265}, {"mu_2c", 0.625}, {"I_c0", 0.35},   {"mu_3v", 1.1},
        {"I_v0", 0.05},   {"phi_m", 0.605}, {"beta_c", 0.25}, {"beta_v", 0.78}};
    for (const auto& [name, value] : law["parameters"].items())
      md << "| " << name << " | " << number_text(value, 4) << " | "
         << number_text(law.contains("errors") ? law["errors"].value(name, Json()) : Json(), 2)
         << " | " << (paper.count(name) ? number_text(paper.at(name)) : "-") << " |\n";
    if (law.contains("inertial_part") && law["inertial_part"].value("from", "") != "joint fit")
      md << "\nThe inertial part (mu_1c, mu_2c, I_c0) is the dry cells' Jop fit, as in the paper's "
            "Eq. 3.1a, with its errors: "
         << law["inertial_part"].value("reason", std::string()) << ".\n";
    if (law.contains("validity"))
      md << "\nCalibrated range: I_c in [" << number_text(law["validity"]["Ic_min"]) << ", "
         << number_text(law["validity"]["Ic_max"]) << "], I_v in ["
         << number_text(law["validity"]["Iv_min"]) << ", " << number_text(law["validity"]["Iv_max"])
         << "]. The paper's material differs (mu_p 0.1, d 2-3 mm): its values are a scale, not a "
            "target.\n";
  }
  for (const char* png : {"fig04_dry_and_viscous.png", "fig06_mu.png", "fig07_phi.png", "fig09_mu_vs_phi.png"})
    if (std::filesystem::exists(dir + "/" + png))
      md << "\n![" << png << "](calibrate/" << png << ")\n";
  return md.str();
}

/// What the calibration loop reads of a continuum collapse: the share of its flowing measure
/// outside the calibrated box (results/rheology_range), the allowed share
/// (collapse/out_of_range_fraction), runout and repose angle.
struct FlowState
{
  bool read = false;
  double outside = NAN, allowed = NAN, runout = NAN, angle = NAN;
};

FlowState flow_state(const std::string& dir)
{
  FlowState f;
  const Json s = read_json_file(dir + "/summary.json");
  if (!s.is_object() || !s.contains("results"))
    return f;
  const Json& r = s["results"];
  const auto num = [](const Json& j, const char* key) {
    return j.is_object() && j.contains(key) && j[key].is_number() ? j[key].get<double>() : NAN;
  };
  if (r.contains("rheology_range"))
  {
    f.outside = num(r["rheology_range"], "fraction_outside");
    f.allowed = num(r["rheology_range"], "max_fraction");
  }
  if (r.contains("metrics"))
  {
    f.runout = num(r["metrics"], "runout_m");
    f.angle = num(r["metrics"], "repose_angle_deg");
  }
  f.read = std::isfinite(f.outside) && std::isfinite(f.runout);
  return f;
}

/// One round of the calibration loop: the cells it added (targets, their summed wall time) and
/// the continuum collapses run on the law refitted with them.
struct Iteration
{
  int index = 0;
  std::string targets;             // I_c:I_v, ... added this round (empty in round 0)
  int cells_added = 0;
  double cells_wall_s = 0;         // s, summed wall time of the cells run this round
  double uncovered_before = NAN, uncovered_after = NAN;  // flow no cell covers (target rule)
  std::string rheology;            // the law the collapses of this round used
  std::map<std::string, std::string> dirs;  // model -> collapse folder
  std::map<std::string, FlowState> flow;    // model -> its state
};

/// The loop's table: one row per round.
std::string iteration_section(const std::vector<Iteration>& rounds, const std::string& stop)
{
  if (rounds.empty())
    return "";
  std::ostringstream md;
  md << "\n## Calibration loop: the continuum chooses the shear cells\n\n"
     << "Each round reads where both continuum collapses flowed outside the calibrated box "
        "(their joint (I_c, I_v) histograms), adds the shear cells that cover most of that flow "
        "(`calibrate/target_runs`, docs/closed_loop.md), refits and runs both collapses again. "
     << "Stopped: " << stop << ".\n\n"
     << "| round | cells added | their wall time [s] | flow uncovered by a cell (before -> after) "
        "| outside the box: depth-averaged | mu-i-2d | runout [mm]: depth-averaged | mu-i-2d "
        "| repose [deg]: depth-averaged | mu-i-2d |\n|---|---|---|---|---|---|---|---|---|---|\n";
  const auto pct = [](double v) {
    if (!std::isfinite(v))
      return std::string("-");
    std::ostringstream o;
    o << std::fixed << std::setprecision(1) << 100 * v << " %";
    return o.str();
  };
  const auto fixed = [](double v, double scale, int digits) {
    if (!std::isfinite(v))
      return std::string("-");
    std::ostringstream o;
    o << std::fixed << std::setprecision(digits) << scale * v;
    return o.str();
  };
  for (const auto& it : rounds)
  {
    const auto get = [&](const char* model) {
      const auto f = it.flow.find(model);
      return f == it.flow.end() ? FlowState{} : f->second;
    };
    const FlowState da = get("depth-averaged"), mi = get("mu-i-2d");
    md << "| " << it.index << " | "
       << (it.index == 0 ? std::string("the sweep") : std::to_string(it.cells_added) +
                                                          (it.targets.empty() ? "" : " (" + it.targets + ")"))
       << " | " << (it.index == 0 ? std::string("-") : fixed(it.cells_wall_s, 1, 0)) << " | "
       << (std::isfinite(it.uncovered_before) ? pct(it.uncovered_before) + " -> " + pct(it.uncovered_after)
                                              : std::string("-"))
       << " | " << pct(da.outside) << " | " << pct(mi.outside) << " | " << fixed(da.runout, 1e3, 2)
       << " | " << fixed(mi.runout, 1e3, 2) << " | " << fixed(da.angle, 1, 2) << " | "
       << fixed(mi.angle, 1, 2) << " |\n";
  }
  return md.str();
}

/// How much of each continuum collapse's flow left the calibrated (I_c, I_v) box.
std::string range_section(const std::map<std::string, std::string>& dirs)
{
  std::ostringstream md;
  md << "\n## Continuum flows against the calibrated range\n\n"
     << "| collapse | flowing material outside the box | I_c 1-99 % | I_v 1-99 % | note |\n"
     << "|---|---|---|---|---|\n";
  bool any = false;
  for (const char* model : {"depth-averaged", "mu-i-2d"})
  {
    const auto d = dirs.find(model);
    if (d == dirs.end())
      continue;
    const Json s = read_json_file(d->second + "/summary.json");
    if (s.is_null() || !s["results"].contains("rheology_range"))
      continue;
    any = true;
    const Json& r = s["results"]["rheology_range"];
    const Json& pc = r.value("percentiles", Json());
    const auto pct = [&](const char* lo, const char* hi) {
      return pc.is_object() ? number_text(pc.value(lo, Json())) + " - " + number_text(pc.value(hi, Json()))
                            : std::string("-");
    };
    const Json f = r.value("fraction_outside", Json());
    md << "| " << model << " | " << (f.is_number() ? number_text(Json(100 * f.get<double>())) + " %" : "-")
       << " | " << pct("Ic_p01", "Ic_p99") << " | " << pct("Iv_p01", "Iv_p99") << " | "
       << r.value("note", "") << " |\n";
  }
  return any ? md.str() : "";
}

/// The agreement targets on the demo column, each judged with the calibration band of the
/// difference where compare.json has one: met, missed, or not resolved (judge_target).
std::string agreement_section(const std::string& compare_json)
{
  const Json c = read_json_file(compare_json);
  if (c.is_null() || !c.contains("runs"))
    return "";
  std::ostringstream md;
  md << "\n## Agreement targets\n\n| check | value | 68 % band | target | result |\n|---|---|---|---|---|\n";
  const auto num = [](const Json& j, const char* k) {
    return j.is_object() && j.contains(k) && j[k].is_number() ? j[k].get<double>() : std::nan("");
  };
  // key: the difference in the compare.json row; its band: the same key in the row's uncertainty.
  const auto row = [&](const std::string& what, const Json& run, const char* key, double limit,
                       const std::string& unit, bool relative) {
    const double value = num(run, key);
    const Json& u = run.contains("uncertainty") ? run["uncertainty"] : Json();
    const Json& b = u.is_object() && u.contains(key) ? u[key] : Json();
    const double low = num(b, "low"), high = num(b, "high");
    const double scale = relative ? 100 : 1;
    const std::string suffix = relative ? " %" : unit;
    std::ostringstream v, band, t;
    v << std::setprecision(3) << scale * value << suffix;
    if (std::isfinite(low) && std::isfinite(high))
      band << std::setprecision(3) << scale * low << " to " << scale * high << suffix << " ("
           << u.value("method", std::string()) << ")";
    else
      band << "not estimated";
    t << "within " << scale * limit << suffix;
    const Verdict verdict = judge_target(value, limit, low, high);
    md << "| " << what << " | " << v.str() << " | " << band.str() << " | " << t.str() << " | "
       << (verdict == Verdict::met ? "met" : "**" + std::string(verdict_name(verdict)) + "**") << " |\n";
  };
  bool have_dem = false;
  for (const auto& run : c["runs"])
    if (run.value("model", "") == "dem")
    {
      have_dem = true;
      if (run.contains("repose_angle_vs_experiment_deg"))
        row("DEM repose angle - experiment (24.1 deg)", run, "repose_angle_vs_experiment_deg", 2, " deg", false);
    }
  if (!have_dem)
    return md.str() + "\nNo DEM run: the continuum-vs-DEM targets cannot be checked.\n";
  for (const auto& run : c["runs"])
  {
    const std::string model = run.value("model", "");
    if (model == "mu-i-2d")
    {
      row("2-D mu(I) runout vs DEM", run, "runout_difference", 0.10, "", true);
      row("2-D mu(I) repose angle vs DEM", run, "repose_angle_difference_deg", 2, " deg", false);
    }
    if (model == "depth-averaged")
      row("depth-averaged runout vs DEM", run, "runout_difference", 0.20, "", true);
  }
  md << "\nThe band is the calibration uncertainty of the continuum run (the fitted law's parameters "
        "drawn from their covariance; docs/closed_loop.md, \"Calibration uncertainty\"), against the "
        "DEM's value: the DEM's own packing scatter is not in it. met: the whole band meets the "
        "target; missed: none of it does; not resolved: the band reaches across a limit. Without a "
        "band the value decides. A missed target is a finding, not a failure of the run: the model, "
        "the calibration range and the resolution that explain it are discussed in docs/ (collapse "
        "pages).\n";
  return md.str();
}
/// One `viscol demo`: its stages in order, their records, and the report.
class DemoRun
{
public:
  explicit DemoRun(RunContext& ctx)
      : ctx(ctx), size(ctx.prm.get("demo/size")), root(ctx.out.directory()),
        restart(ctx.prm.get_bool("checkpoint/restart"))
  {
  }

  void execute()
  {
    std::cout << "viscol demo (" << size << ") into " << root << "\n";
    calibrate_sweep();
    {
      Iteration first;
      continuum_round(first);
      rounds.push_back(first);
    }
    calibration_loop();
    for (const auto& [model, dir] : rounds.back().dirs)
      collapse_dirs.push_back(dir);
    if (run({"collapse-dem", "collapse", {"collapse/model=dem"}}))
      collapse_dirs.push_back(root + "/collapse-dem");
    fitted_law_runs();
    if (!collapse_dirs.empty())
    {
      std::string list;
      for (const auto& d : collapse_dirs)
        list += (list.empty() ? "" : ",") + d;
      if (run({"compare", "compare", {"compare/runs=" + list}}))
        compare_md = read_text(root + "/compare/compare.md");
    }
    ctx.out.write("report.md", report());
    write_summary(ctx.out, "demo", ctx.prm, results());
    std::cout << "report: " << ctx.out.path("report.md") << "\n";
  }

private:
  RunContext& ctx;
  const std::string size, root;
  const bool restart;
  Json stages = Json::array();
  std::vector<std::string> collapse_dirs;
  std::string rheology;       // the law the continuum collapses run on (empty: none fitted)
  std::string sweep_targets;  // later rounds list them with the cells added before
  std::string calibrate_dir;  // the folder of the latest calibration
  std::vector<Iteration> rounds;
  std::string stop = "one round (demo/iterations = 1)";
  std::vector<LawRun> law_runs;
  std::string compare_md;

  /// Runs one stage into its folder (kept, or continued from its checkpoint, when the demo
  /// continues: checkpoint/restart) and records it; true when it finished.
  bool run(const Stage& st)
  {
    auto sets = size_sets(size, st.id);
    sets.insert(sets.end(), st.sets.begin(), st.sets.end());
    const std::string dir = st.folder.empty() ? root + "/" + st.id : st.folder;
    std::cout << "[" << st.id << "] viscol " << st.command << " ..." << std::flush;
    if (restart && st.command != "compare")
    {
      const StageResume how = stage_resume(dir, st.command, sets);
      if (how.kept)
      {
        std::cout << " kept (finished in an earlier run)\n";
        ctx.out.log(st.id + ": kept from an earlier run");
        stages.push_back(Json{{"stage", st.id}, {"command", st.command}, {"status", "done"},
                              {"message", "kept: finished in an earlier run of this demo"},
                              {"wall_time", how.wall_time}, {"folder", dir}});
        return true;
      }
      if (how.from_checkpoint)
        sets.push_back("checkpoint/restart=true");
    }
    const auto r = run_stage(st.command, sets, dir, ctx.out.command_line());
    std::ostringstream seconds;  // formatted apart, so std::cout keeps its default format
    seconds << std::fixed << std::setprecision(1) << r.wall_time;
    std::cout << " " << r.status << " (" << seconds.str()
              << " s)" << (r.message.empty() ? "" : ": " + r.message) << "\n";
    ctx.out.log(st.id + ": " + r.status + " " + r.message);
    stages.push_back(Json{{"stage", st.id},
                          {"command", st.command},
                          {"status", r.status},
                          {"message", r.message},
                          {"wall_time", r.wall_time},
                          {"folder", dir}});
    return r.status == "done";
  }

  /// Round 0's calibration: the sweep into calibrate/ and its targets (the later rounds' list).
  void calibrate_sweep()
  {
    calibrate_dir = root + "/calibrate";
    if (run({"calibrate", "calibrate", {}}) && std::filesystem::exists(calibrate_dir + "/rheology.json"))
    {
      rheology = calibrate_dir + "/rheology.json";
      const Json cal = read_json_file(calibrate_dir + "/summary.json");
      if (cal.is_object() && cal.contains("parameters") && cal["parameters"].contains("sweep"))
        sweep_targets = cal["parameters"]["sweep"].value("targets", "");
    }
  }

  /// Both continuum collapses on the current law: into <root>/collapse-<model> in round 0, into
  /// rounds/<k>/collapse-<model> in round k.
  void continuum_round(Iteration& it)
  {
    namespace fs = std::filesystem;
    for (const std::string model : {"depth-averaged", "mu-i-2d"})
    {
      Stage st{"collapse-" + model, "collapse", {"collapse/model=" + model}};
      if (it.index > 0)
      {
        st.id += "-round" + std::to_string(it.index);
        st.folder = root + "/rounds/" + std::to_string(it.index) + "/collapse-" + model;
        fs::create_directories(root + "/rounds/" + std::to_string(it.index));
        // the size's sets of the collapse (run() adds those of st.id, and a round's has none)
        const auto sizes = size_sets(size, "collapse-" + model);
        st.sets.insert(st.sets.begin(), sizes.begin(), sizes.end());
      }
      if (!rheology.empty())
        st.sets.push_back("collapse/rheology=" + rheology);
      const std::string dir = st.folder.empty() ? root + "/" + st.id : st.folder;
      if (run(st))
      {
        it.dirs[model] = dir;
        it.flow[model] = flow_state(dir);
      }
    }
    it.rheology = rheology;
  }

  /// Why the loop stops before round k (empty: it goes on): nothing to target, both collapses
  /// inside the box (and, from round 2, runout and angle settled within demo/convergence).
  std::string stop_before(int k) const
  {
    const double tolerance = ctx.prm.get_double("demo/convergence");
    const Iteration& last = rounds.back();
    bool inside = true, settled = k > 1, readable = !rheology.empty();
    for (const char* model : {"depth-averaged", "mu-i-2d"})
    {
      const auto f = last.flow.find(model);
      if (f == last.flow.end() || !f->second.read)
      {
        readable = false;
        continue;
      }
      inside = inside && f->second.outside <= f->second.allowed;
      if (k > 1)
      {
        const FlowState& before = rounds[rounds.size() - 2].flow.at(model);
        const auto changed = [&](double a, double b) { return std::abs(a - b) > tolerance * std::abs(b); };
        settled = settled && !changed(f->second.runout, before.runout) &&
                  !changed(f->second.angle, before.angle);
      }
    }
    if (!readable || sweep_targets.empty())
      return "a continuum collapse or the calibration did not finish, so no flow to target";
    if (inside && (settled || k == 1))
      return k == 1 ? "both collapses flow inside the calibrated box after the sweep"
                    : "both collapses inside the box and runout, angle settled";
    return "";
  }

  /// Copies the finished points of one calibration folder into another (the sweep keeps them).
  static void carry_points(const std::string& from, const std::string& to)
  {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::is_directory(from + "/points"))
      return;
    for (const auto& e : fs::directory_iterator(from + "/points", ec))
    {
      const fs::path result = e.path() / "result.json";
      const fs::path target = fs::path(to) / "points" / e.path().filename() / "result.json";
      if (fs::exists(result) && !fs::exists(target))
      {
        fs::create_directories(target.parent_path());
        fs::copy_file(result, target, ec);
      }
    }
  }

  /// What a round's calibration added: its targets, their count, the flow they cover, the
  /// summed wall time of the cells it ran.
  static void read_round(const std::string& round_dir, Iteration& it)
  {
    const Json cal = read_json_file(round_dir + "/summary.json");
    if (cal.is_object() && cal["results"].contains("targets_from_runs"))
    {
      const Json& t = cal["results"]["targets_from_runs"];
      it.targets = t.value("chosen", "");
      it.cells_added = t.contains("targets") ? static_cast<int>(t["targets"].size()) : 0;
      const auto frac = [&](const char* key) {
        return t.contains(key) && t[key].is_number() ? t[key].get<double>() : NAN;
      };
      it.uncovered_before = frac("fraction_uncovered_before");
      it.uncovered_after = frac("fraction_uncovered_after");
    }
    if (cal.is_object() && cal["results"].contains("sweep"))
      for (const auto& p : cal["results"]["sweep"]["points"])
        if (p.value("status", "") == "run" && p.contains("wall_time_s") && p["wall_time_s"].is_number())
          it.cells_wall_s += p["wall_time_s"].get<double>();
  }

  /// Rounds 1..: each calibrates into calibrate-round<k>/, starting from the finished points of
  /// the round before, with the cells the target rule chooses from the last collapses' flow, and
  /// runs both collapses again; until stop_before, the cell budget or the rounds end it.
  void calibration_loop()
  {
    // quick: one extra round of at most two cells (a smoke run of the loop)
    const bool quick = size == "quick";
    const int max_rounds = std::min(static_cast<int>(ctx.prm.get_integer("demo/iterations")), quick ? 2 : 10);
    const long cell_budget = std::min(ctx.prm.get_integer("demo/cell_budget"), quick ? 2L : 100L);
    const long per_round = std::min(ctx.prm.get_integer("demo/cells_per_round"), quick ? 2L : 100L);
    long cells_left = cell_budget;
    for (int k = 1; k < max_rounds; ++k)
    {
      const std::string why = stop_before(k);
      if (!why.empty())
      {
        stop = why;
        break;
      }
      if (cells_left <= 0)
      {
        stop = "cell budget spent (demo/cell_budget = " + std::to_string(cell_budget) + ")";
        break;
      }
      const Iteration& last = rounds.back();
      Iteration it;
      it.index = k;
      const long budget = std::min(cells_left, per_round);
      std::vector<std::string> sets{"calibrate/target_runs=" + last.dirs.at("depth-averaged") + "," +
                                        last.dirs.at("mu-i-2d"),
                                    "calibrate/target_budget=" + std::to_string(budget),
                                    "sweep/targets=" + sweep_targets};
      const auto loop_sets = size_sets(size, "calibrate-round");
      sets.insert(sets.end(), loop_sets.begin(), loop_sets.end());
      const auto calibrate_sets = size_sets(size, "calibrate");
      sets.insert(sets.begin(), calibrate_sets.begin(), calibrate_sets.end());
      const std::string round_dir = root + "/calibrate-round" + std::to_string(k);
      carry_points(calibrate_dir, round_dir);
      if (!run({"calibrate-round" + std::to_string(k), "calibrate", sets}) ||
          !std::filesystem::exists(round_dir + "/rheology.json"))
      {
        stop = "the calibration of round " + std::to_string(k) + " did not finish";
        break;
      }
      calibrate_dir = round_dir;
      read_round(round_dir, it);
      cells_left -= it.cells_added;
      if (!it.targets.empty())
        sweep_targets += ", " + it.targets;
      if (it.cells_added == 0)
      {
        stop = "the target rule found no flow worth a new cell";
        break;
      }
      rheology = round_dir + "/rheology.json";
      continuum_round(it);
      rounds.push_back(it);
      if (k + 1 == max_rounds)
        stop = "rounds spent (demo/iterations = " + std::to_string(max_rounds) + ")";
    }
  }

  /// The same depth-averaged collapse with every other fitted friction law (cheap: 0.1-0.3 s each).
  void fitted_law_runs()
  {
    if (rheology.empty())
      return;
    if (std::find(collapse_dirs.begin(), collapse_dirs.end(), root + "/collapse-depth-averaged") !=
        collapse_dirs.end())
      law_runs.push_back({"chosen", root + "/collapse-depth-averaged", ""});
    const auto laws = fitted_friction_laws(rheology);
    std::cout << "[laws] depth-averaged collapse with " << laws.size() << " fitted laws ..." << std::flush;
    for (const std::string& law : laws)
    {
      auto sets = size_sets(size, "collapse-depth-averaged");
      sets.insert(sets.end(), {"collapse/model=depth-averaged", "collapse/rheology=" + rheology,
                               "collapse/rheology_law=" + law, "depth_averaged/vtu=false",
                               "collapse/ensemble_size=0"});  // the chosen law's run has the band
      const std::string dir = root + "/laws/" + law;
      std::filesystem::create_directories(root + "/laws");
      const StageResult r = run_stage("collapse", sets, dir, ctx.out.command_line());
      law_runs.push_back({law, dir, r.status == "done" ? "" : r.message});
    }
    std::cout << " done\n";
  }

  /// report.md: what ran, what did not, the comparison and its plots.
  std::string report() const
  {
    std::ostringstream md;
    md << "# viscol demo report\n\nviscol " << git_revision() << ", " << utc_timestamp()
       << ", size `" << size << "`.\n\n## Stages\n\n| stage | status | wall time [s] | note |\n"
       << "|---|---|---|---|\n";
    for (const auto& s : stages)
      md << "| " << s["stage"].get<std::string>() << " | " << s["status"].get<std::string>()
         << " | " << std::fixed << std::setprecision(1) << s["wall_time"].get<double>() << " | "
         << s["message"].get<std::string>() << " |\n";
    md << "\nSizes (`" << size << "`): " << size_note(size) << "\n";
    md << calibration_section(calibrate_dir, rheology);
    md << "\nRheology used by the continuum collapses: "
       << (rheology.empty() ? "the paper's Eq. 3.1a/3.2 fit (the calibration did not finish)"
                            : "`" + rheology + "`")
       << ".\n";
    md << iteration_section(rounds, stop);
    md << range_section(rounds.back().dirs);
    if (!compare_md.empty())
    {
      md << "\n## Collapse comparison\n\n" << compare_md.substr(compare_md.find('|'));
      for (const char* png : {"deposit_profiles.png", "front.png", "cost_vs_error.png"})
        if (std::filesystem::exists(root + "/compare/" + png))
          md << "\n![" << png << "](compare/" << png << ")\n";
      md << agreement_section(root + "/compare/compare.json");
    }
    else
      md << "\nNo collapse finished, so there is nothing to compare yet.\n";
    md << law_section(root, law_runs);
    return md.str();
  }

  /// summary.json's results: the stages, the law, and the loop's rounds.
  Json results() const
  {
    Json results;
    results["size"] = size;
    results["stages"] = stages;
    results["rheology"] = rheology;
    Json loop = Json::array();
    for (const auto& it : rounds)
    {
      Json row{{"round", it.index}, {"targets_added", it.targets}, {"cells_added", it.cells_added},
               {"cells_wall_time_s", it.cells_wall_s}, {"rheology", it.rheology}};
      if (std::isfinite(it.uncovered_before))
        row["flow_uncovered_before"] = it.uncovered_before, row["flow_uncovered_after"] = it.uncovered_after;
      for (const auto& [model, f] : it.flow)
        row["collapses"][model] = Json{{"folder", it.dirs.at(model)},
                                       {"fraction_outside", f.outside},
                                       {"allowed_fraction", f.allowed},
                                       {"runout_m", f.runout},
                                       {"repose_angle_deg", f.angle}};
      loop.push_back(row);
    }
    results["calibration_loop"] = Json{{"rounds", loop}, {"stopped", stop}};
    return results;
  }
};
}  // namespace

Command demo_command()
{
  Command c;
  c.name = "demo";
  c.summary = "The whole chain on the embedded default: calibrate -> collapses -> compare";
  c.description = "Writes report.md in the output folder; --quick for the reduced-size chain.";
  c.declare = [](Parameters& prm) {
    prm.declare("demo/size", "default", Pattern::choice({"quick", "default", "full"}), "",
                "quick: reduced sizes (a smoke run, ~15-30 s on 2 cores); default: ~10 min on 2 "
                "cores; full: converged sizes");
    prm.declare("demo/iterations", "3", Pattern::integer(1, 10), "-",
                "Calibration rounds: after the first, each round adds shear cells where both "
                "continuum collapses flowed outside the calibrated box, refits and reruns them "
                "(1: no loop; demo/size = quick runs at most 2 rounds and 2 cells)");
    prm.declare("demo/cell_budget", "6", Pattern::integer(0, 100), "-",
                "The most shear cells the calibration loop adds over all its rounds");
    prm.declare("demo/cells_per_round", "3", Pattern::integer(1, 100), "-",
                "The most shear cells one round of the calibration loop adds");
    prm.declare("demo/convergence", "0.01", Pattern::real(0, 1), "-",
                "The loop stops when both continuum collapses have at most "
                "collapse/out_of_range_fraction of their flow outside the box and their runout "
                "and repose angle changed by less than this fraction since the previous round");
    prm.declare("checkpoint/restart", "false", Pattern::boolean(), "",
                "continue an interrupted demo in the same output folder: stages that finished "
                "with the same settings are kept, the interrupted one continues from its "
                "checkpoint (the sweep's finished points are kept in any case)");
  };
  c.shortcuts = {{"--quick", "demo/size", "quick", "reduced-size chain"},
                 {"--full", "demo/size", "full", "converged sizes"}};
  c.run = [](RunContext& ctx) { DemoRun(ctx).execute(); };
  return c;
}
}  // namespace viscol::app
