#pragma once
// The sweep of shear cells behind viscol calibrate: a list of (I_c, I_v) targets run one shear
// cell each (threads on one machine), finished points kept so an interrupted sweep resumes.

#include "apps/command.h"
#include "coupling/calibration/points.h"

namespace viscol::app
{
void declare_calibration_sweep(Parameters& prm);
std::vector<calibration::CalibrationPoint> run_calibration_sweep(RunContext& ctx);
}  // namespace viscol::app
