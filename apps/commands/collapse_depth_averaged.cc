#include "apps/commands/collapse_models.h"

namespace viscol::app
{
void declare_collapse_depth_averaged(Parameters&) {}
void run_collapse_depth_averaged(RunContext&) { not_built_yet("the depth_averaged collapse", "issue #6"); }
}  // namespace viscol::app
