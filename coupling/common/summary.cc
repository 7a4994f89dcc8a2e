#include "coupling/common/summary.h"
#include "coupling/common/wait_policy.h"

namespace viscol
{
Json provenance(const RunOutput& out)
{
  return Json{{"revision", git_revision()}, {"time", utc_timestamp()}, {"command", out.command_line()},
              {"openmp_wait", wait_policy_in_force()}};
}

void write_summary(const RunOutput& out, const std::string& command, const Parameters& prm,
                   const Json& results)
{
  Json j;
  j["viscol"] = provenance(out);
  j["command"] = command;
  j["results"] = results;
  Json parameters = Json::parse(prm.to_json());
  j["units"] = parameters["units"];
  parameters.erase("units");
  j["parameters"] = parameters;
  out.write("summary.json", j.dump(2) + "\n");
}

}  // namespace viscol
