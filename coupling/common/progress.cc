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

void Progress::update(double fraction, double sim_time, double count, const char* rate_unit)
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
    const double t = elapsed();
    std::printf("%s: %.1f %%", label.c_str(), 100 * fraction);
    if (sim_time >= 0)
      std::printf(", t = %.4g s", sim_time);
    std::printf(", %.0f s elapsed", t);
    if (fraction > 1e-6)
      std::printf(", ETA %.0f s", t * (1 - fraction) / fraction);
    std::printf("\n");
    std::fflush(stdout);
    return;
  }
  if (now - last_draw < std::chrono::milliseconds(200) && fraction < 1)
    return;
  last_draw = now;
  const double t = elapsed();
  std::printf("\r%s %5.1f%%", label.c_str(), 100 * fraction);
  if (sim_time >= 0)
    std::printf("  t=%.4g s", sim_time);
  if (count >= 0 && t > 0)
    std::printf("  %.3g %s/s", count / t, rate_unit);
  if (fraction > 1e-6)
    std::printf("  ETA %.0f s   ", t * (1 - fraction) / fraction);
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
