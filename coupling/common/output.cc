#include "coupling/common/output.h"
#include "coupling/common/wait_policy.h"

#include "coupling/common/parameters.h"
#include "coupling/common/temporary_file.h"
#include "viscol_revision.h"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <unistd.h>

namespace viscol
{
std::string git_revision() { return VISCOL_GIT_REVISION; }

std::string utc_timestamp()
{
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return buffer;
}

void write_file_atomically(const std::string& path, const std::string& content)
{
  const std::string tmp = temporary_name_beside(path);
  {
    std::ofstream out(tmp, std::ios::binary);
    out << content;
    out.flush();
    if (!out)
    {
      std::remove(tmp.c_str());
      throw std::runtime_error(path + ": cannot write");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec)
  {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename into place: " + ec.message());
  }
}

RunOutput::RunOutput(const std::string& directory, const std::string& command_line)
    : dir(directory), cmd(command_line)
{
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw InputError("--output " + dir + ": cannot create the output folder (" + ec.message() + ")");
  log_file.open(path("log.txt"), std::ios::app);
  if (!log_file)
    throw InputError("--output " + dir + ": folder is not writable");
  log("# viscol " + git_revision() + " " + utc_timestamp() + ": " + cmd);
  log("# OpenMP waiting: " + wait_policy_in_force());
}

void RunOutput::log(const std::string& line)
{
  log_file << line << "\n";
  log_file.flush();
}

void RunOutput::write(const std::string& name, const std::string& content) const
{
  write_file_atomically(path(name), content);
}

}  // namespace viscol
