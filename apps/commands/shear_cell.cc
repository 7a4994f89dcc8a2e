#include "apps/command.h"
#include "coupling/common/material.h"

namespace viscol::app
{
Command shear_cell_command()
{
  Command c;
  c.name = "shear-cell";
  c.summary = "Stress-controlled DEM shear cell: mu_eff, phi_s, I_c, I_v in steady state";
  c.description = "Runs the paper's plane shear cell (section 2.3) to a detected steady state.";
  c.declare = [](Parameters& prm) { Material::declare(prm); };
  c.run = [](RunContext&) { not_built_yet("the DEM shear cell", "issue #4"); };
  return c;
}
}  // namespace viscol::app
