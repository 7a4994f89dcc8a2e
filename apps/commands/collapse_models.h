#pragma once
// One file per collapse model: collapse_<model>.cc declares the model's own parameter sections
// and runs it. The shared sections (collapse, material, column, metrics) are declared in
// collapse.cc.

#include "apps/command.h"

namespace viscol::app
{
void declare_collapse_depth_averaged(Parameters& prm);
void run_collapse_depth_averaged(RunContext& ctx);
void declare_collapse_mu_i_2d(Parameters& prm);
void run_collapse_mu_i_2d(RunContext& ctx);
void declare_collapse_dem(Parameters& prm);
void run_collapse_dem(RunContext& ctx);
}  // namespace viscol::app
