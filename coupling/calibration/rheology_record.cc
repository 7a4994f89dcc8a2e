#include "coupling/calibration/rheology_record.h"

#include <stdexcept>

namespace viscol::calibration
{
nlohmann::ordered_json rheology_json_from_report(const FitReport& report, const std::string& source)
{
  const auto& chosen = report.json["chosen"];
  if (!report.chosen_ok)
    throw std::runtime_error("the chosen rheology could not be fitted: " +
                             chosen.value("message", std::string("no message")));
  rheology::PaperParameters p;
  const auto& prm = chosen["parameters"];
  const auto get = [&](const char* k, double& v) {
    if (prm.contains(k))
      v = prm[k].get<double>();
  };
  get("mu_1c", p.mu_1c);
  get("mu_2c", p.mu_2c);
  get("I_c0", p.I_c0);
  get("mu_3v", p.mu_3v);
  get("I_v0", p.I_v0);
  get("phi_m", p.phi_m);
  get("beta_c", p.beta_c);
  get("beta_v", p.beta_v);
  const auto& v = chosen["validity"];
  rheology::ValidityRange range{v["I_c_min"].get<double>(), v["I_c_max"].get<double>(),
                                v["I_v_min"].get<double>(), v["I_v_max"].get<double>()};
  const auto law = chosen["mu_law"].get<std::string>().find("3_1b") != std::string::npos
                       ? rheology::MuLaw::paper_3_1b
                       : rheology::MuLaw::paper_3_1a;
  rheology::RheologyRecord record;
  record.law = rheology::RheologyLaw(law, p, range);
  if (chosen.contains("standard_errors"))
    for (const auto& [k, e] : chosen["standard_errors"].items())
      if (e.is_number() && prm.contains(k))
        record.errors[k] = e.get<double>();
  if (chosen.contains("covariance"))
  {
    const auto& c = chosen["covariance"];
    for (const auto& n : c["parameters"])
      record.covariance.names.push_back(n.get<std::string>());
    for (const auto& row : c["matrix"])
      for (const auto& v : row)
        record.covariance.matrix.push_back(v.get<double>());
    record.covariance.note = c.value("note", std::string());
  }
  record.source = source;
  auto j = rheology::to_json(record);
  nlohmann::ordered_json others = nlohmann::ordered_json::object();
  for (const auto& [name, law_json] : report.json["laws"].items())
  {
    nlohmann::ordered_json s;
    for (const char* k : {"status", "parameters", "standard_errors", "covariance", "rmse", "r2", "n_points"})
      if (law_json.contains(k))
        s[k] = law_json[k];
    others[name] = s;
  }
  if (chosen.contains("inertial_part"))
    j["inertial_part"] = chosen["inertial_part"];
  j["other_laws"] = others;
  return j;
}
}  // namespace viscol::calibration
