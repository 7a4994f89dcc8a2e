#include "apps/command.h"
#include "coupling/common/summary.h"

#include <iostream>

namespace viscol::app
{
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
  c.run = [](RunContext& ctx) {
    // The stages of the chain and whether this build has them (filled in as issues land).
    const std::vector<std::pair<std::string, std::string>> stages = {
        {"calibrate", "issue #5"},        {"collapse depth-averaged", "issue #6"},
        {"collapse mu-i-2d", "issue #7"}, {"collapse dem", "issue #8"},
        {"compare", "issue #9"}};
    Json results;
    results["size"] = ctx.prm.get("demo/size");
    Json st = Json::array();
    std::cout << "viscol demo (" << ctx.prm.get("demo/size") << ") into " << ctx.out.directory()
              << "\n";
    for (const auto& [name, issue] : stages)
    {
      std::cout << "  " << name << ": not built yet (" << issue << ")\n";
      ctx.out.log(name + ": not built yet (" + issue + ")");
      st.push_back(Json{{"stage", name}, {"status", "not built yet"}, {"issue", issue}});
    }
    results["stages"] = st;
    write_summary(ctx.out, "demo", ctx.prm, results);
    std::cout << "summary: " << ctx.out.path("summary.json") << "\n";
  };
  c.shortcuts = {{"--quick", "demo/size", "quick", "reduced-size chain"},
                 {"--full", "demo/size", "full", "converged sizes"}};
  return c;
}
}  // namespace viscol::app
