#pragma once
// Small file helpers shared by the test suites.

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <nlohmann/json.hpp>

namespace viscol::testing
{
/// The whole file as bytes (empty when it cannot be read).
inline std::string slurp(const std::filesystem::path& path)
{
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// Writes `bytes` to `path`, replacing the file.
inline void put(const std::filesystem::path& path, const std::string& bytes)
{
  std::ofstream(path, std::ios::binary) << bytes;
}

/// A path in the system's temporary folder for the fuzz tests' inputs.
inline std::string scratch_file(const std::string& name)
{
  return (std::filesystem::temp_directory_path() / ("viscol_fuzz_" + name)).string();
}

/// The file parsed as JSON (throws nlohmann::json::parse_error when it is not).
inline nlohmann::json read_json(const std::filesystem::path& file)
{
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}
}  // namespace viscol::testing
