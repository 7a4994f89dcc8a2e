#include "apps/command.h"

namespace viscol::app
{
std::vector<Command> all_commands()
{
  return {shear_cell_command(), calibrate_command(), collapse_command(),
          compare_command(),    demo_command(),      bench_command()};
}
}  // namespace viscol::app
