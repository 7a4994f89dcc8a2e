#include "coupling/collapse/metrics.h"

namespace viscol
{
void MetricsSettings::declare(Parameters& prm, const std::string& s)
{
  prm.declare(s + "/front_threshold", "1", Pattern::real(0, 100), "d_mean",
              "The front is the largest x where the deposit is at least this thick, in mean "
              "grain diameters");
  prm.declare(s + "/window_low", "0.2", Pattern::real(0, 1), "-",
              "Repose-angle fit window: lowest surface height, as a fraction of H_inf");
  prm.declare(s + "/window_high", "0.8", Pattern::real(0, 1), "-",
              "Repose-angle fit window: highest surface height, as a fraction of H_inf");
  prm.add_check([s](const Parameters& p) {
    if (p.get_double(s + "/window_low") >= p.get_double(s + "/window_high"))
      throw InputError(s + "/window_high: must exceed " + s + "/window_low");
  });
}

MetricsSettings MetricsSettings::parse(const Parameters& prm, double d_mean, const std::string& s)
{
  MetricsSettings m;
  m.front_threshold = prm.get_double(s + "/front_threshold") * d_mean;
  m.window_low = prm.get_double(s + "/window_low");
  m.window_high = prm.get_double(s + "/window_high");
  return m;
}

// measure_collapse, front_position, profile_volume, CollapseMetrics::to_json: issue #6.

}  // namespace viscol
