#pragma once
// How many OpenMP threads run the DEM step: the team, or one thread when the team is slower.
//
// The step's work is split into a fixed number of partitions (the team size T: rows of the pair
// loop, force buffers), whatever the number of threads that run them; a thread runs partitions
// tid, tid + active, ... So the forces, and the trajectory, are the same bit for bit for any
// active count (simulation.h), and the count may change from one step to the next.
//
// Why: the threads of a step meet at ~6 barriers. When another process starts on the cores
// during a run, a team of T threads on T cores is descheduled in turns and every barrier waits
// for the thread that is not running; a two-thread step then takes longer than a one-thread step
// (with spinning waits 5-10 times longer). The governor times the step in windows of wall-clock
// time and runs one thread while that is faster:
//   * team mode: each window's time per step is compared with the last one-thread measurement
//     t_1; slower than t_1 switches to one thread. t_1 is re-measured every `remeasure_windows`
//     team windows (one window at one thread: ~1/remeasure_windows/2 of the time when idle).
//   * one-thread mode: each window updates t_1; the team is tried for one window after
//     `probe_windows` windows, doubled after each failed try up to `max_probe_windows` (the
//     cost of trying the team on a loaded machine stays below ~1/max_probe_windows); a team
//     window faster than t_1 by `switch_margin` switches back.
// The very first window (list build, caches) is not used.

#include <cstddef>
#include <utility>

namespace viscol::dem
{
/// Rows [begin, end) of partition `part` of `n` rows in `parts` partitions: the split of
/// OpenMP's schedule(static) (the first n % parts partitions one row longer).
inline std::pair<std::size_t, std::size_t> static_partition(std::size_t n, int parts, int part)
{
  const std::size_t P = static_cast<std::size_t>(parts), k = static_cast<std::size_t>(part);
  std::size_t q = n / P, t = n % P;
  if (k < t)
  {
    t = 0;
    ++q;
  }
  const std::size_t begin = q * k + t;
  return {begin, begin + q};
}

class ThreadGovernor
{
public:
  struct Settings
  {
    double window_seconds = 0.02;  // s, shortest timing window
    long remeasure_windows = 100;  // team windows between one-thread measurements
    long probe_windows = 4;        // one-thread windows before the first try of the team
    long max_probe_windows = 64;   // ... and the most between tries
    double switch_margin = 0.05;   // -, the team must beat t_1 by this fraction to come back
  };

  ThreadGovernor() = default;
  /// team: the partition count (>= 1). enabled = false: always the team.
  ThreadGovernor(int team, bool enabled, Settings settings);
  ThreadGovernor(int team, bool enabled) : ThreadGovernor(team, enabled, Settings{}) {}

  /// Threads to run the next step with.
  int threads() const { return active; }
  /// After each step: the wall-clock time now (s, any fixed origin).
  void step_done(double now);

  long steps_on_one_thread() const { return steps_one; }
  long steps_on_team() const { return steps_team; }
  long switches() const { return n_switches; }
  /// The last one-thread and team times per step (s; 0 before the first measurement).
  double one_thread_step_seconds() const { return t_one; }
  double team_step_seconds() const { return t_team; }

private:
  void begin_window(int threads, double now);

  Settings cfg;
  int team = 1;
  bool enabled = false;
  int active = 1;
  bool started = false;   // the window clock has its origin
  bool warmed = false;    // the first window is over
  double window_start = 0;
  long window_steps = 0;
  double t_one = 0, t_team = 0;
  long team_windows = 0;  // team windows since the last one-thread measurement
  long one_windows = 0;   // one-thread windows since the last try of the team
  long probe_after = 4;
  bool probing_team = false;   // this team window is a try from one-thread mode
  bool measuring_one = false;  // this one-thread window is a measurement from team mode
  long steps_one = 0, steps_team = 0, n_switches = 0;
};
}  // namespace viscol::dem
