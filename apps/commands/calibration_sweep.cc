#include "apps/commands/calibration_sweep.h"

namespace viscol::app
{
void declare_calibration_sweep(Parameters& prm)
{
  prm.declare("sweep/targets", "0.01:0, 0.05:0, 0.2:0, 0.01:1e-3, 0.05:1e-2, 0.01:1e-2",
              Pattern::text(), "-",
              "Comma-separated I_c:I_v targets; each runs one shear cell at sweep/sigma");
  prm.declare("sweep/sigma", "100", Pattern::real(1, 1e6), "Pa", "Normal stress of every point");
}

std::vector<calibration::CalibrationPoint> run_calibration_sweep(RunContext&)
{
  not_built_yet("the shear-cell sweep (use calibrate/points_file to fit measured points)", "issue #4/#5");
}
}  // namespace viscol::app
