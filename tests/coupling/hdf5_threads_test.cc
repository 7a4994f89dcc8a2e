// HDF5 from several threads (coupling/common/hdf5_table.h): the OpenMPI HDF5 build is not
// thread-safe, and the calibration sweep runs its points in threads that write and read
// checkpoints and time series. Every HDF5 call holds hdf5_mutex(); without it, two points
// continuing from their checkpoints at once crashed in H5Fopen.

#include "coupling/common/hdf5_table.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <thread>
#include <vector>

using namespace viscol;

TEST(Hdf5Threads, TablesWrittenAndReadFromFourThreadsAtOnce)
{
  const auto dir = std::filesystem::temp_directory_path() /
                   ("viscol_hdf5_threads_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::vector<std::thread> pool;
  std::vector<int> good(4, 0);
  for (int t = 0; t < 4; ++t)
    pool.emplace_back([&, t] {
      for (int k = 0; k < 100; ++k)
      {
        const std::string path = (dir / ("t" + std::to_string(t) + ".h5")).string();
        TableColumn c{"x", "m", std::vector<double>(200, t + 0.001 * k)};
        write_hdf5_table(path, "series", {c}, {{"source", "thread " + std::to_string(t)}});
        const auto back = read_hdf5_table(path, "series");
        good[t] += back.size() == 1 && back[0].values.size() == 200 &&
                   back[0].values[17] == t + 0.001 * k;
      }
    });
  for (auto& th : pool)
    th.join();
  std::filesystem::remove_all(dir);
  for (int t = 0; t < 4; ++t)
    EXPECT_EQ(good[t], 100) << "thread " << t;
}
