#include "apps/command.h"
#include "coupling/common/material.h"

namespace viscol::app
{
Command calibrate_command()
{
  Command c;
  c.name = "calibrate";
  c.summary = "Sweep of shear cells and fitted rheology laws -> rheology.json";
  c.description = "Runs a sweep of (I_c, I_v) points and fits the laws of the paper's Table 1 and "
                  "Eqs. 3.1-3.5.";
  c.declare = [](Parameters& prm) { Material::declare(prm); };
  c.run = [](RunContext&) { not_built_yet("the calibration sweep", "issue #5"); };
  return c;
}
}  // namespace viscol::app
