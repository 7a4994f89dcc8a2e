#pragma once
// The calibration point table in HDF5: group /points with one 1-D float64 dataset per column
// of to_columns() (value and "_se" columns), each with a "unit" attribute; the file's root
// carries "revision", "created" and "source" string attributes. Written atomically (temporary
// name, then rename). The CSV beside it (to_csv) holds the same numbers.

#include "coupling/calibration/points.h"

#include <string>
#include <vector>

namespace viscol::calibration
{
void write_points_hdf5(const std::string& path, const std::vector<CalibrationPoint>& points,
                       const std::string& source);
/// Reads back a file written by write_points_hdf5 (columns by name; absent columns missing).
/// Throws std::runtime_error when the file or its /points group cannot be read.
std::vector<CalibrationPoint> read_points_hdf5(const std::string& path);
}  // namespace viscol::calibration
