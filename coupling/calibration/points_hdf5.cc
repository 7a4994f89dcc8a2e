#include "coupling/calibration/points_hdf5.h"

#include "coupling/common/hdf5_table.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

namespace viscol::calibration
{
void write_points_hdf5(const std::string& path, const std::vector<CalibrationPoint>& points,
                       const std::string& source)
{
  std::vector<TableColumn> columns;
  for (PointColumn& c : to_columns(points))
    columns.push_back({c.name, c.unit, std::move(c.values)});
  write_hdf5_table(path, "points", columns, {{"source", source}});
}

std::vector<CalibrationPoint> read_points_hdf5(const std::string& path)
{
  std::map<std::string, std::vector<double>> by_name;
  for (TableColumn& c : read_hdf5_table(path, "points"))
    by_name[c.name] = std::move(c.values);
  // Rebuild the table through the CSV reader, which already maps names to fields.
  std::vector<PointColumn> columns = to_columns({});
  std::size_t rows = 0;
  bool have_any = false;
  for (PointColumn& c : columns)
  {
    const auto it = by_name.find(c.name);
    if (it == by_name.end())
      continue;
    c.values = it->second;
    rows = std::max(rows, c.values.size());
    have_any = true;
  }
  if (!have_any)
    throw std::runtime_error("HDF5 points table: no /points columns in " + path);
  std::string csv;
  for (const PointColumn& c : columns)
    csv += c.name + "[" + c.unit + "],";
  csv.back() = '\n';
  for (std::size_t r = 0; r < rows; ++r)
  {
    std::string line;
    for (const PointColumn& c : columns)
    {
      char buf[32] = "nan";
      if (r < c.values.size() && std::isfinite(c.values[r]))
        std::snprintf(buf, sizeof buf, "%.17g", c.values[r]);
      line += std::string(buf) + ",";
    }
    line.back() = '\n';
    csv += line;
  }
  return from_csv(csv, path);
}
}  // namespace viscol::calibration
