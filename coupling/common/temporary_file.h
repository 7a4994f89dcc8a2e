#pragma once
// The temporary name a file is written under before it is renamed onto its path (the atomic
// writes of checkpoints, summaries, tables). Unique per host, process and call: two writers of
// the same path (threads of one sweep, processes, MPI ranks on hosts that share a file system,
// where process ids repeat) never write into one temporary. Plain C++ (dem/ uses it too).

#include <unistd.h>

#include <atomic>
#include <string>

namespace viscol
{
/// path + ".tmp.<host>.<pid>.<n>" + suffix (suffix: an extension a writer needs, e.g. ".vtp").
inline std::string temporary_name_beside(const std::string& path, const std::string& suffix = "")
{
  static std::atomic<unsigned long> calls{0};
  char host[256] = {};
  if (::gethostname(host, sizeof host - 1) != 0 || host[0] == '\0')
    host[0] = 'h', host[1] = '\0';
  std::string h(host);
  for (char& ch : h)  // a file-name-safe host name
    if (ch == '/' || ch == ' ')
      ch = '_';
  return path + ".tmp." + h + "." + std::to_string(::getpid()) + "." +
         std::to_string(calls.fetch_add(1)) + suffix;
}
}  // namespace viscol
