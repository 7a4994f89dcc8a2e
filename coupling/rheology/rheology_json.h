#pragma once
// rheology.json: the calibrated law handed from `viscol calibrate` to the continuum solvers.
// Schema "viscol.rheology/1" (documented in docs/depth_averaged.md, section "rheology.json"):
//   {"schema": "viscol.rheology/1",
//    "law": "paper_eq_3_1a" | "paper_eq_3_1b" | "coulomb",
//    "parameters": {"mu_1c", "mu_2c", "I_c0", "mu_3v", "I_v0", "phi_m", "beta_c", "beta_v"},
//   or, for any other friction law of the calibration registry (coupling/calibration/laws.h):
//    "law": "jop_mu" | "boyer_mu" | "trulsson_mu" | "tapia_mu" | "ge_mu" | "eq3_1a_mu" | "eq3_1b_mu",
//    "parameters": {that law's parameters by registry name},
//    "phi_law": "jop_phi" | ... | "eq3_2_phi", "phi_parameters": {its parameters},
//    "errors": {same keys, one standard deviation; optional; a registry phi law's as "phi/<name>"},
//    "covariance": {"parameters": [keys of errors], "matrix": [[...]], "note": text} (optional:
//                   the fit's parameter covariance, symmetric, its diagonal the errors squared),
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
#include <vector>

namespace viscol::rheology
{
/// The covariance of a record's fitted parameters (those not listed are exact).
struct ParameterCovariance
{
  std::vector<std::string> names;  // the keys of RheologyRecord::errors
  std::vector<double> matrix;      // row-major, names.size()^2, symmetric
  std::string note;                // how it was obtained
  bool empty() const { return names.empty(); }
  double operator()(std::size_t i, std::size_t j) const { return matrix[i * names.size() + j]; }
};

struct RheologyRecord
{
  RheologyLaw law = RheologyLaw::paper_default();
  std::map<std::string, double> errors;  // one standard deviation per parameter
  ParameterCovariance covariance;        // optional; empty when the record has none
  std::string source;
};

/// The record with the named parameters set to `values` (names as in `errors`; a registry phi
/// law's as "phi/<name>"), checked as rheology_from_json checks a file: throws InputError when
/// the values make no law (e.g. a negative I_c0). Errors and covariance are kept.
RheologyRecord with_parameters(const RheologyRecord& record, const std::vector<std::string>& names,
                               const std::vector<double>& values);
/// The value of a named parameter of the record's law (names as in `errors`); throws InputError
/// for a name the law does not have.
double parameter_value(const RheologyRecord& record, const std::string& name);

/// The law named by RheologyLaw::name(); throws InputError for another name.
MuLaw mu_law_from_name(const std::string& name);

nlohmann::ordered_json to_json(const RheologyRecord& record);
/// Throws InputError("<origin>: <key>: why") for a malformed record.
RheologyRecord rheology_from_json(const nlohmann::json& j, const std::string& origin = "rheology.json");
/// pick: "chosen" (the record's own law) or the registry name of a friction law in other_laws
/// (e.g. "trulsson_mu"), used with the solid-fraction law fitted beside it (trulsson_phi; Eq. 3.2
/// for eq3_1a_mu and eq3_1b_mu). Errors are InputErrors naming collapse/rheology_law.
RheologyRecord read_rheology_file(const std::string& path, const std::string& pick = "chosen");
/// The rheology.json record of a law picked from j's other_laws (see read_rheology_file).
nlohmann::json picked_law_json(const nlohmann::json& j, const std::string& pick, const std::string& origin);
void write_rheology_file(const std::string& path, const RheologyRecord& record);

}  // namespace viscol::rheology
