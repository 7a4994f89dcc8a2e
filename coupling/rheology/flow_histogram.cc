#include "coupling/rheology/flow_histogram.h"

#include "coupling/common/parameters.h"

#include <vector>

namespace viscol::rheology
{
double FlowHistogram::total() const
{
  double s = 0;
  for (const double m : measure)
    s += m;
  return s;
}

void FlowHistogram::add(const FlowHistogram& o)
{
  for (std::size_t k = 0; k < measure.size(); ++k)
    measure[k] += o.measure[k];
}

void FlowHistogram::add_scaled(const FlowHistogram& o, double factor)
{
  for (std::size_t k = 0; k < measure.size(); ++k)
    measure[k] += factor * o.measure[k];
}

nlohmann::ordered_json FlowHistogram::to_json(const std::string& measure_unit) const
{
  using J = nlohmann::ordered_json;
  J j;
  j["bins_per_decade"] = flow_bins_per_decade;
  j["log10_min"] = flow_log10_min;
  j["log10_max"] = flow_log10_max;
  j["classes"] = "on each axis: 0: I = 0; 1: 0 < I < first edge; 2 .. " +
                 std::to_string(n_flow_log_bins + 1) + ": the log bins [edges[k-2], edges[k-1]); " +
                 std::to_string(flow_class_over) + ": I >= last edge";
  std::vector<double> edges(n_flow_log_bins + 1);
  for (int k = 0; k <= n_flow_log_bins; ++k)
    edges[k] = flow_edge(k);
  j["Ic_edges"] = edges;
  j["Iv_edges"] = edges;
  J rows = J::array();
  for (int i = 0; i < n_flow_classes; ++i)
    rows.push_back(std::vector<double>(measure.begin() + i * n_flow_classes,
                                       measure.begin() + (i + 1) * n_flow_classes));
  j["measure"] = rows;
  j["layout"] = "measure[i][j]: I_c class i, I_v class j";
  j["measure_unit"] = measure_unit;
  return j;
}

FlowHistogram FlowHistogram::from_json(const nlohmann::json& j, const std::string& origin)
{
  const std::string where = origin + ": joint_histogram: ";
  const auto integer = [&](const char* key, int expected) {
    if (!j.is_object() || !j.contains(key) || !j.at(key).is_number_integer() ||
        j.at(key).get<int>() != expected)
      throw InputError(where + key + ": must be " + std::to_string(expected) +
                       " (the layout this build reads)");
  };
  integer("bins_per_decade", flow_bins_per_decade);
  integer("log10_min", flow_log10_min);
  integer("log10_max", flow_log10_max);
  const auto& rows = j.contains("measure") ? j.at("measure") : nlohmann::json();
  if (!rows.is_array() || rows.size() != std::size_t(n_flow_classes))
    throw InputError(where + "measure: must be " + std::to_string(n_flow_classes) + " rows of " +
                     std::to_string(n_flow_classes) + " numbers");
  FlowHistogram h;
  for (int i = 0; i < n_flow_classes; ++i)
  {
    const auto& row = rows.at(i);
    if (!row.is_array() || row.size() != std::size_t(n_flow_classes))
      throw InputError(where + "measure: row " + std::to_string(i) + " must hold " +
                       std::to_string(n_flow_classes) + " numbers");
    for (int k = 0; k < n_flow_classes; ++k)
    {
      const auto& v = row.at(k);
      if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0)
        throw InputError(where + "measure: row " + std::to_string(i) + ", entry " +
                         std::to_string(k) + " must be a finite number >= 0");
      h.at(i, k) = v.get<double>();
    }
  }
  return h;
}

}  // namespace viscol::rheology
