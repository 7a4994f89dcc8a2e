#include "coupling/rheology/rheology_json.h"

#include "coupling/common/output.h"
#include "coupling/common/parameters.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace viscol::rheology
{
namespace
{
constexpr const char* schema_name = "viscol.rheology/1";

struct Field
{
  const char* key;
  double PaperParameters::*member;
};
constexpr Field fields[] = {{"mu_1c", &PaperParameters::mu_1c}, {"mu_2c", &PaperParameters::mu_2c},
                            {"I_c0", &PaperParameters::I_c0},   {"mu_3v", &PaperParameters::mu_3v},
                            {"I_v0", &PaperParameters::I_v0},   {"phi_m", &PaperParameters::phi_m},
                            {"beta_c", &PaperParameters::beta_c}, {"beta_v", &PaperParameters::beta_v}};

std::set<std::string> required(MuLaw law)
{
  switch (law)
  {
    case MuLaw::paper_3_1a:
      return {"mu_1c", "mu_2c", "I_c0", "mu_3v", "I_v0"};
    case MuLaw::paper_3_1b:
      return {"mu_1c", "mu_2c", "I_c0", "phi_m"};
    case MuLaw::coulomb:
      return {"mu_1c"};
    case MuLaw::registry:
      return {};
  }
  return {};
}

double number(const nlohmann::json& j, const std::string& key, const std::string& where)
{
  if (!j.is_number())
    throw InputError(where + ": " + key + ": must be a number");
  const double v = j.get<double>();
  if (!std::isfinite(v))
    throw InputError(where + ": " + key + ": must be finite");
  return v;
}
/// The registry friction laws a continuum solver can use, comma separated.
std::string registry_mu_names()
{
  std::string out;
  for (const calibration::LawId id : calibration::all_laws())
    if (usable_mu_law(id))
      out += (out.empty() ? "" : ", ") + std::string(calibration::law_info(id).name);
  return out;
}

std::string usable_mu_names() { return "paper_eq_3_1a, paper_eq_3_1b, coulomb, " + registry_mu_names(); }

/// A registry law by name, or nothing.
bool registry_law(const std::string& name, calibration::LawId& id)
{
  for (const calibration::LawId l : calibration::all_laws())
    if (name == calibration::law_info(l).name)
    {
      id = l;
      return true;
    }
  return false;
}

std::map<std::string, double> numbers(const nlohmann::json& j, const std::string& key, const std::string& origin)
{
  if (!j.contains(key) || !j[key].is_object())
    throw InputError(origin + ": " + key + ": missing (an object of parameter values)");
  std::map<std::string, double> m;
  for (auto it = j[key].begin(); it != j[key].end(); ++it)
    m[it.key()] = number(it.value(), key + "/" + it.key(), origin);
  return m;
}

ValidityRange validity_from_json(const nlohmann::json& j, const std::string& origin)
{
  ValidityRange range;
  if (j.contains("validity"))
  {
    const nlohmann::json& jv = j["validity"];
    if (!jv.is_object())
      throw InputError(origin + ": validity: must be an object");
    for (auto it = jv.begin(); it != jv.end(); ++it)
      if (!std::set<std::string>{"Ic_min", "Ic_max", "Iv_min", "Iv_max"}.count(it.key()))
        throw InputError(origin + ": validity/" + it.key() + ": unknown key");
    if (jv.contains("Ic_min")) range.Ic_min = number(jv["Ic_min"], "validity/Ic_min", origin);
    if (jv.contains("Ic_max")) range.Ic_max = number(jv["Ic_max"], "validity/Ic_max", origin);
    if (jv.contains("Iv_min")) range.Iv_min = number(jv["Iv_min"], "validity/Iv_min", origin);
    if (jv.contains("Iv_max")) range.Iv_max = number(jv["Iv_max"], "validity/Iv_max", origin);
    if (range.Ic_min < 0 || range.Ic_min > range.Ic_max || range.Iv_min < 0 || range.Iv_min > range.Iv_max)
      throw InputError(origin + ": validity: need 0 <= min <= max for I_c and I_v");
  }
  return range;
}
}  // namespace

MuLaw mu_law_from_name(const std::string& name)
{
  for (const MuLaw law : {MuLaw::paper_3_1a, MuLaw::paper_3_1b, MuLaw::coulomb})
    if (RheologyLaw(law, PaperParameters{}).name() == name)
      return law;
  throw InputError("rheology law '" + name + "' is unknown (paper_eq_3_1a, paper_eq_3_1b, coulomb)");
}

nlohmann::ordered_json to_json(const RheologyRecord& r)
{
  nlohmann::ordered_json j;
  j["schema"] = schema_name;
  j["law"] = r.law.name();
  nlohmann::ordered_json p;
  if (r.law.law() == MuLaw::registry)
  {
    for (const auto& [k, v] : r.law.mu_parameters())
      p[k] = v;
    j["parameters"] = p;
    j["phi_law"] = calibration::law_info(r.law.phi_law_id()).name;
    nlohmann::ordered_json q;
    for (const auto& [k, v] : r.law.phi_parameters())
      q[k] = v;
    j["phi_parameters"] = q;
  }
  else
  {
    for (const Field& f : fields)
      p[f.key] = r.law.parameters().*f.member;
    j["parameters"] = p;
  }
  nlohmann::ordered_json e = nlohmann::ordered_json::object();
  for (const auto& [k, v] : r.errors)
    e[k] = v;
  j["errors"] = e;
  if (!r.covariance.empty())
  {
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    const std::size_t n = r.covariance.names.size();
    for (std::size_t a = 0; a < n; ++a)
    {
      nlohmann::ordered_json row = nlohmann::ordered_json::array();
      for (std::size_t b = 0; b < n; ++b)
        row.push_back(r.covariance(a, b));
      rows.push_back(row);
    }
    j["covariance"] = {{"parameters", r.covariance.names}, {"matrix", rows}};
    if (!r.covariance.note.empty())
      j["covariance"]["note"] = r.covariance.note;
  }
  const ValidityRange& v = r.law.validity();
  j["validity"] = {{"Ic_min", v.Ic_min}, {"Ic_max", v.Ic_max}, {"Iv_min", v.Iv_min}, {"Iv_max", v.Iv_max}};
  j["source"] = r.source;
  return j;
}

namespace
{
/// "covariance": {"parameters": [names], "matrix": [[...]], "note"}: known, distinct names; an
/// n x n matrix of finite numbers, symmetric (to 1e-9 of its diagonal's scale), with a
/// non-negative diagonal and correlations within [-1, 1] (to 1e-6).
ParameterCovariance covariance_from_json(const nlohmann::json& jc, const std::set<std::string>& known,
                                         const std::string& origin)
{
  const std::string key = "covariance";
  if (!jc.is_object())
    throw InputError(origin + ": " + key + ": must be an object {parameters, matrix, note}");
  for (auto it = jc.begin(); it != jc.end(); ++it)
    if (it.key() != "parameters" && it.key() != "matrix" && it.key() != "note")
      throw InputError(origin + ": " + key + "/" + it.key() + ": unknown key (parameters, matrix, note)");
  if (!jc.contains("parameters") || !jc["parameters"].is_array())
    throw InputError(origin + ": " + key + "/parameters: missing (an array of parameter names)");
  ParameterCovariance c;
  std::set<std::string> seen;
  for (const auto& name : jc["parameters"])
  {
    if (!name.is_string())
      throw InputError(origin + ": " + key + "/parameters: must hold names (strings)");
    const std::string n = name.get<std::string>();
    if (!known.count(n))
      throw InputError(origin + ": " + key + "/parameters: " + n + ": not a parameter of the law");
    if (!seen.insert(n).second)
      throw InputError(origin + ": " + key + "/parameters: " + n + ": listed twice");
    c.names.push_back(n);
  }
  const std::size_t n = c.names.size();
  if (!jc.contains("matrix") || !jc["matrix"].is_array() || jc["matrix"].size() != n)
    throw InputError(origin + ": " + key + "/matrix: must be " + std::to_string(n) + " rows of " +
                     std::to_string(n) + " numbers");
  c.matrix.resize(n * n);
  for (std::size_t a = 0; a < n; ++a)
  {
    const nlohmann::json& row = jc["matrix"][a];
    if (!row.is_array() || row.size() != n)
      throw InputError(origin + ": " + key + "/matrix: must be " + std::to_string(n) + " rows of " +
                       std::to_string(n) + " numbers");
    for (std::size_t b = 0; b < n; ++b)
      c.matrix[a * n + b] = number(row[b], key + "/matrix", origin);
  }
  for (std::size_t a = 0; a < n; ++a)
  {
    if (c(a, a) < 0)
      throw InputError(origin + ": " + key + "/matrix: the variance of " + c.names[a] + " is negative");
    for (std::size_t b = 0; b < a; ++b)
    {
      const double scale = std::sqrt(c(a, a) * c(b, b));
      if (std::abs(c(a, b) - c(b, a)) > 1e-9 * scale + 1e-300)
        throw InputError(origin + ": " + key + "/matrix: not symmetric (" + c.names[a] + ", " + c.names[b] + ")");
      if (std::abs(c(a, b)) > (1 + 1e-6) * scale)
        throw InputError(origin + ": " + key + "/matrix: the correlation of " + c.names[a] + " and " +
                         c.names[b] + " exceeds 1 in magnitude");
    }
  }
  if (jc.contains("note"))
  {
    if (!jc["note"].is_string())
      throw InputError(origin + ": " + key + "/note: must be a string");
    c.note = jc["note"].get<std::string>();
  }
  return c;
}

void errors_and_source(const nlohmann::json& j, const std::set<std::string>& known, const std::string& origin,
                       RheologyRecord& r)
{
  if (j.contains("errors"))
  {
    const nlohmann::json& je = j["errors"];
    if (!je.is_object())
      throw InputError(origin + ": errors: must be an object");
    for (auto it = je.begin(); it != je.end(); ++it)
    {
      if (!known.count(it.key()))
        throw InputError(origin + ": errors/" + it.key() + ": unknown parameter");
      const double e = number(it.value(), "errors/" + it.key(), origin);
      if (e < 0)
        throw InputError(origin + ": errors/" + it.key() + ": must be >= 0");
      r.errors[it.key()] = e;
    }
  }
  if (j.contains("covariance"))
    r.covariance = covariance_from_json(j["covariance"], known, origin);
  if (j.contains("source"))
  {
    if (!j["source"].is_string())
      throw InputError(origin + ": source: must be a string");
    r.source = j["source"].get<std::string>();
  }
}

RheologyRecord registry_record_from_json(const nlohmann::json& j, calibration::LawId mu_id, const std::string& origin)
{
  if (!j.contains("phi_law") || !j["phi_law"].is_string())
    throw InputError(origin + ": phi_law: missing (the solid-fraction law fitted with " +
                     calibration::law_info(mu_id).name + ", e.g. " +
                     calibration::law_info(companion_phi_law(mu_id)).name + ")");
  calibration::LawId phi_id;
  if (!registry_law(j["phi_law"].get<std::string>(), phi_id) || !usable_phi_law(phi_id))
    throw InputError(origin + ": phi_law: '" + j["phi_law"].get<std::string>() + "' is not a solid-fraction law");
  const std::map<std::string, double> mu_p = numbers(j, "parameters", origin);
  const std::map<std::string, double> phi_p = numbers(j, "phi_parameters", origin);
  RheologyRecord r;
  try
  {
    r.law = RheologyLaw::from_registry(mu_id, mu_p, phi_id, phi_p, validity_from_json(j, origin));
  }
  catch (const InputError& e)
  {
    const std::string what = e.what();
    if (what.rfind(origin, 0) == 0)
      throw;
    throw InputError(origin + ": parameters: " + what);
  }
  std::set<std::string> known;
  for (const auto& [k, v] : mu_p)
    known.insert(k);
  for (const auto& [k, v] : phi_p)
    known.insert("phi/" + k);  // the phi law's errors (its names may repeat the friction law's)
  errors_and_source(j, known, origin, r);
  return r;
}
}  // namespace

RheologyRecord rheology_from_json(const nlohmann::json& j, const std::string& origin)
{
  if (!j.is_object())
    throw InputError(origin + ": must be a JSON object");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!std::set<std::string>{"schema", "law", "parameters", "phi_law", "phi_parameters", "errors",
                               "covariance", "validity", "source", "other_laws", "inertial_part"}.count(it.key()))
      throw InputError(origin + ": " + it.key() + ": unknown key");
  if (!j.contains("schema") || j["schema"] != schema_name)
    throw InputError(origin + ": schema: must be \"" + std::string(schema_name) + "\"");
  if (!j.contains("law") || !j["law"].is_string())
    throw InputError(origin + ": law: missing (" + usable_mu_names() + ")");
  const std::string law_name = j["law"].get<std::string>();
  calibration::LawId mu_id;
  if (law_name != "paper_eq_3_1a" && law_name != "paper_eq_3_1b" && law_name != "coulomb")
  {
    if (!registry_law(law_name, mu_id) || !usable_mu_law(mu_id))
      throw InputError(origin + ": law: '" + law_name + "' is not a usable friction law (" + usable_mu_names() + ")");
    return registry_record_from_json(j, mu_id, origin);
  }
  if (j.contains("phi_law") || j.contains("phi_parameters"))
    throw InputError(origin + ": phi_law: only with a registry friction law (the paper laws use Eq. 3.2 from parameters)");
  const MuLaw law = mu_law_from_name(law_name);
  if (!j.contains("parameters") || !j["parameters"].is_object())
    throw InputError(origin + ": parameters: missing");
  const nlohmann::json& jp = j["parameters"];
  PaperParameters p;  // absent optional entries keep the paper's values
  std::set<std::string> known;
  for (const Field& f : fields)
  {
    known.insert(f.key);
    if (jp.contains(f.key))
      p.*f.member = number(jp[f.key], std::string("parameters/") + f.key, origin);
  }
  for (auto it = jp.begin(); it != jp.end(); ++it)
    if (!known.count(it.key()))
      throw InputError(origin + ": parameters/" + it.key() + ": unknown parameter");
  for (const std::string& key : required(law))
    if (!jp.contains(key))
      throw InputError(origin + ": parameters/" + key + ": required by law " + j["law"].get<std::string>());
  if (p.mu_1c < 0 || p.mu_2c < p.mu_1c)
    throw InputError(origin + ": parameters/mu_2c: need 0 <= mu_1c <= mu_2c");
  if (!(p.I_c0 > 0) || !(p.I_v0 > 0) || p.mu_3v < 0)
    throw InputError(origin + ": parameters/I_c0: I_c0 and I_v0 must be positive, mu_3v >= 0");
  if (!(p.phi_m > 0 && p.phi_m < 1) || p.beta_c < 0 || p.beta_v < 0)
    throw InputError(origin + ": parameters/phi_m: need 0 < phi_m < 1 and beta_c, beta_v >= 0");

  const ValidityRange range = validity_from_json(j, origin);
  RheologyRecord r;
  r.law = RheologyLaw(law, p, range);
  errors_and_source(j, known, origin, r);
  return r;
}

RheologyRecord read_rheology_file(const std::string& path, const std::string& pick)
{
  std::ifstream in(path);
  if (!in)
    throw InputError("collapse/rheology: cannot open '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json j;
  try
  {
    j = nlohmann::json::parse(text.str());
  }
  catch (const nlohmann::json::exception& e)  // parse_error, and out_of_range for 1e400
  {
    throw InputError(path + ": not valid JSON (" + printable(e.what()) + ")");
  }
  try
  {
    if (pick.empty() || pick == "chosen")
      return rheology_from_json(j, path);
    return rheology_from_json(picked_law_json(j, pick, path), path);
  }
  catch (const nlohmann::json::exception& e)  // a value of an unexpected JSON type
  {
    throw InputError(path + ": malformed record (" + printable(e.what()) + ")");
  }
}

nlohmann::json picked_law_json(const nlohmann::json& j, const std::string& pick, const std::string& origin)
{
  const std::string key = "collapse/rheology_law";
  calibration::LawId mu_id;
  if (!registry_law(pick, mu_id) || !usable_mu_law(mu_id))
    throw InputError(key + ": '" + pick + "' is not a usable friction law (chosen, or one of " +
                     registry_mu_names() + ")");
  if (!j.is_object() || !j.contains("other_laws") || !j["other_laws"].is_object())
    throw InputError(key + ": " + origin + " has no other_laws to pick '" + pick + "' from");
  const nlohmann::json& others = j["other_laws"];
  const calibration::LawId phi_id = companion_phi_law(mu_id);
  const auto fitted = [&](calibration::LawId id) -> const nlohmann::json& {
    const std::string name = calibration::law_info(id).name;
    if (!others.contains(name) || !others[name].is_object() || others[name].value("status", "") != "ok" ||
        !others[name].contains("parameters") || !others[name]["parameters"].is_object())
      throw InputError(key + ": law " + name + " was not fitted in " + origin + " (status: " +
                       (others.contains(name) && others[name].is_object() ? others[name].value("status", "none")
                                                                          : std::string("absent")) +
                       ")");
    return others[name];
  };
  nlohmann::json out;
  out["schema"] = schema_name;
  out["law"] = pick;
  out["phi_law"] = calibration::law_info(phi_id).name;
  nlohmann::json errors = nlohmann::json::object();
  const auto values = [&](const nlohmann::json& law, const char* field, const std::string& error_prefix) {
    nlohmann::json p = nlohmann::json::object();
    for (const auto& [name, entry] : law["parameters"].items())
    {
      if (!entry.is_object() || !entry.contains("value"))
        throw InputError(key + ": " + origin + ": other_laws parameter " + name + " has no value");
      p[name] = entry["value"];
      if (entry.contains("se") && entry["se"].is_number() && entry["se"].get<double>() >= 0)
        errors[error_prefix + name] = entry["se"];
    }
    out[field] = p;
  };
  values(fitted(mu_id), "parameters", "");
  values(fitted(phi_id), "phi_parameters", "phi/");
  out["errors"] = errors;
  // The two fits' covariances (fit_report's "covariance" of each law), block-diagonal, when both
  // have one; without them the record carries its errors alone.
  const auto has_cov = [](const nlohmann::json& law) {
    return law.contains("covariance") && law["covariance"].is_object() &&
           law["covariance"].contains("parameters") && law["covariance"]["parameters"].is_array() &&
           law["covariance"].contains("matrix") && law["covariance"]["matrix"].is_array();
  };
  if (has_cov(fitted(mu_id)) && has_cov(fitted(phi_id)))
  {
    const nlohmann::json& cm = fitted(mu_id)["covariance"];
    const nlohmann::json& cp = fitted(phi_id)["covariance"];
    nlohmann::json names = nlohmann::json::array();
    for (const auto& n : cm["parameters"])
      names.push_back(n);
    for (const auto& n : cp["parameters"])
      names.push_back("phi/" + (n.is_string() ? n.get<std::string>() : std::string("?")));
    const std::size_t nm = cm["parameters"].size(), np = cp["parameters"].size();
    nlohmann::json rows = nlohmann::json::array();
    for (std::size_t a = 0; a < nm + np; ++a)
    {
      nlohmann::json row = nlohmann::json::array();
      for (std::size_t b = 0; b < nm + np; ++b)
      {
        const nlohmann::json* m = a < nm && b < nm ? &cm["matrix"] : a >= nm && b >= nm ? &cp["matrix"] : nullptr;
        const std::size_t i = a < nm ? a : a - nm, k = b < nm ? b : b - nm;
        row.push_back(m && i < m->size() && (*m)[i].is_array() && k < (*m)[i].size() ? (*m)[i][k] : nlohmann::json(0.0));
      }
      rows.push_back(row);
    }
    out["covariance"] = {{"parameters", names},
                         {"matrix", rows},
                         {"note", "the friction and solid-fraction fits' covariances (fit_report), "
                                  "block-diagonal"}};
  }
  if (j.contains("validity"))
    out["validity"] = j["validity"];
  out["source"] = (j.contains("source") && j["source"].is_string() ? j["source"].get<std::string>() + "; " : "") +
                  "law picked from other_laws: " + pick + " with " + calibration::law_info(phi_id).name;
  return out;
}

namespace
{
/// Where a named parameter lives in the record's JSON: "parameters", or "phi_parameters" for a
/// registry phi law's "phi/<name>".
nlohmann::json& parameter_slot(nlohmann::json& j, const std::string& name)
{
  const bool phi = name.rfind("phi/", 0) == 0 && j.contains("phi_parameters");
  nlohmann::json& group = j[phi ? "phi_parameters" : "parameters"];
  const std::string key = phi ? name.substr(4) : name;
  if (!group.is_object() || !group.contains(key))
    throw InputError("rheology parameter " + name + ": the law " + j["law"].get<std::string>() +
                     " has no such parameter");
  return group[key];
}
}  // namespace

RheologyRecord with_parameters(const RheologyRecord& record, const std::vector<std::string>& names,
                               const std::vector<double>& values)
{
  if (names.size() != values.size())
    throw std::invalid_argument("with_parameters: names and values differ in length");
  nlohmann::json j = nlohmann::json::parse(to_json(record).dump());
  for (std::size_t i = 0; i < names.size(); ++i)
    parameter_slot(j, names[i]) = values[i];
  return rheology_from_json(j, "drawn law");
}

double parameter_value(const RheologyRecord& record, const std::string& name)
{
  nlohmann::json j = nlohmann::json::parse(to_json(record).dump());
  return parameter_slot(j, name).get<double>();
}

void write_rheology_file(const std::string& path, const RheologyRecord& record)
{
  write_file_atomically(path, to_json(record).dump(2) + "\n");
}

}  // namespace viscol::rheology
