#include "coupling/collapse/metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace viscol
{
namespace
{
constexpr double pi = 3.141592653589793238462643383279502884;

void check_profile(const SurfaceProfile& p)
{
  if (p.x.size() != p.h.size())
    throw std::invalid_argument("SurfaceProfile: x and h differ in length (" +
                                std::to_string(p.x.size()) + " vs " + std::to_string(p.h.size()) + ")");
  for (std::size_t i = 1; i < p.x.size(); ++i)
    if (!(p.x[i] > p.x[i - 1]))
      throw std::invalid_argument("SurfaceProfile: x must be strictly ascending (sample " +
                                  std::to_string(i) + ")");
}

/// Least-squares line h = a + b x through (x_i, h_i), i in [first, last]: slope b and R^2.
struct LineFit
{
  double slope = 0, r2 = 0;
  int points = 0;
  double x_min = 0, x_max = 0;
};

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& h,
                 const std::vector<std::size_t>& index)
{
  LineFit f;
  f.points = static_cast<int>(index.size());
  if (index.size() < 2)
    return f;
  // Centred sums (numerically safer than raw moments).
  double xm = 0, hm = 0;
  for (const std::size_t i : index)
  {
    xm += x[i];
    hm += h[i];
  }
  xm /= index.size();
  hm /= index.size();
  double sxx = 0, sxh = 0, shh = 0;
  for (const std::size_t i : index)
  {
    sxx += (x[i] - xm) * (x[i] - xm);
    sxh += (x[i] - xm) * (h[i] - hm);
    shh += (h[i] - hm) * (h[i] - hm);
  }
  f.x_min = x[index.front()];
  f.x_max = x[index.back()];
  if (sxx <= 0)
    return f;
  f.slope = sxh / sxx;
  f.r2 = shh > 0 ? (sxh * sxh) / (sxx * shh) : 1.0;
  return f;
}
}  // namespace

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

double front_position(const SurfaceProfile& p, double threshold)
{
  check_profile(p);
  const std::size_t n = p.h.size();
  if (n == 0)
    return 0;
  // Largest sample index with h >= threshold.
  std::size_t i = n;
  while (i > 0 && !(p.h[i - 1] >= threshold))
    --i;
  if (i == 0)
    return p.x.front();  // nothing reaches the threshold: no deposit beyond the first sample
  const std::size_t k = i - 1;
  if (k + 1 == n)
    return p.x.back();  // the deposit reaches the end of the sampled domain
  // h[k] >= threshold > h[k+1]: linear interpolation of the crossing.
  const double dh = p.h[k] - p.h[k + 1];
  const double s = dh > 0 ? (p.h[k] - threshold) / dh : 0.0;
  return p.x[k] + s * (p.x[k + 1] - p.x[k]);
}

double profile_volume(const SurfaceProfile& p)
{
  check_profile(p);
  double v = 0;
  for (std::size_t i = 1; i < p.x.size(); ++i)
    v += 0.5 * (p.h[i] + p.h[i - 1]) * (p.x[i] - p.x[i - 1]);
  return v;
}

CollapseMetrics measure_collapse(const ColumnGeometry& column,
                                 const std::vector<SurfaceProfile>& history,
                                 const MetricsSettings& settings)
{
  if (history.empty())
    throw std::invalid_argument("measure_collapse: empty profile history");
  CollapseMetrics m;
  m.times.reserve(history.size());
  m.front.reserve(history.size());
  m.volume.reserve(history.size());
  for (const SurfaceProfile& p : history)
  {
    m.times.push_back(p.time);
    m.front.push_back(front_position(p, settings.front_threshold));
    m.volume.push_back(profile_volume(p));
  }
  const double v0 = m.volume.front();
  for (const double v : m.volume)
    m.max_volume_error = std::max(m.max_volume_error, v0 > 0 ? std::abs(v - v0) / v0 : 0.0);

  const SurfaceProfile& last = history.back();
  m.final_profile = last;
  m.runout = m.front.back();
  m.relative_runout = (m.runout - column.length) / column.length;
  if (last.h.empty())
    return m;
  for (std::size_t k = 0; k < m.extent.size(); ++k)
    m.extent[k] = front_position(last, CollapseMetrics::extent_fractions[k] * column.height);

  // H_inf and the right-most sample where it is reached (the top of the descending flank).
  std::size_t i_top = 0;
  for (std::size_t i = 0; i < last.h.size(); ++i)
    if (last.h[i] >= last.h[i_top])
      i_top = i;
  m.final_height = last.h[i_top];

  // Repose fit: samples on the flank from the top to the front inside the height window.
  const double lo = settings.window_low * m.final_height, hi = settings.window_high * m.final_height;
  std::vector<std::size_t> index;
  for (std::size_t i = i_top; i < last.h.size() && last.x[i] <= m.runout; ++i)
    if (last.h[i] >= lo && last.h[i] <= hi)
      index.push_back(i);
  const LineFit fit = fit_line(last.x, last.h, index);
  m.repose_fit_points = fit.points;
  m.repose_fit_r2 = fit.r2;
  m.repose_fit_x_min = fit.x_min;
  m.repose_fit_x_max = fit.x_max;
  m.repose_angle_deg = fit.points >= 2 ? std::atan(-fit.slope) * 180.0 / pi : 0.0;
  return m;
}

nlohmann::ordered_json CollapseMetrics::to_json() const
{
  nlohmann::ordered_json j;
  j["runout_m"] = runout;
  j["relative_runout"] = relative_runout;
  j["final_height_m"] = final_height;
  j["repose_angle_deg"] = repose_angle_deg;
  j["repose_fit"] = {{"r2", repose_fit_r2},
                     {"x_min_m", repose_fit_x_min},
                     {"x_max_m", repose_fit_x_max},
                     {"points", repose_fit_points}};
  j["max_volume_error"] = max_volume_error;
  j["deposit_extent"] = {{"h_over_H0", extent_fractions}, {"x_m", extent}};
  j["front"] = {{"time_s", times}, {"x_f_m", front}};
  j["volume_m2"] = volume;
  j["final_profile"] = {{"time_s", final_profile.time}, {"x_m", final_profile.x}, {"h_m", final_profile.h}};
  return j;
}

}  // namespace viscol
