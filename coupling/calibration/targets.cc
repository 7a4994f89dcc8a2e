#include "coupling/calibration/targets.h"

#include "coupling/common/parameters.h"
#include "coupling/rheology/range_monitor.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace viscol::calibration
{
using namespace viscol::rheology;

namespace
{
/// Distances are compared with this slack (log10 units), so that a point exactly a factor
/// cover_factor away covers, whatever the rounding of the logarithms.
constexpr double log_slack = 1e-9;

/// log10 of a class's centre: half a bin beyond the span for the under- and overflow classes.
double class_centre(int k)
{
  const double w = 1.0 / flow_bins_per_decade;
  if (k == flow_class_under)
    return flow_log10_min - 0.5 * w;
  if (k == flow_class_over)
    return flow_log10_max + 0.5 * w;
  return flow_log10_min + (k - flow_class_first_log + 0.5) * w;
}
/// The I a class stands for (for the box): 0 for class 0, else its centre.
double class_value(int k) { return k == flow_class_zero ? 0.0 : std::pow(10.0, class_centre(k)); }
bool dry_class(int iv) { return iv == flow_class_zero || iv == flow_class_under; }

bool inside(const ValidityRange& b, double Ic, double Iv)
{
  return Ic >= b.Ic_min && Ic <= b.Ic_max && Iv >= b.Iv_min && Iv <= b.Iv_max;
}

/// A bin with measure and its location on the reach: x = log10 I_c, y = log10 I_v (wet only).
struct Bin
{
  int ic = 0, iv = 0;
  double m = 0, x = 0, y = 0;
  bool dry = false, moved = false, covered = false;
};

struct Location
{
  double x = 0, y = 0;
  bool dry = false;
};

bool covers(const Location& p, const Bin& b, double r)
{
  return p.dry == b.dry && std::abs(p.x - b.x) <= r + log_slack &&
         (b.dry || std::abs(p.y - b.y) <= r + log_slack);
}

/// 2 significant digits: a readable target (a label of the sweep), within 2.5 % of the rule's.
double round2(double v)
{
  const double scale = std::pow(10.0, std::floor(std::log10(v)) - 1);
  return std::round(v / scale) * scale;
}

/// Where a point covers: its measured (I_c, I_v), dry below the dry edge.
Location location_of(const ShearPoint& p)
{
  const bool dry = !(p.I_v >= dry_Iv_edge());
  return {std::log10(p.I_c), dry ? 0.0 : std::log10(p.I_v), dry};
}

/// The cell to run for a target that should measure at `at`: the expected location times the
/// target/measured ratio of the nearest finished cell of the same kind (dry or wet) within
/// rule.correction_reach in I_c and I_v (log distance; ties: the first). Without one the cell
/// runs at the expected location.
void correct(Target& t, const Location& at, const std::vector<ShearPoint>& points, const TargetRule& rule)
{
  t.I_c = t.expected_I_c;
  t.I_v = t.expected_I_v;
  if (!(rule.correction_reach > 1))
    return;
  const double reach = std::log10(rule.correction_reach);
  const ShearPoint* nearest = nullptr;
  double best = 0;
  for (const ShearPoint& p : points)
  {
    if (!(p.I_c > 0 && p.target_I_c > 0) || (!at.dry && !(p.target_I_v > 0)))
      continue;
    const Location l = location_of(p);
    if (l.dry != at.dry)
      continue;
    const double dx = std::abs(l.x - at.x), dy = at.dry ? 0.0 : std::abs(l.y - at.y);
    if (dx > reach + log_slack || dy > reach + log_slack)
      continue;
    const double d2 = dx * dx + dy * dy;
    if (!nearest || d2 < best)
    {
      nearest = &p;
      best = d2;
    }
  }
  if (!nearest)
    return;
  t.corrected = true;
  t.ratio_I_c = nearest->target_I_c / nearest->I_c;
  t.I_c = std::clamp(round2(t.expected_I_c * t.ratio_I_c), 1e-5, rule.Ic_max);
  if (!at.dry)
  {
    t.ratio_I_v = nearest->target_I_v / nearest->I_v;
    t.I_v = std::clamp(round2(t.expected_I_v * t.ratio_I_v), dry_Iv_edge(), rule.Iv_max);
  }
}
}  // namespace

void TargetRule::validate() const
{
  if (!(cover_factor > 1) || !(Ic_min > 0) || !(Ic_max > Ic_min) || !(Iv_max > dry_Iv_edge()) ||
      !(min_fraction >= 0 && min_fraction < 1) || !(correction_reach == 0 || correction_reach > 1))
    throw std::invalid_argument("TargetRule: needs cover_factor > 1, 0 < Ic_min < Ic_max, "
                                "Iv_max > 1e-7, 0 <= min_fraction < 1, correction_reach 0 or > 1");
}

TargetChoice choose_targets(const FlowHistogram& h, const std::vector<ShearPoint>& points,
                            const ValidityRange& box, int budget, const TargetRule& rule)
{
  rule.validate();
  const double r = std::log10(rule.cover_factor);
  const double x_lo = std::log10(rule.Ic_min), x_hi = std::log10(rule.Ic_max);
  const double y_lo = std::log10(dry_Iv_edge()), y_hi = std::log10(rule.Iv_max);
  const bool calibrated = is_calibrated(box);
  ValidityRange grown = box;

  TargetChoice c;
  std::vector<Bin> bins;  // the bins with measure, in (I_c class, I_v class) order
  for (int ic = 0; ic < n_flow_classes; ++ic)
    for (int iv = 0; iv < n_flow_classes; ++iv)
    {
      const double m = h.at(ic, iv);
      if (!(m > 0))
        continue;
      c.flowing += m;
      if (calibrated && !inside(box, class_value(ic), dry_class(iv) ? 0.0 : class_value(iv)))
        c.outside_box_before += m;
      if (ic == flow_class_zero)
      {
        c.not_targetable += m;
        continue;
      }
      Bin b{ic, iv, m};
      b.dry = dry_class(iv);
      const double x = class_centre(ic), y = b.dry ? 0.0 : class_centre(iv);
      b.x = std::clamp(x, x_lo, x_hi);
      b.y = b.dry ? 0.0 : std::clamp(y, y_lo, y_hi);
      b.moved = b.x != x || b.y != y;
      if (b.moved)
        c.beyond_reach += m;
      bins.push_back(b);
    }

  for (const ShearPoint& p : points)
  {
    if (!(p.I_c > 0))
      continue;
    const Location l = location_of(p);
    for (Bin& b : bins)
      b.covered = b.covered || covers(l, b, r);
  }
  const auto uncovered = [&] {
    double u = 0;
    for (const Bin& b : bins)
      u += b.covered ? 0.0 : b.m;
    return u;
  };
  c.uncovered_before = uncovered() + c.not_targetable;

  while (static_cast<int>(c.targets.size()) < budget)
  {
    // The uncovered bin whose neighbourhood holds the most uncovered measure; ties: first index.
    int best = -1;
    double best_gain = 0;
    for (std::size_t i = 0; i < bins.size(); ++i)
    {
      if (bins[i].covered)
        continue;
      const Location at{bins[i].x, bins[i].y, bins[i].dry};
      double gain = 0;
      for (const Bin& o : bins)
        gain += !o.covered && covers(at, o, r) ? o.m : 0.0;
      if (gain > best_gain)
      {
        best_gain = gain;
        best = static_cast<int>(i);
      }
    }
    if (best < 0 || best_gain < rule.min_fraction * c.flowing)
      break;
    // The target: the measure-weighted mean location of that neighbourhood's uncovered bins.
    const Bin& b = bins[best];
    const Location at{b.x, b.y, b.dry};
    double w = 0, x = 0, y = 0;
    for (const Bin& o : bins)
      if (!o.covered && covers(at, o, r))
      {
        w += o.m;
        x += o.m * o.x;
        y += o.m * o.y;
      }
    Target t;
    t.expected_I_c = std::clamp(round2(std::pow(10.0, x / w)), rule.Ic_min, rule.Ic_max);
    t.expected_I_v =
        b.dry ? 0.0 : std::clamp(round2(std::pow(10.0, y / w)), dry_Iv_edge(), rule.Iv_max);
    const Location placed{std::log10(t.expected_I_c), b.dry ? 0.0 : std::log10(t.expected_I_v),
                          b.dry};
    correct(t, placed, points, rule);
    bins[best].covered = true;  // served, even where rounding moved the target off it
    t.measure = b.m;
    for (std::size_t i = 0; i < bins.size(); ++i)
      if (!bins[i].covered && covers(placed, bins[i], r))
      {
        bins[i].covered = true;
        t.measure += bins[i].m;
      }
    c.targets.push_back(t);
    grown.Ic_min = std::min(grown.Ic_min, t.expected_I_c);
    grown.Ic_max = std::max(grown.Ic_max, t.expected_I_c);
    grown.Iv_min = std::min(grown.Iv_min, t.expected_I_v);
    grown.Iv_max = std::max(grown.Iv_max, t.expected_I_v);
  }
  c.uncovered_after = uncovered() + c.not_targetable;

  if (calibrated)
    for (int ic = 0; ic < n_flow_classes; ++ic)
      for (int iv = 0; iv < n_flow_classes; ++iv)
      {
        const double m = h.at(ic, iv);
        if (m > 0 && !inside(grown, class_value(ic), dry_class(iv) ? 0.0 : class_value(iv)))
          c.outside_box_after += m;
      }
  return c;
}

FlowRun read_flow_run(const std::string& run_dir)
{
  FlowRun run;
  run.summary_file = (std::filesystem::path(run_dir) / "summary.json").string();
  std::ifstream in(run.summary_file);
  if (!in)
    throw InputError(run.summary_file + ": cannot be read (a continuum collapse's output folder?)");
  nlohmann::json j;
  try
  {
    j = nlohmann::json::parse(in);
  }
  catch (const std::exception&)
  {
    throw InputError(run.summary_file + ": not valid JSON");
  }
  const nlohmann::json* r = nullptr;
  if (j.is_object() && j.contains("results") && j["results"].is_object() &&
      j["results"].contains("rheology_range"))
    r = &j["results"]["rheology_range"];
  if (!r || !r->is_object() || !r->contains("joint_histogram"))
    throw InputError(run.summary_file + ": results/rheology_range/joint_histogram: missing (not a "
                     "continuum collapse, or written by an older build)");
  run.histogram = FlowHistogram::from_json(r->at("joint_histogram"), run.summary_file);
  if (r->value("calibrated", false) && r->contains("validity"))
  {
    const auto& v = r->at("validity");
    const auto bound = [&](const char* key, double unbounded_value) {
      return v.contains(key) && v[key].is_number() ? v[key].get<double>() : unbounded_value;
    };
    run.box = {bound("Ic_min", 0), bound("Ic_max", 1e30), bound("Iv_min", 0), bound("Iv_max", 1e30)};
  }
  return run;
}

FlowHistogram combine_normalised(const std::vector<FlowHistogram>& runs)
{
  FlowHistogram sum;
  for (const FlowHistogram& h : runs)
  {
    const double t = h.total();
    if (t > 0)
      sum.add_scaled(h, 1.0 / t);
  }
  return sum;
}

nlohmann::ordered_json TargetChoice::to_json() const
{
  using J = nlohmann::ordered_json;
  const auto f = [&](double m) { return flowing > 0 ? m / flowing : 0.0; };
  J list = J::array();
  for (const Target& t : targets)
    list.push_back({{"I_c", t.I_c},
                    {"I_v", t.I_v},
                    {"St", t.I_v > 0 ? J(t.I_c * t.I_c / t.I_v) : J(nullptr)},
                    {"expected_I_c", t.expected_I_c},
                    {"expected_I_v", t.expected_I_v},
                    {"corrected", t.corrected},
                    {"ratio_I_c", t.ratio_I_c},
                    {"ratio_I_v", t.ratio_I_v},
                    {"fraction_covered", f(t.measure)}});
  return {{"targets", list},
          {"flowing_measure", flowing},
          {"fraction_uncovered_before", f(uncovered_before)},
          {"fraction_uncovered_after", f(uncovered_after)},
          {"fraction_beyond_reach", f(beyond_reach)},
          {"fraction_not_targetable", f(not_targetable)},
          {"fraction_outside_box_before", f(outside_box_before)},
          {"fraction_outside_box_after", f(outside_box_after)}};
}

}  // namespace viscol::calibration
