#include "coupling/common/plots.h"

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sys/wait.h>

#ifndef VISCOL_SOURCE_DIR
#define VISCOL_SOURCE_DIR "."
#endif

namespace viscol
{
std::string plot_script_directory()
{
  if (const char* env = std::getenv("VISCOL_PLOT_SCRIPTS"))
    return env;
  return std::string(VISCOL_SOURCE_DIR) + "/scripts/plots";
}

namespace
{
std::string quoted(const std::string& s)
{
  std::string q = "'";
  for (char c : s)
    q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
}  // namespace

nlohmann::ordered_json run_plot_script(const std::string& script,
                                       const std::vector<std::string>& arguments)
{
  nlohmann::ordered_json result;
  const std::string path = plot_script_directory() + "/" + script;
  const char* python = "/usr/bin/python3";
  if (!std::filesystem::exists(path) || !std::filesystem::exists(python))
  {
    result["status"] = "skipped";
    result["message"] = "no " + path + " or no " + python;
    return result;
  }
  std::string cmd = std::string(python) + " " + quoted(path);
  for (const auto& a : arguments)
    cmd += " " + quoted(a);
  cmd += " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe)
  {
    result["status"] = "skipped";
    result["message"] = "cannot start " + std::string(python);
    return result;
  }
  std::string output;
  std::array<char, 512> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe))
    output += buffer.data();
  const int status = ::pclose(pipe);
  auto files = nlohmann::ordered_json::array();
  std::string line, message;
  for (std::size_t start = 0; start < output.size();)
  {
    const auto end = output.find('\n', start);
    line = output.substr(start, end == std::string::npos ? std::string::npos : end - start);
    start = end == std::string::npos ? output.size() : end + 1;
    if (line.size() > 4 && line.substr(line.size() - 4) == ".png")
      files.push_back(line);
    else if (!line.empty())
      message += (message.empty() ? "" : "; ") + line;
  }
  result["status"] = (WIFEXITED(status) && WEXITSTATUS(status) == 0) ? "written" : "skipped";
  result["files"] = files;
  if (!message.empty())
    result["message"] = message.substr(0, 500);
  return result;
}
std::string plot_log_line(const nlohmann::ordered_json& result)
{
  std::string files;
  for (const auto& f : result.value("files", nlohmann::ordered_json::array()))
    files += (files.empty() ? "" : ", ") + f.get<std::string>();
  if (result.value("status", "") == "written")
    return "plots: " + files;
  return "plots skipped: " + result.value("message", std::string("no message"));
}

}  // namespace viscol
