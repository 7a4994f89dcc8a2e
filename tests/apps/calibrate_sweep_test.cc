// viscol calibrate with its own sweep of shear cells: a two-point sweep end to end (points table
// in CSV and HDF5, rheology.json), killed after its first point and resumed (only the second
// runs), bad targets, and the same sweep spread over two MPI ranks.

#include "coupling/calibration/points.h"
#include "coupling/calibration/points_hdf5.h"
#include "coupling/rheology/rheology_json.h"
#include "dem/scenes/shear_cell.h"
#include "../test_helpers.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <sys/wait.h>
#include <thread>

using viscol::testing::read_json;
using viscol::testing::slurp;

namespace fs = std::filesystem;
using nlohmann::json;

namespace
{
// Tiny dry cells of the collapse material: a few seconds each.
const std::string tiny_cells =
    " --set shear_cell/n_particles=200 --set shear_cell/lateral_size=6"
    " --set shear_cell/strain_budget=3 --set shear_cell/min_steady_strain=1"
    " --set calibrate/plots=false";

// The rest of the table: points of the paper's law with 1 % noise, so that the two swept points
// join a table the combined laws can be fitted to (calibrate/source = both).
std::string write_synthetic_points(const fs::path& dir)
{
  const auto law = viscol::rheology::RheologyLaw::paper_default();
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.01);
  std::vector<viscol::calibration::CalibrationPoint> points;
  for (double ratio : {0.0, 1e-2, 1e-1, 1.0, 10.0})
    for (double Ic : {3e-3, 1e-2, 3e-2, 0.1, 0.3})
    {
      viscol::calibration::CalibrationPoint p;
      p.sigma = 100;
      const double Iv = ratio * Ic;
      p.I_c = {Ic, 0.01 * Ic};
      p.I_v = {Iv, 0.01 * Iv};
      p.mu_eff = {law.mu(Ic, Iv).value * (1 + noise(rng)), 0.01 * law.mu(Ic, Iv).value};
      p.phi_s = {law.phi(Ic, Iv).value * (1 + 0.1 * noise(rng)), 0.001 * law.phi(Ic, Iv).value};
      points.push_back(p);
    }
  const std::string file = (dir / "synthetic.csv").string();
  viscol::calibration::write_csv(file, points);
  return file;
}
}  // namespace

TEST(CalibrateSweep, TwoPointSweepKilledAfterFirstPointResumesWithTheSecondOnly)
{
  const fs::path dir = fs::temp_directory_path() / ("viscol_sweep_resume_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path out = dir / "out";
  const std::string cmd = std::string(VISCOL_BINARY) +
                          " calibrate --threads 1 --set sweep/parallel_points=1"
                          " --set \"sweep/targets=0.1:0, 0.3:0\" --set calibrate/source=both"
                          " --set calibrate/points_file=" + write_synthetic_points(dir) + tiny_cells +
                          " --output " + out.string();

  // First run, in the background; killed (SIGKILL: no chance to clean up) after its first point.
  const fs::path pid_file = dir / "pid";
  ASSERT_EQ(std::system((cmd + " > " + (dir / "log1").string() + " 2>&1 & echo $! > " +
                         pid_file.string()).c_str()), 0);
  const fs::path first = out / "points" / "Ic_0.1_Iv_0" / "result.json";
  const fs::path second = out / "points" / "Ic_0.3_Iv_0" / "result.json";
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(first) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(fs::exists(first)) << slurp(dir / "log1");
  std::system(("kill -9 $(cat " + pid_file.string() + ") 2>/dev/null").c_str());
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_FALSE(fs::exists(second)) << "the first run finished both points before it was killed";
  EXPECT_FALSE(fs::exists(out / "rheology.json"));
  const std::string first_record = slurp(first);
  // The resume key names the shear cell's measurement version (a build that measures
  // differently does not keep the point).
  EXPECT_NE(read_json(first)["key"].get<std::string>().find(
                std::string("measurement=") + viscol::dem::shear_cell_measurement_version + ";"),
            std::string::npos);
  // A key added later is left out at the value that runs the cell as before (the points of
  // sweeps finished before it existed keep their keys).
  EXPECT_EQ(read_json(first)["key"].get<std::string>().find("shear_cell/ramp_strain"),
            std::string::npos);
  // Run-time-only settings (the thread governor) are not part of the key.
  EXPECT_EQ(read_json(first)["key"].get<std::string>().find("dem/adaptive_threads"), std::string::npos);

  // Second run into the same folder: keeps the first point, runs the second, fits, writes.
  ASSERT_EQ(std::system((cmd + " > " + (dir / "log2").string() + " 2>&1").c_str()), 0)
      << slurp(dir / "log2");
  EXPECT_EQ(slurp(first), first_record);  // not run again
  const json summary = read_json(out / "summary.json");
  const json& sweep = summary["results"]["sweep"];
  EXPECT_EQ(sweep["n_points"], 2);
  EXPECT_EQ(sweep["n_kept"], 1);
  EXPECT_EQ(sweep["n_run"], 1);
  EXPECT_EQ(sweep["points"][0]["status"], "kept");
  EXPECT_EQ(sweep["points"][1]["status"], "run");
  EXPECT_NE(slurp(dir / "log2").find("Ic_0.1_Iv_0 kept"), std::string::npos);

  // The table: 25 synthetic + 2 swept rows, the same in CSV and HDF5; the swept rows carry
  // what the cells measured.
  const auto csv = viscol::calibration::read_csv((out / "points.csv").string());
  const auto h5 = viscol::calibration::read_points_hdf5((out / "points.h5").string());
  ASSERT_EQ(csv.size(), 27u);
  ASSERT_EQ(h5.size(), 27u);
  for (std::size_t i = 25; i < 27; ++i)
  {
    EXPECT_DOUBLE_EQ(h5[i].mu_eff.value, csv[i].mu_eff.value);
    EXPECT_DOUBLE_EQ(h5[i].I_c.value, csv[i].I_c.value);
    EXPECT_GT(csv[i].mu_eff.value, 0.2);
    EXPECT_LT(csv[i].mu_eff.value, 0.8);
    EXPECT_GT(csv[i].phi_s.value, 0.45);
    EXPECT_LT(csv[i].phi_s.value, 0.65);
    EXPECT_GT(csv[i].wall_time, 0);
    EXPECT_NEAR(csv[i].sigma, 100, 1e-9);
  }
  EXPECT_GT(csv[26].I_c.value, csv[25].I_c.value);  // targets 0.1 and 0.3

  // rheology.json reads back through the continuum's reader.
  const auto record = viscol::rheology::read_rheology_file((out / "rheology.json").string());
  EXPECT_GT(record.law.parameters().mu_1c, 0.1);
  EXPECT_LT(record.law.parameters().mu_1c, 0.6);

  // A record whose key still holds a run-time-only setting (as builds wrote them that had it in
  // the key) is kept: a third run runs nothing.
  {
    json r = read_json(second);
    std::string key = r["key"].get<std::string>();
    const std::size_t at = key.find(';') + 1;
    key.insert(at, "dem/adaptive_threads=true;");
    r["key"] = key;
    std::ofstream(second) << r.dump(1) << "\n";
  }
  ASSERT_EQ(std::system((cmd + " > " + (dir / "log3").string() + " 2>&1").c_str()), 0)
      << slurp(dir / "log3");
  EXPECT_EQ(read_json(out / "summary.json")["results"]["sweep"]["n_kept"], 2) << slurp(dir / "log3");
  fs::remove_all(dir);
}

TEST(CalibrateSweep, MalformedTargetsAreOneLineInputErrors)
{
  const fs::path dir = fs::temp_directory_path() / ("viscol_sweep_bad_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  for (const std::string targets : {"0.1", "0.1:x", "0.1:0,0.1:0", "9:0", ""})
  {
    const std::string cmd = std::string(VISCOL_BINARY) + " calibrate --set \"sweep/targets=" +
                            targets + "\" --output " + dir.string() + " > " +
                            (dir.string() + ".log") + " 2>&1";
    const int status = std::system(cmd.c_str());
    EXPECT_EQ(WEXITSTATUS(status), 2) << targets;
    const std::string log = slurp(dir.string() + ".log");
    EXPECT_NE(log.find("sweep/targets"), std::string::npos) << log;
    EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1) << log;
    EXPECT_FALSE(fs::exists(dir)) << targets;
  }
  fs::remove(dir.string() + ".log");
}

TEST(CalibrateSweep, TwoMpiRanksShareTheSweep)
{
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "mpirun not installed";
  const fs::path dir = fs::temp_directory_path() / ("viscol_sweep_mpi_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path out = dir / "out";
  const std::string cmd =
      "mpirun --allow-run-as-root --oversubscribe -np 2 " + std::string(VISCOL_BINARY) +
      " calibrate --threads 1 --set \"sweep/targets=0.1:0, 0.3:0\" --set calibrate/source=both"
      " --set calibrate/points_file=" + write_synthetic_points(dir) + tiny_cells + " --output " +
      out.string() + " > " + (dir / "log").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(dir / "log");
  const std::string log = slurp(dir / "log");
  EXPECT_NE(log.find("[rank 0] sweep: Ic_0.1_Iv_0 done"), std::string::npos) << log;
  EXPECT_NE(log.find("[rank 1] sweep: Ic_0.3_Iv_0 done"), std::string::npos) << log;
  const json summary = read_json(out / "summary.json");
  EXPECT_EQ(summary["results"]["sweep"]["ranks"], 2);
  EXPECT_EQ(summary["results"]["sweep"]["n_run"], 2);
  EXPECT_EQ(viscol::calibration::read_csv((out / "points.csv").string()).size(), 27u);
  EXPECT_TRUE(fs::exists(out / "points" / "Ic_0.3_Iv_0" / "result.json"));
  EXPECT_TRUE(fs::exists(out / "rheology.json"));
  fs::remove_all(dir);
}
