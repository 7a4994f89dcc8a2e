#pragma once
// The target rule: where the next shear cells go, chosen from the flow histograms of continuum
// collapses (rheology::FlowHistogram) so that they cover the largest flowing measure that no
// measured point covers yet. Greedy, deterministic, documented in docs/closed_loop.md.

#include "coupling/rheology/flow_histogram.h"
#include "coupling/rheology/rheology_law.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace viscol::calibration
{
struct TargetRule
{
  double cover_factor = 2;    // a point covers the bins within this factor in I_c and in I_v
  double Ic_min = 1e-3;       // the reach: smallest I_c of a target (cost grows as 1/I_c)
  double Ic_max = 1;          // largest I_c (above ~1 the cell is a granular gas)
  double Iv_max = 1;          // largest I_v of a wet target (the smallest is the dry edge, 1e-7)
  double min_fraction = 1e-3; // no target for a gain below this fraction of the flowing measure
  // Target correction: a new cell's target is the location it should measure, times the
  // target/measured ratio of the nearest finished cell within this factor in I_c and in I_v
  // (cells measure a bulk I_c, I_v that differ from their wall-speed targets); 0: none.
  double correction_reach = 4;

  /// Throws std::invalid_argument for an inconsistent rule (the parameters' bounds prevent it).
  void validate() const;
};

/// I_v below this is the dry row: a dry cell (I_v = 0) serves it.
inline double dry_Iv_edge() { return rheology::flow_edge(0); }

/// A point that covers flow at (I_c, I_v): a finished cell's measured values (with the target it
/// was run at, target_I_c > 0), a measured point without its target, or a nominal target not
/// yet run (I_c, I_v the target itself). I_v < dry_Iv_edge() is dry.
struct ShearPoint
{
  double I_c = 0, I_v = 0;
  double target_I_c = 0, target_I_v = 0;  // 0: unknown (not a finished cell of the sweep)
};

struct Target
{
  double I_c = 0, I_v = 0;                    // what the cell is run at; I_v = 0: a dry cell
  double expected_I_c = 0, expected_I_v = 0;  // where it should measure (the flow it covers)
  double ratio_I_c = 1, ratio_I_v = 1;        // target / measured of the cell it was corrected by
  bool corrected = false;
  double measure = 0;                         // the flowing measure it newly covers
};

struct TargetChoice
{
  std::vector<Target> targets;   // in the order chosen
  double flowing = 0;            // the histogram's total
  double uncovered_before = 0;   // not covered by the existing points
  double uncovered_after = 0;    // ... nor by the targets
  double beyond_reach = 0;       // in bins whose location was moved onto the reach
  double not_targetable = 0;     // I_c class 0 (I_c = 0): no location
  double outside_box_before = 0; // outside `box` (bin centres; 0 for an uncalibrated box)
  double outside_box_after = 0;  // outside `box` grown to hold the targets

  /// For summary.json: targets with St = I_c^2 / I_v (null when dry), fractions of `flowing`.
  nlohmann::ordered_json to_json() const;
};

/// Up to `budget` targets for histogram `h` (any measure unit), given the points measured so far
/// and the calibrated box of the law the runs used (see docs/closed_loop.md for the rule).
TargetChoice choose_targets(const rheology::FlowHistogram& h, const std::vector<ShearPoint>& points,
                            const rheology::ValidityRange& box, int budget,
                            const TargetRule& rule = {});

/// What a continuum collapse's summary.json says about its flow: the joint histogram and the box
/// of the law it ran on (unbounded when it had none).
struct FlowRun
{
  std::string summary_file;
  rheology::FlowHistogram histogram;
  rheology::ValidityRange box{0, 1e30, 0, 1e30};
};
/// Reads RUN_DIR/summary.json (results/rheology_range); throws InputError("<file>: why") when it
/// is missing, unreadable, or holds no joint histogram of this layout.
FlowRun read_flow_run(const std::string& run_dir);

/// The sum of the histograms, each divided by its own total (empty ones are skipped): every run
/// counts equally, whatever its duration or its measure's definition.
rheology::FlowHistogram combine_normalised(const std::vector<rheology::FlowHistogram>& runs);

}  // namespace viscol::calibration
