#include "coupling/common/hdf5_table.h"

#include "coupling/common/output.h"
#include "coupling/common/temporary_file.h"

#include <hdf5.h>

#include <cstdio>
#include <stdexcept>
#include <unistd.h>

namespace viscol
{
namespace
{
void string_attribute(hid_t object, const std::string& name, const std::string& value)
{
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size() + 1);
  const hid_t attr = H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t e = attr < 0 ? -1 : H5Awrite(attr, type, value.c_str());
  if (attr >= 0)
    H5Aclose(attr);
  H5Tclose(type);
  H5Sclose(space);
  if (e < 0)
    throw std::runtime_error("HDF5 table: cannot write attribute " + name);
}

std::string read_string_attribute(hid_t object, const char* name)
{
  if (H5Aexists(object, name) <= 0)
    return "";
  const hid_t attr = H5Aopen(object, name, H5P_DEFAULT);
  const hid_t type = H5Aget_type(attr);
  const std::size_t size = H5Tget_size(type);
  std::string value(size, '\0');
  const hid_t mem = H5Tcopy(H5T_C_S1);
  H5Tset_size(mem, size);
  const bool ok = size > 0 && H5Aread(attr, mem, value.data()) >= 0;
  H5Tclose(mem);
  H5Tclose(type);
  H5Aclose(attr);
  if (!ok)
    return "";
  return value.substr(0, value.find('\0'));
}
}  // namespace

std::recursive_mutex& hdf5_mutex()
{
  static std::recursive_mutex m;
  return m;
}

void write_hdf5_table(const std::string& path, const std::string& group_name,
                      const std::vector<TableColumn>& columns,
                      const std::map<std::string, std::string>& attributes)
{
  const std::lock_guard<std::recursive_mutex> lock(hdf5_mutex());
  const std::string tmp = temporary_name_beside(path);
  const hid_t file = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0)
    throw std::runtime_error("HDF5 table: cannot create " + tmp);
  bool ok = true;
  try
  {
    string_attribute(file, "revision", git_revision());
    string_attribute(file, "created", utc_timestamp());
    for (const auto& [name, value] : attributes)
      string_attribute(file, name, value);
    // Track the creation order, so that a reader gets the columns in the order written.
    const hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
    H5Pset_link_creation_order(gcpl, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
    const hid_t group = H5Gcreate2(file, group_name.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT);
    H5Pclose(gcpl);
    if (group < 0)
      throw std::runtime_error("HDF5 table: cannot create /" + group_name + " in " + path);
    for (const TableColumn& c : columns)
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
    throw std::runtime_error("HDF5 table: cannot write " + path);
  }
}

std::vector<TableColumn> read_hdf5_table(const std::string& path, const std::string& group_name)
{
  const std::lock_guard<std::recursive_mutex> lock(hdf5_mutex());
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported by the exceptions below
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0)
    throw std::runtime_error("HDF5 table: cannot open " + path);
  const hid_t group = H5Lexists(file, group_name.c_str(), H5P_DEFAULT) > 0
                          ? H5Gopen2(file, group_name.c_str(), H5P_DEFAULT)
                          : -1;
  if (group < 0)
  {
    H5Fclose(file);
    throw std::runtime_error("HDF5 table: no /" + group_name + " in " + path);
  }
  std::vector<TableColumn> columns;
  H5G_info_t info;
  bool ok = H5Gget_info(group, &info) >= 0;
  // Creation order where the writer tracked it (write_hdf5_table does), else name order.
  const H5_index_t order =
      info.nlinks > 0 && H5Lget_name_by_idx(group, ".", H5_INDEX_CRT_ORDER, H5_ITER_INC, 0, nullptr,
                                            0, H5P_DEFAULT) > 0
          ? H5_INDEX_CRT_ORDER
          : H5_INDEX_NAME;
  for (hsize_t k = 0; ok && k < info.nlinks; ++k)
  {
    const ssize_t len =
        H5Lget_name_by_idx(group, ".", order, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
    if (len <= 0)
    {
      ok = false;
      break;
    }
    std::string name(static_cast<std::size_t>(len) + 1, '\0');
    H5Lget_name_by_idx(group, ".", order, H5_ITER_INC, k, name.data(), name.size(), H5P_DEFAULT);
    name.resize(static_cast<std::size_t>(len));
    const hid_t set = H5Dopen2(group, name.c_str(), H5P_DEFAULT);
    if (set < 0)
      continue;  // not a dataset
    const hid_t space = H5Dget_space(set);
    TableColumn c;
    c.name = name;
    hsize_t n = 0;
    ok = H5Sget_simple_extent_ndims(space) == 1 && H5Sget_simple_extent_dims(space, &n, nullptr) >= 0;
    if (ok)
    {
      c.values.resize(n);
      if (n > 0)
        ok = H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, c.values.data()) >= 0;
      c.unit = read_string_attribute(set, "unit");
    }
    H5Sclose(space);
    H5Dclose(set);
    if (ok)
      columns.push_back(std::move(c));
  }
  H5Gclose(group);
  H5Fclose(file);
  if (!ok)
    throw std::runtime_error("HDF5 table: cannot read /" + group_name + " in " + path);
  return columns;
}
}  // namespace viscol
