#pragma once
// viscol bench --target depth-averaged: cell-steps per second of the depth-averaged kernel on the
// default collapse, its errors against exact and extrapolated references, and (bench/da_study) the
// convergence study of docs/depth_averaged.md.
#include "apps/command.h"

namespace viscol::app
{
/// Keys bench/da_* (cells, study, levels).
void declare_depth_averaged_bench(Parameters& prm);
/// Writes depth_averaged_bench.json (and study.json, study.md) and summary.json.
void run_depth_averaged_bench(RunContext& ctx);
}  // namespace viscol::app
