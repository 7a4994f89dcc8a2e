#pragma once
// How much of a continuum flow leaves the calibrated (I_c, I_v) range of its rheology.
//
// The law of rheology.json is fitted to shear-cell data that cover a box
// [Ic_min, Ic_max] x [Iv_min, Iv_max] (RheologyLaw::validity()); outside it the law is an
// extrapolation. A continuum solver hands every local state of the flowing material to a
// RangeTally with its measure (the 2-D solver: granular volume c dA dt per quadrature point; the
// depth-averaged solver: h dx dt per cell, both per unit channel width), and the tally sums that
// measure inside and outside the box, by violated bound, with the extreme I_c, I_v met. Only
// flowing material counts (each solver documents its threshold: a deposit at rest has I = 0 and
// would otherwise dominate the measure).
//
// After the run, RangeReport turns the sums into fractions and applies the policy of the shared
// `collapse` section: warn (default), refuse (the run fails, naming the fraction and the bound)
// or ignore. See docs/depth_averaged.md ("rheology.json", "Calibrated range") and docs/mu_i_2d.md.

#include "coupling/rheology/flow_histogram.h"
#include "coupling/rheology/rheology_law.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace viscol
{
class Parameters;
}

namespace viscol::rheology
{
/// The bounds a state (I_c, I_v) can violate (a state may violate one of each pair).
enum RangeBound
{
  Ic_below = 0,
  Ic_above = 1,
  Iv_below = 2,
  Iv_above = 3,
  n_range_bounds = 4
};
const char* bound_name(RangeBound b);  // "I_c < Ic_min", ...

/// Anything at or beyond this is "no bound" (rheology_json's default is 1e30).
constexpr double unbounded_limit = 1e29;
/// true when the range constrains anything (the paper default law has none: Ic, Iv in [0, 1e30]).
bool is_calibrated(const ValidityRange& r);

enum class RangePolicy
{
  warn,    // report the numbers in summary.json; a warning line when the fraction is exceeded
  refuse,  // the run fails (std::runtime_error, exit code 1) when the fraction is exceeded
  ignore   // report the numbers, never warn or fail
};

/// Section `collapse` (shared by the continuum models): out_of_range, out_of_range_fraction.
struct RangeSettings
{
  RangePolicy policy = RangePolicy::warn;
  double max_fraction = 0.05;  // of the flowing measure

  static void declare(Parameters& prm, const std::string& section = "collapse");
  static RangeSettings parse(const Parameters& prm, const std::string& section = "collapse");
};
std::string policy_name(RangePolicy p);

/// Log-spaced bins of I (for the measure-weighted percentiles): 10 per decade over
/// [1e-10, 1e11]; I below (and I = 0) falls in the first bin, above in the last.
constexpr int hist_bins_per_decade = 10;
constexpr int hist_log10_min = -10, hist_log10_max = 11;
constexpr int n_hist_bins = (hist_log10_max - hist_log10_min) * hist_bins_per_decade;
/// The bin of I given l = log10(I) (only read when I > 0).
inline int hist_bin(double I, double l)
{
  if (!(I > 0))
    return 0;
  const double b = (l - hist_log10_min) * hist_bins_per_decade;
  return b <= 0 ? 0 : b >= n_hist_bins ? n_hist_bins - 1 : static_cast<int>(b);
}
inline int hist_bin(double I) { return hist_bin(I, I > 0 ? std::log10(I) : 0.0); }

/// Running sums over one run (one MPI rank; the 2-D solver sums the ranks at the end).
struct RangeTally
{
  ValidityRange range;
  double flowing = 0;                     // measure of confined flowing material
  double outside = 0;                     // ... outside the box (each state once)
  double by_bound[n_range_bounds] = {};  // ... violating each bound
  double unconfined = 0;                  // flowing material with no grain pressure (p <= 0)
  double Ic_min = std::numeric_limits<double>::infinity(), Ic_max = -std::numeric_limits<double>::infinity();
  double Iv_min = std::numeric_limits<double>::infinity(), Iv_max = -std::numeric_limits<double>::infinity();
  long samples = 0;                       // states added (confined)
  double Ic_hist[n_hist_bins] = {}, Iv_hist[n_hist_bins] = {};  // flowing measure per bin
  FlowHistogram joint;                    // flowing measure per (I_c, I_v) class

  RangeTally() = default;
  explicit RangeTally(const ValidityRange& r) : range(r) {}

  /// A flowing state with measure `w` (> 0). Branch-light, no allocation: called per point;
  /// one log10 per I serves both histograms.
  void add(double Ic, double Iv, double w)
  {
    const double lc = Ic > 0 ? std::log10(Ic) : 0.0, lv = Iv > 0 ? std::log10(Iv) : 0.0;
    flowing += w;
    ++samples;
    Ic_min = Ic < Ic_min ? Ic : Ic_min;
    Ic_max = Ic > Ic_max ? Ic : Ic_max;
    Iv_min = Iv < Iv_min ? Iv : Iv_min;
    Iv_max = Iv > Iv_max ? Iv : Iv_max;
    Ic_hist[hist_bin(Ic, lc)] += w;
    Iv_hist[hist_bin(Iv, lv)] += w;
    joint.at(flow_class(Ic, lc), flow_class(Iv, lv)) += w;
    const bool b0 = Ic < range.Ic_min, b1 = Ic > range.Ic_max, b2 = Iv < range.Iv_min,
               b3 = Iv > range.Iv_max;
    if (b0 | b1 | b2 | b3)
    {
      outside += w;
      by_bound[Ic_below] += b0 ? w : 0.0;
      by_bound[Ic_above] += b1 ? w : 0.0;
      by_bound[Iv_below] += b2 ? w : 0.0;
      by_bound[Iv_above] += b3 ? w : 0.0;
    }
  }
  /// Flowing material where the grain pressure vanishes (free surface): I_c, I_v undefined.
  void add_unconfined(double w) { unconfined += w; }
  /// Adds another tally over the same range (another rank, another part of the run).
  void merge(const RangeTally& o);
};

/// The tally's sums as JSON for a checkpoint (an empty range's +-inf as null; the validity range
/// itself is not stored: the restarted run has it from its parameters) and back. The reader
/// throws std::exception (nlohmann's or std::runtime_error) for missing entries or arrays of
/// another size; the checkpoint readers turn that into their one-line InputError.
nlohmann::json tally_state(const RangeTally& t);
void restore_tally_state(const nlohmann::json& j, RangeTally& t);

/// The refusal of a run whose flow left the calibrated range (a failed run: exit code 1).
class OutOfCalibratedRange : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// Fractions, extremes and the policy decision of a finished run.
struct RangeReport
{
  RangeTally tally;
  RangeSettings settings;
  std::string weighting;   // what the measure is, e.g. "granular volume x time where |gamma_dot| > 1 1/s"
  std::string measure_unit = "m^2 s";  // per unit channel width
  std::string not_checked; // non-empty: why nothing was checked (e.g. Coulomb friction)

  bool calibrated() const { return not_checked.empty() && is_calibrated(tally.range); }
  /// outside / flowing (0 when nothing flowed).
  double fraction_outside() const;
  double fraction(RangeBound b) const;
  /// The I below which the fraction q of the flowing measure lies (q in [0, 1]; resolution:
  /// one histogram bin, a factor 10^0.1; the upper edge of the bin where q is reached, clipped to
  /// the extremes met). which: 0 I_c, 1 I_v. 0 when nothing flowed.
  double percentile(int which, double q) const;
  /// The bound violated by the largest measure.
  RangeBound worst_bound() const;
  bool exceeded() const { return calibrated() && fraction_outside() > settings.max_fraction; }

  /// The block results/rheology_range of summary.json.
  nlohmann::ordered_json to_json() const;
  /// One line: "rheology range: 12.3 % of the flowing measure outside ... (worst: I_c > Ic_max 10.1 %)".
  std::string line() const;
  /// Applies the policy: throws OutOfCalibratedRange (refuse, exceeded); returns the warning line
  /// to print (warn, exceeded) or "" (nothing to say).
  std::string enforce() const;
};

}  // namespace viscol::rheology
