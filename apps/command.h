#pragma once
// A viscol subcommand: its parameters (declared once, in `declare`) and its `run`, which wires
// library pieces together. No physics lives in apps/.

#include "coupling/common/output.h"
#include "coupling/common/parameters.h"

#include <functional>
#include <string>
#include <vector>

namespace viscol::app
{
/// A command-line flag that is a shortcut for one parameter: `--model X` sets collapse/model=X;
/// a flag with a fixed `value` takes no argument (`--quick` sets demo/size=quick).
struct FlagShortcut
{
  std::string flag, path, value, help;
};

struct RunContext
{
  const Parameters& prm;
  RunOutput& out;
  int threads;
};

struct Command
{
  std::string name, summary, description;
  std::function<void(Parameters&)> declare;
  std::function<void(RunContext&)> run;
  std::vector<FlagShortcut> shortcuts;
  /// When set, positional arguments that are folders are appended (comma-separated) to this
  /// parameter: `viscol compare RUN_DIR...` fills compare/runs.
  std::string folder_arguments_path;
};

std::vector<Command> all_commands();

// One factory per file in apps/commands/.
Command shear_cell_command();
Command calibrate_command();
Command collapse_command();
Command compare_command();
Command demo_command();
Command bench_command();

/// Runs `cmd` with resolved parameters: creates `output_dir`, writes used_parameters.prm, runs.
void execute_command(const Command& cmd, const Parameters& prm, const std::string& output_dir,
                     const std::string& command_line);

/// One stage of a chain (viscol demo): command `name` with its defaults plus `sets`
/// ("section/key=value"), run into `output_dir`. Throws only Interrupted (SIGINT/SIGTERM: the
/// chain stops); any other outcome is reported.
struct StageResult
{
  std::string status;  // "done" | "not built yet" | "failed"
  std::string message;
  double wall_time = 0;  // s
};
StageResult run_stage(const std::string& name, const std::vector<std::string>& sets,
                      const std::string& output_dir, const std::string& parent_command_line);

/// For commands whose solver has not landed yet: throws a clear "not built yet" error (exit 3).
[[noreturn]] void not_built_yet(const std::string& what, const std::string& issue);

class NotBuiltYet : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

}  // namespace viscol::app
