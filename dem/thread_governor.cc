#include "dem/thread_governor.h"

#include <algorithm>

namespace viscol::dem
{
ThreadGovernor::ThreadGovernor(int team_size, bool on, Settings settings)
    : cfg(settings), team(std::max(1, team_size)), enabled(on && team_size > 1), active(team),
      probe_after(settings.probe_windows)
{
}

void ThreadGovernor::begin_window(int threads, double now)
{
  active = threads;
  window_start = now;
  window_steps = 0;
}

void ThreadGovernor::step_done(double now)
{
  (active == 1 && team > 1 ? steps_one : steps_team) += 1;
  if (!enabled)
    return;
  if (!started)
  {
    started = true;
    begin_window(active, now);
    return;
  }
  ++window_steps;
  const double elapsed = now - window_start;
  if (elapsed < cfg.window_seconds)
    return;
  const double per_step = elapsed / static_cast<double>(window_steps);

  if (!warmed)  // the first window: set-up costs; then measure one thread once
  {
    warmed = true;
    measuring_one = true;
    begin_window(1, now);
    return;
  }
  if (active == 1)
  {
    t_one = per_step;
    if (measuring_one)  // a measurement from team mode: back to the team
    {
      measuring_one = false;
      team_windows = 0;
      begin_window(team, now);
      return;
    }
    if (++one_windows >= probe_after)  // one-thread mode: try the team for a window
    {
      one_windows = 0;
      probing_team = true;
      begin_window(team, now);
      return;
    }
    begin_window(1, now);
    return;
  }

  t_team = per_step;
  if (probing_team)
  {
    probing_team = false;
    if (per_step < t_one * (1.0 - cfg.switch_margin))  // the team is faster again
    {
      ++n_switches;
      probe_after = cfg.probe_windows;
      team_windows = 0;
      begin_window(team, now);
    }
    else
    {
      probe_after = std::min(2 * probe_after, cfg.max_probe_windows);
      begin_window(1, now);
    }
    return;
  }
  if (t_one > 0 && per_step > t_one)  // the team is slower than one thread: switch
  {
    ++n_switches;
    one_windows = 0;
    probe_after = cfg.probe_windows;
    begin_window(1, now);
    return;
  }
  if (++team_windows >= cfg.remeasure_windows)
  {
    team_windows = 0;
    measuring_one = true;
    begin_window(1, now);
    return;
  }
  begin_window(team, now);
}
}  // namespace viscol::dem
