#pragma once
// One file per collapse model: collapse_<model>.cc declares the model's own parameter sections
// and runs it. The shared sections (collapse, material, column, metrics) are declared in
// collapse.cc.

#include "apps/command.h"

#include <string>
#include <vector>

namespace viscol::app
{
/// Left out of every collapse checkpoint's parameter fingerprint: the checkpoint section itself
/// and output-only keys (dem_collapse/plots, collapse/flow_histogram_plot, declared for every
/// model; collapse/ensemble_*, whose ensemble runs after the checkpointed run), which a restart
/// may change and which older checkpoints lack.
inline const std::vector<std::string> collapse_fingerprint_excluded = {
    "checkpoint/", "dem_collapse/plots", "collapse/flow_histogram_plot", "collapse/ensemble_"};
void declare_collapse_depth_averaged(Parameters& prm);
void run_collapse_depth_averaged(RunContext& ctx);
void declare_collapse_mu_i_2d(Parameters& prm);
void run_collapse_mu_i_2d(RunContext& ctx);
void declare_collapse_dem(Parameters& prm);
/// flow_histogram.png of a finished continuum run (collapse/flow_histogram_plot): a log line
/// says what was written or why not; never fails the run.
void write_flow_histogram_plot(RunContext& ctx);
void run_collapse_dem(RunContext& ctx);
}  // namespace viscol::app
