#pragma once
// A column table in HDF5: one group holding one 1-D float64 dataset per column, each with a
// "unit" string attribute; the file's root carries string attributes (always "revision" and
// "created", plus those the caller passes, e.g. "source" or "parameters" as JSON). Written
// atomically (temporary name, then rename): a reader never sees a half-written file. Used for
// the calibration point table (points.h5) and the shear cell's time series (time_series.h5).
// The header is HDF5-free; the OpenMPI HDF5 build is linked privately by viscol_coupling.

#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace viscol
{
/// The OpenMPI build of HDF5 that deal.II links is not thread-safe: every HDF5 call of the
/// process holds this lock (the calibration sweep runs its points in threads, each writing and
/// reading checkpoints and time series; two threads opening files at once crashed in H5Fopen).
/// Recursive, so a locked function may call another.
std::recursive_mutex& hdf5_mutex();

struct TableColumn
{
  std::string name;
  std::string unit;
  std::vector<double> values;
};

/// Throws std::runtime_error (naming the path) when the file cannot be written; no file is left.
void write_hdf5_table(const std::string& path, const std::string& group,
                      const std::vector<TableColumn>& columns,
                      const std::map<std::string, std::string>& attributes = {});

/// Every 1-D dataset of `group` in `path`, as columns with their units, in the order they were
/// written (name order for files that did not track it).
/// Throws std::runtime_error when the file or the group cannot be read.
std::vector<TableColumn> read_hdf5_table(const std::string& path, const std::string& group);
}  // namespace viscol
