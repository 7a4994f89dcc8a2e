// viscol demo: the whole chain on the embedded default, each stage a subcommand run into its own
// folder: calibrate -> rheology.json -> collapses (depth-averaged, mu-i-2d, dem) -> compare,
// then report.md. A stage that is not built yet, or fails, is reported and the chain goes on.

#include "apps/command.h"
#include "coupling/common/summary.h"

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
};

// Sizes of each stage for demo/size (quick | default | full). The accuracy each buys is in the
// solvers' docs pages and in the report.
std::vector<std::string> size_sets(const std::string& size, const std::string& stage)
{
  static const std::map<std::string, std::map<std::string, std::vector<std::string>>> table = {
      // quick: a 6 mm column (about 250 grains in the DEM, soft, stopped early) so that the chain
      // runs in seconds; a smoke run of every stage, not a measurement (docs/dem_collapse.md).
      // default: a 12 mm column, DEM capped at 0.5 s. full: the 40 mm column of `column`.
      // Every collapse stage of one size uses the same column, so compare compares like with like.
      {"quick",
       {{"collapse-mu-i-2d",
         {"column/length=0.006", "column/height=0.006", "column/channel_length=0.03",
          "mu_i_2d/cells_per_height=6", "mu_i_2d/adaptive_levels=0", "mu_i_2d/end_time=0.2",
          "mu_i_2d/vtu_interval=0"}},
        {"collapse-depth-averaged",
         {"column/length=0.006", "column/height=0.006", "column/channel_length=0.03",
          "depth_averaged/vtu=false"}},
        {"collapse-dem",
         {"column/length=0.006", "column/height=0.006", "column/channel_length=0.03",
          "dem_collapse/youngs_modulus=5e5", "dem_collapse/min_time=0.5",
          "dem_collapse/max_time=0.03", "dem_collapse/max_deposition_time=0.3",
          "dem_collapse/vtk_every=0"}}}},
      {"default",
       {{"collapse-mu-i-2d",
         {"column/length=0.012", "column/height=0.012", "column/channel_length=0.05",
          "mu_i_2d/cells_per_height=8", "mu_i_2d/adaptive_levels=1", "mu_i_2d/end_time=0.5"}},
        {"collapse-depth-averaged",
         {"column/length=0.012", "column/height=0.012", "column/channel_length=0.05"}},
        {"collapse-dem",
         {"column/length=0.012", "column/height=0.012", "column/channel_length=0.05",
          "dem_collapse/youngs_modulus=2e6", "dem_collapse/max_time=0.5"}}}},
      {"full",
       {{"collapse-mu-i-2d",
         {"mu_i_2d/cells_per_height=16", "mu_i_2d/adaptive_levels=2", "mu_i_2d/end_time=1.5"}},
        {"collapse-depth-averaged", {"depth_averaged/n_cells=800"}}}},
  };
  const auto& by_stage = table.at(size);
  const auto it = by_stage.find(stage);
  return it == by_stage.end() ? std::vector<std::string>{} : it->second;
}

std::string read_text(const std::string& path)
{
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

Command demo_command()
{
  Command c;
  c.name = "demo";
  c.summary = "The whole chain on the embedded default: calibrate -> collapses -> compare";
  c.description = "Writes report.md in the output folder; --quick for the reduced-size chain.";
  c.declare = [](Parameters& prm) {
    prm.declare("demo/size", "default", Pattern::choice({"quick", "default", "full"}), "",
                "quick: reduced sizes (~2 min); default: ~10 min on 2 cores; full: converged sizes");
  };
  c.shortcuts = {{"--quick", "demo/size", "quick", "reduced-size chain"},
                 {"--full", "demo/size", "full", "converged sizes"}};
  c.run = [](RunContext& ctx) {
    const std::string size = ctx.prm.get("demo/size");
    const std::string root = ctx.out.directory();
    std::cout << "viscol demo (" << size << ") into " << root << "\n";
    Json stages = Json::array();
    std::vector<std::string> collapse_dirs;
    std::string rheology;

    const auto run = [&](const Stage& st) {
      auto sets = size_sets(size, st.id);
      sets.insert(sets.end(), st.sets.begin(), st.sets.end());
      const std::string dir = root + "/" + st.id;
      std::cout << "[" << st.id << "] viscol " << st.command << " ..." << std::flush;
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
    };

    if (run({"calibrate", "calibrate", {}}) && std::filesystem::exists(root + "/calibrate/rheology.json"))
      rheology = root + "/calibrate/rheology.json";
    for (const std::string model : {"depth-averaged", "mu-i-2d", "dem"})
    {
      Stage st{"collapse-" + model, "collapse", {"collapse/model=" + model}};
      if (!rheology.empty() && model != "dem")
        st.sets.push_back("collapse/rheology=" + rheology);
      if (run(st))
        collapse_dirs.push_back(root + "/" + st.id);
    }
    std::string compare_md;
    if (!collapse_dirs.empty())
    {
      std::string list;
      for (const auto& d : collapse_dirs)
        list += (list.empty() ? "" : ",") + d;
      if (run({"compare", "compare", {"compare/runs=" + list}}))
        compare_md = read_text(root + "/compare/compare.md");
    }

    // report.md: what ran, what did not, the comparison and its plots.
    std::ostringstream md;
    md << "# viscol demo report\n\nviscol " << git_revision() << ", " << utc_timestamp()
       << ", size `" << size << "`.\n\n## Stages\n\n| stage | status | wall time [s] | note |\n"
       << "|---|---|---|---|\n";
    for (const auto& s : stages)
      md << "| " << s["stage"].get<std::string>() << " | " << s["status"].get<std::string>()
         << " | " << std::fixed << std::setprecision(1) << s["wall_time"].get<double>() << " | "
         << s["message"].get<std::string>() << " |\n";
    md << "\nRheology used by the continuum collapses: "
       << (rheology.empty() ? "the paper's Eq. 3.1a/3.2 fit (no calibration in this run)"
                            : "`" + rheology + "`")
       << ".\n";
    if (!compare_md.empty())
    {
      md << "\n## Collapse comparison\n\n" << compare_md.substr(compare_md.find('|'));
      for (const char* png : {"deposit_profiles.png", "front.png", "cost_vs_error.png"})
        if (std::filesystem::exists(root + "/compare/" + png))
          md << "\n![" << png << "](compare/" << png << ")\n";
    }
    else
      md << "\nNo collapse finished, so there is nothing to compare yet.\n";
    ctx.out.write("report.md", md.str());

    Json results;
    results["size"] = size;
    results["stages"] = stages;
    results["rheology"] = rheology;
    write_summary(ctx.out, "demo", ctx.prm, results);
    std::cout << "report: " << ctx.out.path("report.md") << "\n";
  };
  return c;
}
}  // namespace viscol::app
