// Fuzz test of the depth-averaged checkpoint reader (docs/checkpoints.md): a real
// checkpoint of the default collapse, mutated hundreds of times, as it is (the checksum refuses
// every change) and with the mutated state re-signed (parsed and checked entry by entry). Every
// mutation must be accepted or refused with a one-line InputError, and an accepted one must
// restore into a solver (true) or be refused by it (false), never crash or throw otherwise.
#include "continuum/depth_averaged/checkpoint.h"
#include "coupling/common/interrupt.h"
#include "coupling/common/parameters.h"
#include "../../test_helpers.h"

#include "../../fuzz_mutate.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

using viscol::testing::slurp;
using namespace viscol;
using namespace viscol::depth_averaged;

namespace
{
/// The file as checkpoint.cc writes it around a state text (FNV-1a 64, 16 hex digits).
std::string sign(const std::string& state)
{
  std::uint64_t h = 14695981039346656037ull;
  for (const char c : state)
  {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return std::string("{\"checksum\":\"") + hex + "\",\"state\":" + state + "}\n";
}

DepthAveragedSettings settings()
{
  DepthAveragedSettings s;  // the default column on 50 cells + 1 level (an adapted mesh)
  s.n_cells = 50;
  s.scheme.adaptive = true;
  s.scheme.max_refinement = 1;
  s.vtu = false;
  return s;
}
}  // namespace

TEST(ReadersFuzz, MutatedDepthAveragedCheckpoints)
{
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("viscol_da_fuzz_" + std::to_string(::getpid())))
          .string();
  std::filesystem::create_directories(dir);
  CheckpointControl control;
  control.path = dir + "/checkpoint.json";
  control.stop_at_step = 120;
  control.fingerprint = "depth_averaged/n_cells=50\n";
  control.hint = "continue";
  const rheology::RheologyLaw law = rheology::RheologyLaw::paper_default();
  EXPECT_THROW(run_collapse(settings(), ColumnGeometry{}, Material{}, law, MetricsSettings{},
                            nullptr, control),
               Interrupted);
  const std::string good = slurp(control.path);
  const std::string head = "{\"checksum\":\"0123456789abcdef\",\"state\":";
  ASSERT_GT(good.size(), head.size() + 2);
  const std::string state = good.substr(head.size(), good.size() - head.size() - 2);
  ASSERT_EQ(sign(state), good);  // the test's signature is the writer's

  const auto attempt = [&](const std::string& text, const std::string& what, bool& restored) {
    std::ofstream(control.path, std::ios::binary | std::ios::trunc) << text;
    restored = false;
    try
    {
      Solver::State st;
      CollapseRun run;
      LoopState loop;
      read_checkpoint(control, st, run, loop);
      Solver solver(collapse_problem(settings(), ColumnGeometry{}, Material{}, law),
                    settings().scheme);
      restored = solver.restore(st);
      return true;
    }
    catch (const InputError& e)
    {
      const std::string m = e.what();
      EXPECT_EQ(m.find('\n'), std::string::npos) << what << ": " << m;
      EXPECT_NE(m.find("checkpoint/restart: "), std::string::npos) << what << ": " << m;
      return false;
    }
    catch (const std::exception& e)
    {
      ADD_FAILURE() << what << ": not an InputError: " << e.what();
      return false;
    }
  };
  bool restored = false;
  ASSERT_TRUE(attempt(good, "unchanged", restored));
  EXPECT_TRUE(restored);

  std::mt19937 rng(2718);
  int accepted_raw = 0, accepted_resigned = 0, restored_resigned = 0;
  for (int i = 0; i < 600; ++i)
  {
    const bool resigned = i % 2 == 1;  // odd: mutate the state text, then sign it again
    const std::string m = resigned ? sign(viscol::testing::mutate_text(state, rng))
                                   : viscol::testing::mutate_text(good, rng);
    const bool ok = attempt(m, "mutation " + std::to_string(i), restored);
    if (ok && !resigned)
    {
      ++accepted_raw;
      EXPECT_EQ(m, good) << "mutation " << i;  // only an unchanged file passes the checksum
    }
    if (ok && resigned)
    {
      ++accepted_resigned;
      restored_resigned += restored ? 1 : 0;
    }
  }
  std::printf("depth-averaged checkpoint fuzz: %d of 300 raw, %d of 300 re-signed mutations "
              "accepted by the reader (%d of them restored by the solver)\n",
              accepted_raw, accepted_resigned, restored_resigned);
  std::filesystem::remove_all(dir);
}
