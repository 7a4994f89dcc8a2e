#pragma once
// summary.json: the headline numbers of a run (SI units), with provenance. Field names are
// documented in the README ("Outputs").

#include "coupling/common/output.h"
#include "coupling/common/parameters.h"

#include <nlohmann/json.hpp>

namespace viscol
{
using Json = nlohmann::ordered_json;

/// {"revision", "time", "command"}: what every output records about where it came from.
Json provenance(const RunOutput& out);

/// Writes DIR/summary.json atomically: {"viscol": provenance, "command": name, "results": results,
/// "parameters": every resolved parameter, "units": units of the parameters}.
void write_summary(const RunOutput& out, const std::string& command, const Parameters& prm,
                   const Json& results);

}  // namespace viscol
