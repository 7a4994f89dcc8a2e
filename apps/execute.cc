#include "apps/command.h"
#include "coupling/common/interrupt.h"

#include <omp.h>

#include <chrono>
#include <filesystem>
#include <sstream>

namespace viscol::app
{
void not_built_yet(const std::string& what, const std::string& issue)
{
  throw NotBuiltYet(what + " is not built yet (" + issue + ")");
}

void execute_command(const Command& cmd, const Parameters& prm, const std::string& output_dir,
                     const std::string& command_line)
{
  RunOutput out(output_dir, command_line);
  std::ostringstream used;
  prm.print(used, "Parameters used by: " + command_line + "\nviscol revision " + git_revision() +
                      ", " + utc_timestamp());
  out.write("used_parameters.prm", used.str());
  RunContext ctx{prm, out, omp_get_max_threads()};
  cmd.run(ctx);
}

StageResult run_stage(const std::string& name, const std::vector<std::string>& sets,
                      const std::string& output_dir, const std::string& parent_command_line)
{
  StageResult r;
  const auto start = std::chrono::steady_clock::now();
  try
  {
    const auto commands = all_commands();
    const Command* cmd = nullptr;
    for (const auto& c : commands)
      if (c.name == name)
        cmd = &c;
    if (!cmd)
      throw std::logic_error("no command " + name);
    Parameters prm;
    cmd->declare(prm);
    std::string line = parent_command_line + " -> viscol " + name;
    for (const auto& s : sets)
    {
      prm.set_assignment(s);
      line += " --set " + s;
    }
    prm.check();
    execute_command(*cmd, prm, output_dir, line);
    r.status = "done";
  }
  catch (const Interrupted&)
  {
    throw;  // SIGINT/SIGTERM stop the whole chain, not just this stage
  }
  catch (const NotBuiltYet& e)
  {
    r.status = "not built yet";
    r.message = e.what();
    std::error_code ec;
    std::filesystem::remove_all(output_dir, ec);  // nothing ran: leave no folder behind
  }
  catch (const std::exception& e)
  {
    r.status = "failed";
    r.message = e.what();
  }
  r.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}
}  // namespace viscol::app
