#pragma once
// viscol bench --target stability: the stability map (docs/stability.md). The
// largest stable step of the DEM (head-on collision, agitated packing) over a grid of material
// and lubrication settings, of the depth-averaged solver (CFL number, default collapse and a dam
// break) and of the 2-D mu(I) solver (factor on its step rule, small short collapse).

#include "apps/command.h"

namespace viscol::app
{
/// Section `stability` (grid lists, packing size, bisection resolution).
void declare_stability_bench(Parameters& prm);
/// Writes stability_map.json, stability_map.md and summary.json into the output folder.
void run_stability_bench(RunContext& ctx);
}  // namespace viscol::app
