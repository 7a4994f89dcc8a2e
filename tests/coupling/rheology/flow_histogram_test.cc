// FlowHistogram: the joint (I_c, I_v) classes of the flowing measure, their sums in RangeTally,
// merge, the checkpoint state and the summary.json block read back (docs/closed_loop.md).
#include "coupling/common/parameters.h"
#include "coupling/rheology/flow_histogram.h"
#include "coupling/rheology/range_monitor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace viscol;
using namespace viscol::rheology;

TEST(FlowHistogram, ClassesOfZeroUnderflowLogBinsAndOverflow)
{
  EXPECT_EQ(n_flow_log_bins, 36);
  EXPECT_EQ(n_flow_classes, 39);
  EXPECT_EQ(flow_class(0.0), flow_class_zero);
  EXPECT_EQ(flow_class(-1.0), flow_class_zero);
  EXPECT_EQ(flow_class(std::numeric_limits<double>::quiet_NaN()), flow_class_zero);
  EXPECT_EQ(flow_class(1e-300), flow_class_under);
  EXPECT_EQ(flow_class(9.9e-8), flow_class_under);
  // Exact powers of ten sit on their bin's lower edge.
  EXPECT_EQ(flow_class(1e-7), flow_class_first_log);
  EXPECT_EQ(flow_class(0.01), flow_class_first_log + 20);
  EXPECT_EQ(flow_class(0.0099), flow_class_first_log + 19);
  EXPECT_EQ(flow_class(1.0), flow_class_first_log + 28);
  EXPECT_EQ(flow_class(std::pow(10.0, -1.875)), flow_class_first_log + 20);  // a bin centre
  EXPECT_EQ(flow_class(99.9), flow_class_over - 1);
  EXPECT_EQ(flow_class(100.0), flow_class_over);
  EXPECT_EQ(flow_class(1e10), flow_class_over);
  EXPECT_EQ(flow_class(std::numeric_limits<double>::infinity()), flow_class_over);
  EXPECT_NEAR(flow_edge(0), 1e-7, 1e-22);
  EXPECT_NEAR(flow_edge(4), 1e-6, 1e-21);
  EXPECT_NEAR(flow_edge(n_flow_log_bins), 100.0, 1e-13);
}

TEST(FlowHistogram, TallySumsTheFlowingMeasureByClassAndMerges)
{
  const ValidityRange box{0.01, 0.5, 0, 0.1};
  RangeTally a(box), b(box);
  a.add(0.05, 0.0, 1.5);    // dry: I_v class 0
  a.add(0.05, 0.02, 2.0);
  b.add(0.05, 0.02, 0.5);   // the same class from another rank
  b.add(1e-9, 500.0, 0.25); // underflow in I_c, overflow in I_v
  b.add_unconfined(4.0);    // no I_c, I_v: not in the histogram
  const int c05 = flow_class(0.05), c02 = flow_class(0.02);
  EXPECT_DOUBLE_EQ(a.joint.at(c05, flow_class_zero), 1.5);
  EXPECT_DOUBLE_EQ(a.joint.at(c05, c02), 2.0);
  EXPECT_DOUBLE_EQ(a.joint.total(), a.flowing);
  a.merge(b);
  EXPECT_DOUBLE_EQ(a.joint.at(c05, c02), 2.5);
  EXPECT_DOUBLE_EQ(a.joint.at(flow_class_under, flow_class_over), 0.25);
  EXPECT_DOUBLE_EQ(a.joint.total(), a.flowing);
  EXPECT_DOUBLE_EQ(a.joint.total(), 4.25);
  // The checkpoint state carries it.
  RangeTally back(box);
  restore_tally_state(tally_state(a), back);
  EXPECT_EQ(back.joint.measure, a.joint.measure);
  nlohmann::json old = tally_state(a);
  old.erase("joint");  // a state written without it is refused, not read as an empty histogram
  EXPECT_ANY_THROW(restore_tally_state(old, back));
}

TEST(FlowHistogram, SummaryBlockReadsBackAndRefusesAnotherLayout)
{
  RangeTally t(ValidityRange{0.01, 0.5, 0, 0.1});
  t.add(0.2, 0.03, 3.0);
  t.add(0.003, 0.0, 1.0);
  RangeReport r;
  r.tally = t;
  r.measure_unit = "m^2 s";
  // Through text, as a reader of summary.json sees it.
  const nlohmann::json j = nlohmann::json::parse(r.to_json().dump(2))["joint_histogram"];
  EXPECT_EQ(j["bins_per_decade"].get<int>(), 4);
  EXPECT_EQ(j["log10_min"].get<int>(), -7);
  EXPECT_EQ(j["log10_max"].get<int>(), 2);
  EXPECT_EQ(j["Ic_edges"].size(), 37u);
  EXPECT_EQ(j["Iv_edges"].size(), 37u);
  EXPECT_EQ(j["measure"].size(), 39u);
  EXPECT_EQ(j["measure"][0].size(), 39u);
  EXPECT_EQ(j["measure_unit"], "m^2 s");
  EXPECT_DOUBLE_EQ(j["measure"][flow_class(0.2)][flow_class(0.03)].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(j["measure"][flow_class(0.003)][flow_class_zero].get<double>(), 1.0);
  const FlowHistogram h = FlowHistogram::from_json(j, "run/summary.json");
  EXPECT_EQ(h.measure, t.joint.measure);

  const auto refused = [&](nlohmann::json bad, const std::string& key) {
    try
    {
      FlowHistogram::from_json(bad, "run/summary.json");
      ADD_FAILURE() << "accepted a bad " << key;
    }
    catch (const InputError& e)
    {
      const std::string m = e.what();
      EXPECT_NE(m.find("run/summary.json: joint_histogram: " + key), std::string::npos) << m;
    }
  };
  nlohmann::json bad = j;
  bad["bins_per_decade"] = 10;
  refused(bad, "bins_per_decade");
  bad = j;
  bad["log10_min"] = -10;
  refused(bad, "log10_min");
  bad = j;
  bad["measure"].erase(0);
  refused(bad, "measure");
  bad = j;
  bad["measure"][3][4] = -1.0;
  refused(bad, "measure");
  bad = j;
  bad["measure"][3].erase(0);
  refused(bad, "measure");
  refused(nlohmann::json::array(), "bins_per_decade");
}
