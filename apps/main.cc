// viscol: command-line entry. viscol <command> [PARAMETER_FILE] [--set section/key=value ...]
//                                   [--output DIR] [--threads N] [--print-parameters]
// Exit codes: 0 success, 1 run failed, 2 bad input (one line on stderr), 3 not built yet.

#include "apps/command.h"
#include "coupling/common/interrupt.h"
#include "coupling/common/summary.h"
#include "coupling/common/wait_policy.h"

#include <CLI/CLI.hpp>
#include <omp.h>

#include <filesystem>
#include <iostream>
#include <sstream>

namespace
{
using namespace viscol;
using namespace viscol::app;

struct Invocation
{
  std::vector<std::string> positional;
  std::string parameter_file, output;
  std::vector<std::string> sets;
  int threads = 0;
  bool print_parameters = false;
  std::vector<std::string> shortcut_values;
};

std::string joined_command_line(int argc, char** argv)
{
  std::string s;
  for (int i = 0; i < argc; ++i)
    s += (i ? " " : "") + std::string(argv[i]);
  return s;
}

int run_command(const Command& cmd, Invocation& inv, const std::string& command_line, char** argv)
{
  Parameters prm;
  cmd.declare(prm);
  std::string folders;
  for (const auto& arg : inv.positional)
  {
    if (!cmd.folder_arguments_path.empty() && std::filesystem::is_directory(arg))
      folders += (folders.empty() ? "" : ",") + arg;
    else if (!std::filesystem::is_regular_file(arg))
      throw InputError(arg + ": no such parameter file" +
                       (cmd.folder_arguments_path.empty() ? "" : " or run folder"));
    else if (!inv.parameter_file.empty())
      throw InputError(arg + ": only one parameter file is allowed (already given: " +
                       inv.parameter_file + ")");
    else
      inv.parameter_file = arg;
  }
  if (!folders.empty())
    prm.set(cmd.folder_arguments_path, folders, "command line");
  if (!inv.parameter_file.empty())
    prm.parse_file(inv.parameter_file);
  for (std::size_t i = 0; i < cmd.shortcuts.size(); ++i)
    if (!inv.shortcut_values[i].empty())
      prm.set(cmd.shortcuts[i].path, inv.shortcut_values[i], cmd.shortcuts[i].flag);
  for (const auto& s : inv.sets)
    prm.set_assignment(s);
  if (inv.print_parameters)  // values are checked one by one; cross-field checks wait for a run
  {
    prm.print(std::cout, "viscol " + cmd.name + " parameters (viscol " + git_revision() +
                             ")\nEach entry: documentation, unit, allowed values, default.");
    return 0;
  }
  prm.check();
  // Before the first parallel region: how idle threads wait (spin on free cores, sleep on busy
  // ones) is read by libgomp at start-up only, so this may re-execute viscol with it set.
  choose_wait_policy_and_reexec(argv, inv.threads > 0 ? inv.threads : omp_get_max_threads());
  if (inv.threads > 0)
    omp_set_num_threads(inv.threads);
  execute_command(cmd, prm, inv.output.empty() ? "viscol-" + cmd.name : inv.output, command_line);
  return 0;
}
}  // namespace

int main(int argc, char** argv)
{
  const auto commands = all_commands();
  CLI::App app{"viscol: DEM shear cells -> visco-collisional rheology mu(I_c, I_v), phi_s(I_c, "
               "I_v) -> continuum and DEM column collapses, compared."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "viscol " + git_revision());
  std::vector<Invocation> invocations(commands.size());
  for (std::size_t c = 0; c < commands.size(); ++c)
  {
    const auto& cmd = commands[c];
    auto& inv = invocations[c];
    auto* sub = app.add_subcommand(cmd.name, cmd.summary);
    sub->footer(cmd.description);
    sub->add_option("parameter_file", inv.positional,
                    cmd.folder_arguments_path.empty()
                        ? "parameter file (.prm, or .json); defaults are embedded"
                        : "run folders to compare, and optionally one parameter file");
    sub->add_option("--set", inv.sets, "override one parameter: section/key=value (repeatable)")
        ->allow_extra_args(false);
    sub->add_option("--output", inv.output, "output folder (default: ./viscol-" + cmd.name + ")");
    sub->add_option("--threads", inv.threads, "OpenMP threads (default: OMP_NUM_THREADS or all cores)")
        ->check(CLI::Range(1, 1024));
    sub->add_flag("--print-parameters", inv.print_parameters,
                  "print every parameter as a parameter file (default, unit, range, doc) and exit");
    inv.shortcut_values.resize(cmd.shortcuts.size());
    for (std::size_t i = 0; i < cmd.shortcuts.size(); ++i)
    {
      const auto& s = cmd.shortcuts[i];
      if (s.value.empty())
        sub->add_option(s.flag, inv.shortcut_values[i], s.help + " (sets " + s.path + ")");
      else
        sub->add_flag_callback(s.flag, [&inv, i, s] { inv.shortcut_values[i] = s.value; },
                               s.help + " (sets " + s.path + "=" + s.value + ")");
    }
  }

  const std::string command_line = joined_command_line(argc, argv);
  if (argc > 1 && argv[1][0] != '-')
  {
    bool known = false;
    std::string names;
    for (const auto& c : commands)
    {
      known = known || c.name == argv[1];
      names += (names.empty() ? "" : ", ") + c.name;
    }
    if (!known)
    {
      std::cerr << "viscol: error: unknown command '" << argv[1] << "' (commands: " << names
                << "; see viscol --help)\n";
      return 2;
    }
  }
  try
  {
    app.parse(argc, argv);
  }
  catch (const CLI::CallForHelp& e)
  {
    return app.exit(e);
  }
  catch (const CLI::CallForAllHelp& e)
  {
    return app.exit(e);
  }
  catch (const CLI::CallForVersion& e)
  {
    return app.exit(e);
  }
  catch (const CLI::ParseError& e)
  {
    std::string names;
    for (const auto& c : commands)
      names += (names.empty() ? "" : ", ") + c.name;
    std::string msg = e.what();
    if (app.get_subcommands().empty())
      msg += " (commands: " + names + "; see viscol --help)";
    std::cerr << "viscol: error: " << msg << "\n";
    return 2;
  }

  for (std::size_t c = 0; c < commands.size(); ++c)
  {
    if (!app.got_subcommand(commands[c].name))
      continue;
    const std::string prefix = "viscol " + commands[c].name + ": ";
    try
    {
      return run_command(commands[c], invocations[c], command_line, argv);
    }
    catch (const InputError& e)
    {
      std::cerr << prefix << "error: " << e.what() << "\n";
      return 2;
    }
    catch (const Interrupted& e)
    {
      std::cerr << prefix << e.what() << "\n";
      return e.exit_status();
    }
    catch (const NotBuiltYet& e)
    {
      std::cerr << prefix << e.what() << "\n";
      return 3;
    }
    catch (const std::exception& e)
    {
      std::cerr << prefix << "failed: " << e.what() << "\n";
      return 1;
    }
  }
  return 2;
}
