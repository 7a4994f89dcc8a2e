#include "coupling/common/progress.h"

#include <cstdio>
#include <unistd.h>

namespace viscol
{
Progress::Progress(std::string label_, bool force)
    : label(std::move(label_)), on(force || ::isatty(STDOUT_FILENO)),
      start(std::chrono::steady_clock::now()),
      last_draw(on ? start - std::chrono::seconds(1) : start)
{
}

Progress::~Progress() { finish(); }

double Progress::elapsed() const
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string Progress::line(double fraction, double sim_time, double count,
                           const char* rate_unit, const std::string& detail) const
{
  const double t = elapsed();
  char buf[256];
  int k = fraction >= 0 ? std::snprintf(buf, sizeof buf, "%s %5.1f%%", label.c_str(), 100 * fraction)
                        : std::snprintf(buf, sizeof buf, "%s", label.c_str());
  const auto add = [&](const char* fmt, double v) {
    if (k >= 0 && k < static_cast<int>(sizeof buf))
      k += std::snprintf(buf + k, sizeof buf - k, fmt, v);
  };
  if (sim_time >= 0)
    add("  t=%.4g s", sim_time);
  if (count >= 0 && t > 0)
  {
    add("  %.3g ", count / t);
    if (k >= 0 && k < static_cast<int>(sizeof buf))
      k += std::snprintf(buf + k, sizeof buf - k, "%s/s", rate_unit);
  }
  if (fraction > 1e-6)
    add("  ETA %.0f s", t * (1 - fraction) / fraction);
  std::string out = buf;
  if (!detail.empty())
    out += "  " + detail;
  return out;
}

void Progress::update(double fraction, double sim_time, double count, const char* rate_unit,
                      const std::string& detail)
{
  if (finished)
    return;
  const auto now = std::chrono::steady_clock::now();
  if (!on)
  {
    // Not a terminal (a batch job's log): one plain line a minute, none for short runs.
    if (now - last_draw < std::chrono::seconds(log_interval_s) || fraction >= 1)
      return;
    last_draw = now;
    std::printf("%s  (%.0f s elapsed)\n", line(fraction, sim_time, count, rate_unit, detail).c_str(),
                elapsed());
    std::fflush(stdout);
    return;
  }
  if (now - last_draw < std::chrono::milliseconds(200) && fraction < 1)
    return;
  last_draw = now;
  std::printf("\r%s   ", line(fraction, sim_time, count, rate_unit, detail).c_str());
  std::fflush(stdout);
}

void Progress::finish()
{
  if (on && !finished)
  {
    std::printf("\r%s done in %.1f s%30s\n", label.c_str(), elapsed(), "");
    std::fflush(stdout);
  }
  finished = true;
}

}  // namespace viscol
