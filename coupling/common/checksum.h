#pragma once
// FNV-1a, 64 bit: the checksum of the checkpoint files (the DEM's HDF5 trailer, dem/io/hdf5.cc;
// the depth-averaged checkpoint.json, continuum/depth_averaged/checkpoint.cc). Not cryptographic:
// it catches truncated or altered files.

#include <cstddef>
#include <cstdint>

namespace viscol
{
inline std::uint64_t fnv1a(const char* data, std::size_t n,
                           std::uint64_t h = 14695981039346656037ull)
{
  for (std::size_t i = 0; i < n; ++i)
  {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ull;
  }
  return h;
}
}  // namespace viscol
