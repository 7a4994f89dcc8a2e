#pragma once
// PNG plots are drawn by matplotlib scripts in scripts/plots/ (Debian python3-matplotlib),
// run with /usr/bin/python3. A missing Python or matplotlib never fails a run: the plot step
// reports what it wrote or why it could not.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace viscol
{
/// Folder of the plotting scripts: $VISCOL_PLOT_SCRIPTS, else the source tree's scripts/plots.
std::string plot_script_directory();

/// Runs `script` with `arguments`; returns {"status": "written"|"skipped", "files": [...],
/// "message": ...}. The script prints one written file per line.
nlohmann::ordered_json run_plot_script(const std::string& script,
                                       const std::vector<std::string>& arguments);

/// The log line of a run_plot_script result: "plots: a.png, b.png" or "plots skipped: why".
std::string plot_log_line(const nlohmann::ordered_json& result);
}  // namespace viscol
