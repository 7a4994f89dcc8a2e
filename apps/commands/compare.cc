#include "apps/command.h"

namespace viscol::app
{
Command compare_command()
{
  Command c;
  c.name = "compare";
  c.summary = "Compare collapse runs (DEM and continuum) side by side";
  c.description = "Reads summary.json of collapse runs and reports runout, height, repose angle.";
  c.declare = [](Parameters& prm) {
    prm.declare("compare/runs", "", Pattern::text(), "",
                "Comma-separated list of collapse output folders to compare");
    prm.declare("compare/reference", "dem", Pattern::text(), "",
                "Reference run: a folder from compare/runs, or a model name (dem)");
  };
  c.run = [](RunContext&) { not_built_yet("the comparison", "issue #9"); };
  return c;
}
}  // namespace viscol::app
