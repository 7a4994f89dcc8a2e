#pragma once
// From a calibration report to the record the continuum solvers read (rheology.json).

#include "coupling/calibration/points.h"
#include "coupling/rheology/rheology_json.h"

namespace viscol::calibration
{
/// The chosen law of `report` (Eq. 3.1a or 3.1b with Eq. 3.2) with its standard errors and
/// validity range, plus every other fitted law's summary under "other_laws". Throws
/// std::runtime_error when the chosen law could not be fitted.
nlohmann::ordered_json rheology_json_from_report(const FitReport& report, const std::string& source);
}  // namespace viscol::calibration
