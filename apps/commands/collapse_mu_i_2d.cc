#include "apps/commands/collapse_models.h"

namespace viscol::app
{
void declare_collapse_mu_i_2d(Parameters&) {}
void run_collapse_mu_i_2d(RunContext&) { not_built_yet("the mu_i_2d collapse", "issue #7"); }
}  // namespace viscol::app
