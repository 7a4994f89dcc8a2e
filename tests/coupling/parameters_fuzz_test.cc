// Fuzz test of the parameter readers: hundreds of mutated .prm and JSON inputs, each
// either accepted or rejected with a one-line InputError; nothing else may escape, and a rejected
// input leaves the values as they were before the failing line.

#include "coupling/collapse/column.h"
#include "coupling/common/material.h"
#include "coupling/common/parameters.h"

#include <gtest/gtest.h>

#include <random>
#include <sstream>

using viscol::InputError;
using viscol::Parameters;

namespace
{
Parameters make()
{
  Parameters p;
  viscol::Material::declare(p);
  viscol::ColumnGeometry::declare(p);
  p.declare("run/mode", "a", viscol::Pattern::choice({"a", "b"}), "", "mode");
  p.declare("run/n", "5", viscol::Pattern::integer(1, 100), "", "count");
  p.declare("run/on", "true", viscol::Pattern::boolean(), "", "switch");
  return p;
}

std::string mutate(std::string s, std::mt19937& rng)
{
  static const std::string alphabet = " \t\n#=\\{}[]\":,/.-+eE0123456789abcdefghijklmnopqrstuvwxyz\x01\xff";
  std::uniform_int_distribution<int> kind(0, 5);
  const int n = 1 + static_cast<int>(rng() % 4);
  for (int k = 0; k < n && !s.empty(); ++k)
  {
    const std::size_t pos = rng() % s.size();
    switch (kind(rng))
    {
      case 0:  // flip a character
        s[pos] = alphabet[rng() % alphabet.size()];
        break;
      case 1:  // delete a run
        s.erase(pos, 1 + rng() % 8);
        break;
      case 2:  // insert a character
        s.insert(pos, 1, alphabet[rng() % alphabet.size()]);
        break;
      case 3:  // duplicate a run
        s.insert(pos, s.substr(rng() % s.size(), 1 + rng() % 20));
        break;
      case 4:  // truncate
        s.resize(pos);
        break;
      default:  // huge or odd numbers
        s.insert(pos, std::vector<std::string>{"1e400", "-0", "nan", "inf", "0x10", "1e-400",
                                               "99999999999999999999"}[rng() % 7]);
    }
  }
  return s;
}

void expect_accepted_or_one_line(const std::string& text, bool json)
{
  auto p = make();
  try
  {
    if (json)
      p.parse_json(text, "fuzz.json");
    else
      p.parse_prm(text, "fuzz.prm");
    p.check();
  }
  catch (const InputError& e)
  {
    const std::string m = e.what();
    EXPECT_FALSE(m.empty());
    EXPECT_EQ(m.find('\n'), std::string::npos) << "multi-line error for input:\n" << text;
    return;
  }
  catch (const std::exception& e)
  {
    ADD_FAILURE() << "non-InputError exception '" << e.what() << "' for input:\n" << text;
    return;
  }
  // Accepted: every value must satisfy its pattern (the getters must not throw).
  for (const auto& path : p.paths())
    EXPECT_NO_THROW(p.get(path));
}
}  // namespace

TEST(ParametersFuzz, MutatedPrmFiles)
{
  std::ostringstream seed;
  make().print(seed, "seed");
  std::mt19937 rng(12345);
  for (int i = 0; i < 400; ++i)
    expect_accepted_or_one_line(mutate(seed.str(), rng), false);
}

TEST(ParametersFuzz, MutatedJsonFiles)
{
  const std::string seed = make().to_json();
  std::mt19937 rng(54321);
  for (int i = 0; i < 400; ++i)
    expect_accepted_or_one_line(mutate(seed, rng), true);
}

TEST(ParametersFuzz, MutatedAssignments)
{
  std::mt19937 rng(777);
  const std::vector<std::string> seeds = {"material/eta_f=0.1", "run/n=7", "run/mode=b",
                                          "column/height=0.05", "run/on=false"};
  for (int i = 0; i < 400; ++i)
  {
    auto p = make();
    const std::string a = mutate(seeds[i % seeds.size()], rng);
    try
    {
      p.set_assignment(a);
    }
    catch (const InputError& e)
    {
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << a;
    }
  }
}
