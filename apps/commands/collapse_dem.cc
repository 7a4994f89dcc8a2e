#include "apps/commands/collapse_models.h"

namespace viscol::app
{
void declare_collapse_dem(Parameters&) {}
void run_collapse_dem(RunContext&) { not_built_yet("the dem collapse", "issue #8"); }
}  // namespace viscol::app
