// `viscol shear-cell` end to end on a tiny, short cell: summary.json with the measured block,
// the time series, profiles and the VTK frames (grains and strong force network).

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "coupling/common/hdf5_table.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

TEST(ShearCellCommand, WritesSummarySeriesAndVtk)
{
  const std::string dir = std::filesystem::temp_directory_path() / "viscol_shear_cell_cmd";
  std::filesystem::remove_all(dir);
  const std::string cmd =
      std::string(VISCOL_BINARY) + " shear-cell --threads 1 --output " + dir +
      " --set material/d_min=2e-3 --set material/d_max=3e-3 --set material/mu_p=0.1"
      " --set material/eta_f=0 --set shear_cell/n_particles=200 --set shear_cell/lateral_size=6"
      " --set shear_cell/strain_budget=0.3 --set shear_cell/min_steady_strain=0.25"
      " --set shear_cell/sample_strain=0.01 --set shear_cell/check_strain=0.1"
      " --set shear_cell/vtk_every_strain=0.1 > " + dir + ".log 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(dir + "/summary.json");
  ASSERT_TRUE(in.good());
  const auto j = nlohmann::json::parse(in);
  const auto& r = j["results"];
  EXPECT_EQ(j["command"], "shear-cell");
  EXPECT_TRUE(r["measured"]["mu_eff"]["value"].is_number());
  EXPECT_TRUE(r["measured"]["tau_c"]["error"].is_number());
  EXPECT_GT(r["controls"]["U_w"].get<double>(), 0);
  EXPECT_GE(r["run"]["total_strain"].get<double>(), 0.3);
  EXPECT_TRUE(std::filesystem::exists(dir + "/time_series.csv"));
  // The same series in HDF5, one dataset per column with its unit; as many samples as CSV rows.
  const auto series = viscol::read_hdf5_table(dir + "/time_series.h5", "time_series");
  ASSERT_EQ(series.size(), 20u);  // 17 + the strong network's three (paper Fig. 10)
  EXPECT_EQ(series[17].name, "strong_contacts");
  EXPECT_EQ(series[19].name, "strong_cluster");
  EXPECT_TRUE(r["measured"]["strong_cluster"]["value"].is_number());
  std::size_t csv_rows = 0;
  {
    std::ifstream csv(dir + "/time_series.csv");
    for (std::string line; std::getline(csv, line);)
      csv_rows += !line.empty() && line[0] != '#' && line[0] != 't';
  }
  EXPECT_GT(csv_rows, 10u);
  for (const auto& c : series)
    EXPECT_EQ(c.values.size(), csv_rows) << c.name;
  EXPECT_EQ(series[3].name, "sigma");
  EXPECT_EQ(series[3].unit, "Pa");
  EXPECT_TRUE(std::filesystem::exists(dir + "/profiles.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/vtk/network.pvd"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/vtk/particles_0.vtp"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/vtk/network_2.vtp"));
}
