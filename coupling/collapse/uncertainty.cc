#include "coupling/collapse/uncertainty.h"

#include "coupling/common/interrupt.h"
#include "coupling/rheology/law_sampler.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace viscol
{
using Json = nlohmann::ordered_json;

void EnsembleSettings::declare(Parameters& prm, const std::string& s)
{
  prm.declare(s + "/ensemble_size", "32", Pattern::integer(0, 10000), "-",
              "Calibration uncertainty (depth-averaged model): after the run, this many laws drawn "
              "from the fitted parameters' covariance in collapse/rheology, each collapsed with the "
              "same settings, give runout, H_inf and repose angle a 68 % band (16th-84th "
              "percentile) in results/uncertainty; 0: off. Not run by the 2-D and DEM models "
              "(docs/closed_loop.md)");
  prm.declare(s + "/ensemble_seed", "1", Pattern::integer(0, 2147483647), "-",
              "Seed of the calibration ensemble's draws: the same seed gives the same laws");
}

EnsembleSettings EnsembleSettings::parse(const Parameters& prm, const std::string& s)
{
  EnsembleSettings e;
  e.size = static_cast<int>(prm.get_integer(s + "/ensemble_size"));
  e.seed = static_cast<std::uint64_t>(prm.get_integer(s + "/ensemble_seed"));
  return e;
}

double quantile(std::vector<double> values, double q)
{
  if (values.empty())
    return std::nan("");
  std::sort(values.begin(), values.end());
  const double at = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(at));
  if (i + 1 >= values.size())
    return values.back();
  const double w = at - static_cast<double>(i);
  return (1 - w) * values[i] + w * values[i + 1];
}

Band band_68(const std::vector<double>& values, double nominal)
{
  Band b;
  b.value = nominal;
  b.n = values.size();
  if (values.empty())
  {
    b.mean = b.low = b.high = b.min = b.max = std::nan("");
    return b;
  }
  double sum = 0;
  for (const double v : values)
    sum += v;
  b.mean = sum / static_cast<double>(values.size());
  b.low = quantile(values, band_low_quantile);
  b.high = quantile(values, band_high_quantile);
  b.min = *std::min_element(values.begin(), values.end());
  b.max = *std::max_element(values.begin(), values.end());
  return b;
}

Json Band::to_json() const
{
  return {{"value", value}, {"mean", mean}, {"low", low}, {"high", high}, {"min", min}, {"max", max}};
}

Json not_estimated(const std::string& reason)
{
  return {{"method", "not estimated"}, {"reason", reason}};
}

Json calibration_ensemble(const rheology::RheologyRecord& record, const CollapseMetrics& nominal,
                          const EnsembleSettings& settings, const MemberRun& run, std::string* line)
{
  const auto say = [&](const std::string& text) {
    if (line)
      *line = "calibration ensemble: " + text;
  };
  if (settings.size <= 0)
  {
    say("off (collapse/ensemble_size = 0)");
    return not_estimated("collapse/ensemble_size = 0");
  }
  const auto start = std::chrono::steady_clock::now();
  const rheology::LawEnsemble ensemble = rheology::draw_laws(record, settings.size, settings.seed);
  if (ensemble.distribution.empty())
  {
    const std::string why = "the law has no parameter errors (no covariance, no errors in its rheology.json)";
    say("not run: " + why);
    return not_estimated(why);
  }
  std::vector<double> runout, height, angle;
  Json member_parameters = Json::array();
  long n_failed = 0, n_not_at_rest = 0;
  std::string first_failure;
  for (std::size_t i = 0; i < ensemble.members.size(); ++i)
  {
    MemberResult r;
    try
    {
      r = run(ensemble.members[i].law);
    }
    catch (const Interrupted&)
    {
      throw;
    }
    catch (const std::exception& e)
    {
      if (n_failed++ == 0)
        first_failure = e.what();
      continue;
    }
    runout.push_back(r.metrics.runout);
    height.push_back(r.metrics.final_height);
    angle.push_back(r.metrics.repose_angle_deg);
    n_not_at_rest += r.at_rest ? 0 : 1;
    member_parameters.push_back(ensemble.draws[i]);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  Json rejected = Json::object();
  for (const auto& [why, count] : ensemble.rejected_because)
    rejected[why] = count;
  Json draw = {{"distribution", ensemble.distribution.source == "covariance"
                                    ? "multivariate normal with the covariance of collapse/rheology"
                                    : "independent normals with the errors of collapse/rheology (it "
                                      "has no covariance)"},
               {"parameters", ensemble.distribution.names},
               {"mean", ensemble.distribution.mean},
               {"factorisation", ensemble.factorisation},
               {"seed", settings.seed},
               {"n_requested", settings.size},
               {"n_draws", ensemble.n_draws},
               {"n_rejected", ensemble.n_rejected},
               {"rejected_because", rejected}};
  if (runout.size() < 2)
  {
    std::ostringstream why;
    why << runout.size() << " member(s) ran (" << ensemble.members.size() << " laws accepted of "
        << ensemble.n_draws << " draws, " << n_failed << " run(s) failed"
        << (first_failure.empty() ? "" : ": " + first_failure) << "): too few for a band";
    say("not estimated: " + why.str());
    Json j = not_estimated(why.str());
    j["draw"] = draw;
    return j;
  }
  const Band b_runout = band_68(runout, nominal.runout), b_height = band_68(height, nominal.final_height),
             b_angle = band_68(angle, nominal.repose_angle_deg);
  Json j;
  j["method"] = "calibration ensemble";
  j["description"] =
      "laws drawn from the fitted parameters' distribution (draw), each collapsed by the same solver "
      "and settings; band: 16th-84th percentile of the members (low, high); value: the fitted law's "
      "run; rejected draws (no law) are not replaced by clamped ones";
  j["n"] = runout.size();
  j["runout_m"] = b_runout.to_json();
  j["final_height_m"] = b_height.to_json();
  j["repose_angle_deg"] = b_angle.to_json();
  j["draw"] = draw;
  j["n_failed"] = n_failed;
  if (!first_failure.empty())
    j["first_failure"] = first_failure;
  j["n_not_at_rest"] = n_not_at_rest;
  j["wall_time_s"] = wall;
  j["members"] = {{"parameters", member_parameters},
                  {"runout_m", runout},
                  {"final_height_m", height},
                  {"repose_angle_deg", angle}};
  std::ostringstream s;
  s << std::setprecision(4) << runout.size() << " laws (" << ensemble.distribution.source << ", seed "
    << settings.seed << "; " << ensemble.n_rejected << " of " << ensemble.n_draws << " draws rejected, "
    << n_failed << " failed, " << n_not_at_rest << " not at rest) in " << std::setprecision(3) << wall
    << " s: 68 % band runout [" << std::setprecision(4) << b_runout.low << ", " << b_runout.high
    << "] m (value " << b_runout.value << "), H_inf [" << b_height.low << ", " << b_height.high
    << "] m, repose [" << b_angle.low << ", " << b_angle.high << "] deg (value " << b_angle.value << ")";
  say(s.str());
  return j;
}

}  // namespace viscol
