#include "apps/command.h"

namespace viscol::app
{
Command bench_command()
{
  Command c;
  c.name = "bench";
  c.summary = "Benchmarks: particle-steps per second, error against cost";
  c.description = "viscol bench --set bench/target=dem runs the DEM reference scene.";
  c.declare = [](Parameters& prm) {
    prm.declare("bench/target", "dem", Pattern::choice({"dem"}), "", "Which benchmark to run");
  };
  c.run = [](RunContext&) { not_built_yet("the DEM benchmark", "issue #3"); };
  c.shortcuts = {{"--target", "bench/target", "", "benchmark to run"}};
  return c;
}
}  // namespace viscol::app
