#include "coupling/calibration/points_hdf5.h"

#include "coupling/common/output.h"

#include <hdf5.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <unistd.h>

namespace viscol::calibration
{
namespace
{
void string_attribute(hid_t object, const char* name, const std::string& value)
{
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size() + 1);
  const hid_t attr = H5Acreate2(object, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t e = attr < 0 ? -1 : H5Awrite(attr, type, value.c_str());
  if (attr >= 0)
    H5Aclose(attr);
  H5Tclose(type);
  H5Sclose(space);
  if (e < 0)
    throw std::runtime_error(std::string("HDF5 points table: cannot write attribute ") + name);
}
}  // namespace

void write_points_hdf5(const std::string& path, const std::vector<CalibrationPoint>& points,
                       const std::string& source)
{
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  const hid_t file = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0)
    throw std::runtime_error("HDF5 points table: cannot create " + tmp);
  bool ok = true;
  try
  {
    string_attribute(file, "revision", git_revision());
    string_attribute(file, "created", utc_timestamp());
    string_attribute(file, "source", source);
    const hid_t group = H5Gcreate2(file, "points", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (group < 0)
      throw std::runtime_error("HDF5 points table: cannot create /points");
    for (const PointColumn& c : to_columns(points))
    {
      const hsize_t n = c.values.size();
      const hid_t space = H5Screate_simple(1, &n, nullptr);
      const hid_t set = H5Dcreate2(group, c.name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT,
                                   H5P_DEFAULT, H5P_DEFAULT);
      ok = ok && set >= 0;
      if (set >= 0)
      {
        if (n > 0)
          ok = ok && H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, c.values.data()) >= 0;
        string_attribute(set, "unit", c.unit);
        H5Dclose(set);
      }
      H5Sclose(space);
    }
    H5Gclose(group);
  }
  catch (...)
  {
    H5Fclose(file);
    std::remove(tmp.c_str());
    throw;
  }
  ok = H5Fclose(file) >= 0 && ok;
  if (!ok || std::rename(tmp.c_str(), path.c_str()) != 0)
  {
    std::remove(tmp.c_str());
    throw std::runtime_error("HDF5 points table: cannot write " + path);
  }
}

std::vector<CalibrationPoint> read_points_hdf5(const std::string& path)
{
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported by the exception below
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0)
    throw std::runtime_error("HDF5 points table: cannot open " + path);
  // Rebuild the table through the CSV reader, which already maps names to fields.
  std::vector<PointColumn> columns = to_columns({});
  std::size_t rows = 0;
  bool have_any = false;
  for (PointColumn& c : columns)
  {
    if (H5Lexists(file, ("points/" + c.name).c_str(), H5P_DEFAULT) <= 0)
      continue;
    const hid_t set = H5Dopen2(file, ("points/" + c.name).c_str(), H5P_DEFAULT);
    const hid_t space = H5Dget_space(set);
    hsize_t n = 0;
    H5Sget_simple_extent_dims(space, &n, nullptr);
    c.values.resize(n);
    if (n > 0)
      H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, c.values.data());
    H5Sclose(space);
    H5Dclose(set);
    rows = std::max<std::size_t>(rows, n);
    have_any = true;
  }
  H5Fclose(file);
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
