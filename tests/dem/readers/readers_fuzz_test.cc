// Fuzz test of the file readers of dem/: the particle CSV of `viscol bench`
// (bench/initial_csv, read_bed_csv) and HDF5 checkpoints (read_scene_data, read_checkpoint),
// hundreds of mutated files each: every one is accepted or rejected with a one-line InputError,
// nothing else escapes, and a rejected checkpoint leaves the scene untouched. HDF5 files are
// mutated twice over: as they are (the checksum trailer refuses them before HDF5 parses them)
// and re-signed after the mutation (so that libhdf5 and the size/index checks parse damaged
// structures). Also run under ASan + UBSan by scripts/test.sh.

#include "../../fuzz_mutate.h"
#include "../helpers.h"
#include "coupling/common/parameters.h"
#include "dem/io/hdf5.h"
#include "dem/scenes/bed.h"
#include "../../test_helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

using viscol::testing::put;
using viscol::testing::scratch_file;
using viscol::testing::slurp;
using namespace viscol::dem;
using viscol::InputError;

namespace
{
/// Returns true when accepted; fails the test for anything but a one-line InputError.
template <typename F>
bool accepted_or_one_line(F&& read, const std::string& what)
{
  try
  {
    read();
    return true;
  }
  catch (const InputError& e)
  {
    const std::string m = e.what();
    EXPECT_FALSE(m.empty());
    EXPECT_EQ(m.find('\n'), std::string::npos) << what << ": " << m;
  }
  catch (const std::exception& e)
  {
    ADD_FAILURE() << what << ": non-InputError exception '" << e.what() << "'";
  }
  return false;
}

/// Small scene: 40 grains between two glued walls, a flat wall, periodic in y and z.
Simulation scene()
{
  SimulationSettings s = test::two_sphere_settings(0.9, 1e-7);
  s.domain.lo = {0, 0, 0};
  s.domain.hi = {0.012, 0.008, 0.008};
  s.domain.periodic = {false, true, true};
  s.gravity = {-9.81, 0, 0};
  Simulation sim(s);
  auto& p = sim.particles();
  std::vector<std::size_t> wall;
  for (int j = 0; j < 4; ++j)
    for (int k = 0; k < 4; ++k)
      wall.push_back(p.add({0.001, 0.001 + 0.002 * j, 0.001 + 0.002 * k}, 1e-3, test::rho_grain));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 2; ++k)
        p.add({0.0031 + 0.0019 * i, 0.001 + 0.002 * j, 0.002 + 0.004 * k}, 0.9e-3, test::rho_grain,
              {0.1 * j, 0, 0.05 * k});
  RigidGroup g;
  g.velocity = {0, 0, 0.2};
  sim.add_rigid_group(wall, g);
  FlatWall w;
  w.point = {0.011, 0, 0};
  w.normal = {-1, 0, 0};
  sim.add_flat_wall(w);
  return sim;
}

/// FNV-1a 64 trailer as dem/io/hdf5.cc writes it (to re-sign a mutated body).
std::string resign(const std::string& body)
{
  std::uint64_t h = 14695981039346656037ull;
  for (char c : body)
  {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  std::string out = body + "VCKSUM01";
  for (int k = 0; k < 8; ++k)
    out += static_cast<char>(h >> (8 * k));
  return out;
}
}  // namespace

TEST(ReadersFuzz, MutatedParticleCsv)
{
  BedSpec spec;
  std::ostringstream seed;
  seed.precision(17);
  seed << "x,y,z,radius\n";
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> U(0, 0.01);
  for (int i = 0; i < 12; ++i)
    seed << U(gen) << "," << U(gen) << "," << U(gen) << "," << 1e-3 + 1e-4 * (i % 3) << "\n";
  const std::string path = scratch_file("bed.csv");
  std::mt19937 rng(99);
  int accepted = 0;
  for (int i = 0; i < 400; ++i)
  {
    const std::string text = viscol::testing::mutate_text(seed.str(), rng);
    put(path, text);
    if (accepted_or_one_line([&] {
          const Bed bed = read_bed_csv(path, spec);
          ASSERT_GT(bed.particles.size(), 0u);
          for (std::size_t k = 0; k < bed.particles.size(); ++k)
          {
            EXPECT_GT(bed.particles.radius[k], 0) << text;
            EXPECT_TRUE(std::isfinite(bed.particles.x[k] + bed.particles.y[k] + bed.particles.z[k])) << text;
          }
        }, "bed.csv:\n" + text))
      ++accepted;
  }
  std::filesystem::remove(path);
  EXPECT_GT(accepted, 0);
  EXPECT_LT(accepted, 400);
}

TEST(ReadersFuzz, MutatedCheckpoints)
{
  const std::string good = scratch_file("good.h5"), path = scratch_file("mutated.h5");
  {
    Simulation a = scene();
    a.run(300);
    SceneData d;
    d.set("strain", 0.5);
    d.reals["series"] = {1, 2, 3};
    d.set_integer("count", 7);
    d.texts["stage"] = "shear";
    write_checkpoint(&a, good, d);
  }
  const std::string bytes = slurp(good);
  ASSERT_GT(bytes.size(), 16u);
  const std::string body = bytes.substr(0, bytes.size() - 16);
  std::mt19937 rng(31337);
  int accepted_raw = 0, accepted_resigned = 0;
  for (int i = 0; i < 600; ++i)
  {
    const bool resigned = i % 2 == 1;  // odd: mutate the HDF5 body, then re-sign it
    const std::string m =
        resigned ? resign(viscol::testing::mutate_bytes(body, rng)) : viscol::testing::mutate_bytes(bytes, rng);
    put(path, m);
    Simulation b = scene();
    const std::size_t n = b.particles().size();
    const double x0 = b.particles().x[5];
    const bool ok = accepted_or_one_line([&] {
      const SceneData d = read_scene_data(path);
      (void)d;
      read_checkpoint(b, path);
    }, "mutation " + std::to_string(i));
    if (ok)
      ++(resigned ? accepted_resigned : accepted_raw);
    if (ok && !resigned)  // only a mutation that changed no byte passes the checksum
      EXPECT_EQ(m, bytes) << "mutation " << i;
    else if (!b.initialised())
    {
      // Refused: the scene is as it was.
      EXPECT_EQ(b.particles().size(), n);
      EXPECT_EQ(b.particles().x[5], x0);
    }
  }
  // A raw mutation passes only if it changed no byte (a zeroed run of zero bytes); re-signed
  // ones may pass when they hit unused or padding bytes, or values that stay valid.
  std::printf("checkpoint fuzz: %d of 300 raw and %d of 300 re-signed mutations accepted\n",
              accepted_raw, accepted_resigned);
  std::filesystem::remove(good);
  std::filesystem::remove(path);
}

TEST(ReadersFuzz, CheckpointOfAnotherSceneIsRefused)
{
  const std::string path = scratch_file("other.h5");
  Simulation a = scene();
  a.run(10);
  write_checkpoint(a, path);
  SimulationSettings s = a.settings();
  Simulation small(s);
  small.particles().add({0.005, 0.004, 0.004}, 1e-3, test::rho_grain);
  try
  {
    read_checkpoint(small, path);
    ADD_FAILURE() << "accepted a checkpoint of 40 grains for a scene of 1";
  }
  catch (const InputError& e)
  {
    EXPECT_NE(std::string(e.what()).find("the scene needs 1"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}
