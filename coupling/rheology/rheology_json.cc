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
  for (const Field& f : fields)
    p[f.key] = r.law.parameters().*f.member;
  j["parameters"] = p;
  nlohmann::ordered_json e = nlohmann::ordered_json::object();
  for (const auto& [k, v] : r.errors)
    e[k] = v;
  j["errors"] = e;
  const ValidityRange& v = r.law.validity();
  j["validity"] = {{"Ic_min", v.Ic_min}, {"Ic_max", v.Ic_max}, {"Iv_min", v.Iv_min}, {"Iv_max", v.Iv_max}};
  j["source"] = r.source;
  return j;
}

RheologyRecord rheology_from_json(const nlohmann::json& j, const std::string& origin)
{
  if (!j.is_object())
    throw InputError(origin + ": must be a JSON object");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!std::set<std::string>{"schema", "law", "parameters", "errors", "validity", "source", "other_laws"}.count(it.key()))
      throw InputError(origin + ": " + it.key() + ": unknown key");
  if (!j.contains("schema") || j["schema"] != schema_name)
    throw InputError(origin + ": schema: must be \"" + std::string(schema_name) + "\"");
  if (!j.contains("law") || !j["law"].is_string())
    throw InputError(origin + ": law: missing (paper_eq_3_1a, paper_eq_3_1b, coulomb)");
  MuLaw law;
  try
  {
    law = mu_law_from_name(j["law"].get<std::string>());
  }
  catch (const InputError& e)
  {
    throw InputError(origin + ": law: " + e.what());
  }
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

  ValidityRange range;
  if (j.contains("validity"))
  {
    const nlohmann::json& jv = j["validity"];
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
  RheologyRecord r;
  r.law = RheologyLaw(law, p, range);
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
  if (j.contains("source"))
  {
    if (!j["source"].is_string())
      throw InputError(origin + ": source: must be a string");
    r.source = j["source"].get<std::string>();
  }
  return r;
}

RheologyRecord read_rheology_file(const std::string& path)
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
    return rheology_from_json(j, path);
  }
  catch (const nlohmann::json::exception& e)  // a value of an unexpected JSON type
  {
    throw InputError(path + ": malformed record (" + printable(e.what()) + ")");
  }
}

void write_rheology_file(const std::string& path, const RheologyRecord& record)
{
  write_file_atomically(path, to_json(record).dump(2) + "\n");
}

}  // namespace viscol::rheology
