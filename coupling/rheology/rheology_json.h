#pragma once
// rheology.json: the calibrated law handed from `viscol calibrate` to the continuum solvers.
// Schema "viscol.rheology/1" (documented in docs/depth_averaged.md, section "rheology.json"):
//   {"schema": "viscol.rheology/1",
//    "law": "paper_eq_3_1a" | "paper_eq_3_1b" | "coulomb",
//    "parameters": {"mu_1c", "mu_2c", "I_c0", "mu_3v", "I_v0", "phi_m", "beta_c", "beta_v"},
//    "errors": {same keys, one standard deviation; optional},
//    "validity": {"Ic_min", "Ic_max", "Iv_min", "Iv_max"} (optional; default: unbounded),
//    "source": "free text (optional)",
//    "other_laws": {name: fit summary} (optional, informational: every other fitted law)}
// The parameters the law uses are required (Eq. 3.1a: mu_1c, mu_2c, I_c0, mu_3v, I_v0;
// Eq. 3.1b: mu_1c, mu_2c, I_c0, phi_m; coulomb: mu_1c); absent phi parameters of Eq. 3.2 take the
// paper's values. Unknown keys are errors (they are usually typos).

#include "coupling/rheology/rheology_law.h"

#include <nlohmann/json.hpp>

#include <map>
#include <string>

namespace viscol::rheology
{
struct RheologyRecord
{
  RheologyLaw law = RheologyLaw::paper_default();
  std::map<std::string, double> errors;  // one standard deviation per parameter
  std::string source;
};

/// The law named by RheologyLaw::name(); throws InputError for another name.
MuLaw mu_law_from_name(const std::string& name);

nlohmann::ordered_json to_json(const RheologyRecord& record);
/// Throws InputError("<origin>: <key>: why") for a malformed record.
RheologyRecord rheology_from_json(const nlohmann::json& j, const std::string& origin = "rheology.json");
RheologyRecord read_rheology_file(const std::string& path);
void write_rheology_file(const std::string& path, const RheologyRecord& record);

}  // namespace viscol::rheology
