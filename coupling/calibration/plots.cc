#include "coupling/calibration/plots.h"

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace viscol::calibration
{
namespace
{
constexpr const char* script_relative = "scripts/plots/calibration_plots.py";
constexpr const char* default_python = "/usr/bin/python3";
constexpr int exit_missing_matplotlib = 3; // calibration_plots.py's code for an ImportError

std::string shell_quote(const std::string& s)
{
  std::string q = "'";
  for (char c : s)
    q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Exit status of a shell command, or -1 if it did not exit normally.
int run(const std::string& command)
{
  const int status = std::system(command.c_str());
  if (status == -1 || !WIFEXITED(status))
    return -1;
  return WEXITSTATUS(status);
}
} // namespace

std::string find_plot_script()
{
  namespace fs = std::filesystem;
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("VISCOL_PLOT_SCRIPT"))
    candidates.emplace_back(env);
#ifdef VISCOL_SOURCE_DIR
  candidates.push_back(std::string(VISCOL_SOURCE_DIR) + "/" + script_relative);
#endif
#ifdef VISCOL_INSTALL_DATADIR
  candidates.push_back(std::string(VISCOL_INSTALL_DATADIR) + "/" + script_relative);
#endif
  for (const std::string& c : candidates)
  {
    std::error_code ec;
    if (fs::is_regular_file(c, ec))
      return c;
  }
  return "";
}

PlotResult make_calibration_plots(const std::string& points_csv, const std::string& report_json,
                                  const std::string& out_dir,
                                  const std::vector<std::string>& figures, bool paper_laws)
{
  namespace fs = std::filesystem;
  PlotResult res;
  const std::string script = find_plot_script();
  if (script.empty())
  {
    res.message = std::string("calibration plots: ") + script_relative +
                  " not found (set VISCOL_PLOT_SCRIPT)";
    return res;
  }
  const char* env_python = std::getenv("VISCOL_PYTHON");
  const std::string python = env_python ? env_python : default_python;
  std::error_code ec;
  if (!fs::exists(python, ec))
  {
    res.message = "calibration plots: no python interpreter at " + python + " (set VISCOL_PYTHON)";
    return res;
  }
  fs::create_directories(out_dir, ec);
  if (ec)
  {
    res.message = "calibration plots: cannot create " + out_dir + ": " + ec.message();
    return res;
  }
  const std::string log_path = (fs::path(out_dir) / "calibration_plots.log").string();
  std::string selection;
  for (const std::string& f : figures)
    selection += (selection.empty() ? "" : ",") + f;
  const int rc =
      run(shell_quote(python) + " " + shell_quote(script) + " " + shell_quote(points_csv) + " " +
          shell_quote(report_json) + " " + shell_quote(out_dir) +
          (selection.empty() ? "" : " " + shell_quote(selection)) +
          (paper_laws ? " --paper-laws" : "") + " > " + shell_quote(log_path) + " 2>&1");
  std::ifstream f(log_path);
  std::stringstream ss;
  ss << f.rdbuf();
  res.log = ss.str();
  const std::string wrote = "calibration_plots: wrote ";
  std::istringstream lines(res.log);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind(wrote, 0) == 0)
      res.files.push_back(line.substr(wrote.size()));
  if (rc == 0)
    res.ok = true;
  else if (rc == exit_missing_matplotlib)
    res.message = "calibration plots: " + python +
                  " lacks matplotlib or numpy (Debian: "
                  "python3-matplotlib); " +
                  res.log;
  else
    res.message =
        "calibration plots: " + script + " failed (exit " + std::to_string(rc) + "): " + res.log;
  return res;
}

} // namespace viscol::calibration
