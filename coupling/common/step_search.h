#pragma once
// The largest stable time step of a solver (`viscol bench --target stability`): a probe
// runs the solver at a step ratio r (the step over the solver's estimate or default rule) for a
// fixed physical duration and returns whether it finished without the solver's blow-up detection
// firing, with the quantities it measured. A ratio is stable when the run finished AND every
// quantity lies within its tolerance of the answer at a small reference ratio (a step that runs
// but gives a wrong answer is not stable).
//
// Search: the reference ratio first, then the start ratio multiplied by `growth` until a probe
// fails (or max_ratio passes), then geometric bisection of the last bracket [stable, unstable]
// until its width is below `resolution` (relative). It assumes one transition: every trial is
// kept (StepSearchResult::trials) so that a non-monotone case shows in the output.

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace viscol
{
/// One run of the solver at one ratio.
struct StepProbe
{
  bool finished = false;       // false: the solver's blow-up detection fired (or it threw)
  std::string failure;         // the solver's message when not finished
  std::vector<double> values;  // measured quantities, in the order of the tolerances
  double seconds = 0;          // wall time of the run
};

/// |value - reference| <= max(relative |reference|, absolute).
struct StepTolerance
{
  std::string name;
  double relative = 0, absolute = 0;
};

struct StepSearchSettings
{
  double reference_ratio = 0.05;  // the small-step answer
  double start_ratio = 0.2;       // first probe of the bracketing
  double max_ratio = 1000;        // stop bracketing here (reported as "none up to max")
  double growth = 2;              // bracketing factor
  double resolution = 0.05;       // relative width of the final bracket
};

struct StepTrial
{
  double ratio = 0;
  bool stable = false;
  std::string criterion;  // "" when stable, else "blow-up: ..." | "accuracy: name ..."
  std::vector<double> values;
  double seconds = 0;
};

struct StepSearchResult
{
  std::vector<std::string> names;
  std::vector<double> reference;     // the values at reference_ratio
  double reference_seconds = 0;
  double largest_stable = 0;         // 0: no probed ratio above the reference was stable
  double smallest_unstable = std::numeric_limits<double>::infinity();  // inf: none up to max
  std::string limited_by;            // the criterion that failed at smallest_unstable
  std::vector<StepTrial> trials;     // every probe, in the order run (reference excluded)

  nlohmann::ordered_json to_json() const;
};

/// Classifies one probe against the reference (the criterion string, empty when stable).
std::string step_criterion(const StepProbe& probe, const std::vector<double>& reference,
                           const std::vector<StepTolerance>& tolerances);

/// Runs the search. Throws std::runtime_error when the reference run itself does not finish.
StepSearchResult find_largest_stable_ratio(const std::function<StepProbe(double)>& probe,
                                           const std::vector<StepTolerance>& tolerances,
                                           const StepSearchSettings& settings);

/// "a,b,c" -> numbers; throws InputError("path: ...") for a malformed or empty list.
std::vector<double> parse_number_list(const std::string& text, const std::string& path);
/// "a,b,c" -> words (trimmed, non-empty).
std::vector<std::string> parse_word_list(const std::string& text);

}  // namespace viscol
