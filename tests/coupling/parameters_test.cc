#include "coupling/common/parameters.h"

#include <gtest/gtest.h>

#include <sstream>

using viscol::InputError;
using viscol::Parameters;
using viscol::Pattern;

namespace
{
Parameters make()
{
  Parameters p;
  p.declare("cell/sigma", "100", Pattern::real(1, 1e6), "Pa", "Normal stress");
  p.declare("cell/n", "64", Pattern::integer(1, 100000), "-", "Particles");
  p.declare("cell/sub/on", "true", Pattern::boolean(), "-", "A switch");
  p.declare("cell/law", "a", Pattern::choice({"a", "b"}), "", "A choice");
  p.declare("other/name", "x y", Pattern::text(), "", "Free text");
  return p;
}
}  // namespace

TEST(Parameters, DefaultsAndTypedGetters)
{
  const auto p = make();
  EXPECT_DOUBLE_EQ(p.get_double("cell/sigma"), 100);
  EXPECT_EQ(p.get_integer("cell/n"), 64);
  EXPECT_TRUE(p.get_bool("cell/sub/on"));
  EXPECT_EQ(p.get("other/name"), "x y");
  EXPECT_EQ(p.unit("cell/sigma"), "Pa");
}

TEST(Parameters, RejectsBadValuesWithKeyAndRange)
{
  auto p = make();
  try
  {
    p.set("cell/sigma", "1e7");
    FAIL();
  }
  catch (const InputError& e)
  {
    const std::string m = e.what();
    EXPECT_NE(m.find("cell/sigma"), std::string::npos);
    EXPECT_NE(m.find("[1, 1000000]"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos);
  }
  EXPECT_THROW(p.set("cell/sigma", "12abc"), InputError);
  EXPECT_THROW(p.set("cell/sigma", "nan"), InputError);
  EXPECT_THROW(p.set("cell/sigma", "0x1.2p3"), InputError);  // hexadecimal: strtod reads it,
  EXPECT_THROW(p.set("cell/sigma", "0x12"), InputError);     // deal.II's Double does not
  EXPECT_THROW(p.set("cell/sigma", "infinity"), InputError);
  EXPECT_THROW(p.set("cell/n", "2.5"), InputError);
  EXPECT_THROW(p.set("cell/n", "1e3"), InputError);
  EXPECT_THROW(p.set("cell/law", "c"), InputError);
  EXPECT_THROW(p.set("cell/sub/on", "maybe"), InputError);
  EXPECT_THROW(p.set("cell/nope", "1"), InputError);
  EXPECT_THROW(p.set_assignment("cell/sigma"), InputError);
  EXPECT_DOUBLE_EQ(p.get_double("cell/sigma"), 100) << "a rejected value must not be stored";
}

TEST(Parameters, PrintParseRoundTrip)
{
  auto p = make();
  p.set("cell/sigma", "250.5");
  p.set("cell/n", "7");
  p.set("cell/sub/on", "false");
  p.set("cell/law", "b");
  p.set("other/name", "hello world");
  std::ostringstream text;
  p.print(text, "header\nsecond line");
  auto q = make();
  q.parse_prm(text.str(), "roundtrip");
  for (const auto& path : p.paths())
    EXPECT_EQ(p.get(path), q.get(path)) << path;
  std::ostringstream again;
  q.print(again, "header\nsecond line");
  EXPECT_EQ(text.str(), again.str());
}

TEST(Parameters, JsonRoundTrip)
{
  auto p = make();
  p.set("cell/sigma", "321");
  p.set("cell/sub/on", "false");
  auto q = make();
  q.parse_json(p.to_json(), "json");
  for (const auto& path : p.paths())
    EXPECT_EQ(p.get(path), q.get(path)) << path;
  EXPECT_THROW(q.parse_json("{\"cell\": {\"sigmaa\": 1}}", "j"), InputError);
  EXPECT_THROW(q.parse_json("[1, 2]", "j"), InputError);
  EXPECT_THROW(q.parse_json("{\"cell\": {\"sigma\": [1]}}", "j"), InputError);
}

TEST(Parameters, PrmSyntaxErrors)
{
  auto p = make();
  EXPECT_THROW(p.parse_prm("subsection cell\nset sigma 5\nend\n", "f"), InputError);
  EXPECT_THROW(p.parse_prm("end\n", "f"), InputError);
  EXPECT_THROW(p.parse_prm("subsection cell\n", "f"), InputError);
  EXPECT_THROW(p.parse_prm("frob\n", "f"), InputError);
  EXPECT_NO_THROW(p.parse_prm("# comment\nsubsection cell\n  set sigma = \\\n 5 # c\nend\n", "f"));
  EXPECT_DOUBLE_EQ(p.get_double("cell/sigma"), 5);
}

TEST(Parameters, DeclaringTwiceIsAProgrammingError)
{
  auto p = make();
  EXPECT_THROW(p.declare("cell/sigma", "1", Pattern::real(0, 1), "", ""), std::logic_error);
  EXPECT_THROW(p.declare("cell/bad", "5", Pattern::real(0, 1), "", ""), std::logic_error);
}

TEST(Parameters, CrossFieldChecks)
{
  auto p = make();
  p.add_check([](const Parameters& q) {
    if (q.get_double("cell/sigma") > 500 && q.get_integer("cell/n") < 10)
      throw InputError("cell/n: must be >= 10 when cell/sigma > 500");
  });
  EXPECT_NO_THROW(p.check());
  p.set("cell/sigma", "600");
  p.set("cell/n", "5");
  EXPECT_THROW(p.check(), InputError);
}

TEST(Parameters, SetDefaultChangesTheDefaultThatPrintShows)
{
  auto p = make();
  p.set_default("cell/n", "300");
  EXPECT_EQ(p.get_integer("cell/n"), 300);
  std::ostringstream out;
  p.print(out);
  EXPECT_NE(out.str().find("default: 300"), std::string::npos);
  p.set("cell/n", "12");
  EXPECT_EQ(p.get_integer("cell/n"), 12);
  EXPECT_THROW(p.set_default("cell/n", "0"), std::logic_error);       // outside the pattern
  EXPECT_THROW(p.set_default("cell/none", "1"), std::logic_error);    // not declared
}

TEST(Parameters, FingerprintDifferenceComparesKeysNotLines)
{
  using viscol::fingerprint_difference;
  const std::string there = "a/x=1\na/y=2\ndem_collapse/max_time=3\n";
  EXPECT_EQ(fingerprint_difference(there, "a/y=2\na/x=1\ndem_collapse/max_time=3\n"), "");
  EXPECT_EQ(fingerprint_difference(there, "a/x=1\na/y=5\ndem_collapse/max_time=3\n"),
            "a/y = '2' there, '5' here");
  // A key that only decides when the run stops may change.
  EXPECT_EQ(fingerprint_difference(there, "a/x=1\na/y=2\ndem_collapse/max_time=8\n",
                                   {"dem_collapse/max_time"}),
            "");
  EXPECT_EQ(fingerprint_difference(there, "a/x=1\na/y=2\ndem_collapse/max_time=8\n"),
            "dem_collapse/max_time = '3' there, '8' here");
  // Absent on one side.
  EXPECT_EQ(fingerprint_difference(there, "a/x=1\ndem_collapse/max_time=3\n"),
            "parameter a/y differs ('2' there, absent here)");
  EXPECT_EQ(fingerprint_difference(there, there + "a/z=0\n"),
            "parameter a/z differs (absent there, '0' here)");
  // A parameter added after the checkpoint was written matches an older checkpoint at the value
  // that gives the older behaviour, and only there.
  EXPECT_EQ(fingerprint_difference(there, there + "dem/lubrication_far_geometry_accuracy=0\n"), "");
  EXPECT_EQ(fingerprint_difference(there, there + "dem/lubrication_far_geometry_accuracy=0.01\n"),
            "parameter dem/lubrication_far_geometry_accuracy differs (absent there, '0.01' here)");
  EXPECT_EQ(fingerprint_difference(there, there + "shear_cell/ramp_strain=0\n"), "");
  EXPECT_EQ(fingerprint_difference(there, there + "shear_cell/ramp_strain=5\n"),
            "parameter shear_cell/ramp_strain differs (absent there, '5' here)");
}
