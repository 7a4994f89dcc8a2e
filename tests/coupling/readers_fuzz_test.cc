// Fuzz test of the file readers of coupling/: rheology.json (read_rheology_file) and
// the calibration points CSV (calibrate/points_file, read_csv). Hundreds of mutated files each:
// every one is accepted (and then usable) or rejected with a one-line InputError; nothing else
// escapes. Also run under ASan + UBSan by scripts/test.sh.

#include "../fuzz_mutate.h"
#include "calibration/synthetic.h"
#include "coupling/calibration/points.h"
#include "coupling/common/parameters.h"
#include "coupling/rheology/rheology_json.h"
#include "../test_helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

using viscol::testing::put;
using viscol::testing::scratch_file;
using viscol::testing::slurp;
using viscol::InputError;

namespace
{
template <typename F>
void expect_accepted_or_one_line(const std::string& input, F&& read)
{
  try
  {
    read();
  }
  catch (const InputError& e)
  {
    const std::string m = e.what();
    EXPECT_FALSE(m.empty());
    EXPECT_EQ(m.find('\n'), std::string::npos) << "multi-line error for input:\n" << input;
  }
  catch (const std::exception& e)
  {
    ADD_FAILURE() << "non-InputError exception '" << e.what() << "' for input:\n" << input;
  }
}
}  // namespace

TEST(ReadersFuzz, MutatedRheologyJson)
{
  using namespace viscol::rheology;
  RheologyRecord r;
  r.errors = {{"mu_1c", 0.01}, {"I_c0", 0.05}};
  r.source = "fuzz seed";
  const std::string path = scratch_file("rheology.json");
  write_rheology_file(path, r);
  const std::string seed = slurp(path);
  std::mt19937 rng(2026);
  int accepted = 0;
  for (int i = 0; i < 400; ++i)
  {
    const std::string text = viscol::testing::mutate_text(seed, rng);
    put(path, text);
    expect_accepted_or_one_line(text, [&] {
      const RheologyRecord back = read_rheology_file(path);
      // Accepted: the law must evaluate to finite numbers inside its range.
      const double mu = back.law.mu(1e-2, 1e-3).value;
      const double phi = back.law.phi(1e-2, 1e-3).value;
      EXPECT_TRUE(std::isfinite(mu)) << text;
      EXPECT_TRUE(std::isfinite(phi)) << text;
      ++accepted;
    });
  }
  std::filesystem::remove(path);
  EXPECT_GT(accepted, 0);   // the mutations are not all fatal ...
  EXPECT_LT(accepted, 400); // ... nor all harmless
}

TEST(ReadersFuzz, MutatedPointsCsv)
{
  using namespace viscol::calibration;
  const auto points = viscol::calibration::testing::synthetic_points(0.01, 7);
  const std::string seed = to_csv(std::vector<CalibrationPoint>(points.begin(), points.begin() + 6));
  const std::string path = scratch_file("points.csv");
  std::mt19937 rng(4242);
  int accepted = 0;
  for (int i = 0; i < 400; ++i)
  {
    const std::string text = viscol::testing::mutate_text(seed, rng);
    put(path, text);
    expect_accepted_or_one_line(text, [&] {
      const auto back = read_csv(path);
      EXPECT_LE(back.size(), 64u) << text;
      ++accepted;
    });
  }
  std::filesystem::remove(path);
  EXPECT_GT(accepted, 0);
  EXPECT_LT(accepted, 400);
}
