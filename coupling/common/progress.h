#pragma once
// Progress of a long run on a terminal: fraction done, simulated time, rate and ETA, redrawn at
// most a few times a second. When stdout is not a terminal (a batch job's log, CI), one plain
// line per log_interval_s instead, and nothing for a run shorter than that.

#include <chrono>
#include <string>

namespace viscol
{
class Progress
{
public:
  /// `label` names the run; `force` draws even when stdout is not a terminal (tests).
  explicit Progress(std::string label, bool force = false);
  ~Progress();
  /// fraction in [0, 1] (negative: unknown, no percentage and no ETA); sim_time in s
  /// (negative: not shown); rate_unit e.g. "steps"; `detail` ends the line when not empty.
  void update(double fraction, double sim_time = -1, double count = -1,
              const char* rate_unit = "steps", const std::string& detail = "");
  void finish();
  bool enabled() const { return on; }
  static constexpr int log_interval_s = 60;  // s between the plain lines off a terminal
  /// Seconds since construction.
  double elapsed() const;

private:
  /// "label  25.0%  t=0.5 s  1.2e+03 steps/s  ETA 30 s  detail" (the parts that are known).
  std::string line(double fraction, double sim_time, double count, const char* rate_unit,
                   const std::string& detail) const;
  std::string label;
  bool on;
  bool finished = false;
  std::chrono::steady_clock::time_point start, last_draw;
};

}  // namespace viscol
