#pragma once
// Run outputs: one folder per run, files written atomically (temporary name, then rename), a log
// that mirrors the console, and provenance (git revision, command line, time) in every output.

#include <fstream>
#include <string>

namespace viscol
{
/// The git revision this binary was built from ("unknown" outside a checkout).
std::string git_revision();
/// Current UTC time, ISO 8601.
std::string utc_timestamp();

/// Writes `content` to `path` through a temporary beside it (temporary_file.h) and a rename, so
/// that a reader never sees a half-written file and a failed run leaves no file at `path`.
void write_file_atomically(const std::string& path, const std::string& content);

class RunOutput
{
public:
  /// Creates `directory` (and parents). Throws InputError when it cannot.
  RunOutput(const std::string& directory, const std::string& command_line);
  const std::string& directory() const { return dir; }
  std::string path(const std::string& name) const { return dir + "/" + name; }
  /// Appends a line to log.txt (and flushes).
  void log(const std::string& line);
  void write(const std::string& name, const std::string& content) const;
  const std::string& command_line() const { return cmd; }

private:
  std::string dir, cmd;
  std::ofstream log_file;
};

}  // namespace viscol
