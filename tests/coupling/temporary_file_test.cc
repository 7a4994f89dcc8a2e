// temporary_name_beside (coupling/common/temporary_file.h): the names the atomic writes use.

#include "coupling/common/temporary_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <string>
#include <thread>
#include <vector>

using namespace viscol;

TEST(TemporaryFile, NamesAreUniquePerCallAndNameTheHostAndProcess)
{
  // Two writers of one path never share a temporary (threads: the call counter; processes and
  // ranks on other hosts: the pid and the host name).
  const std::string a = temporary_name_beside("/x/summary.json");
  const std::string b = temporary_name_beside("/x/summary.json", ".vtp");
  EXPECT_NE(a, b);
  EXPECT_EQ(a.rfind("/x/summary.json.tmp.", 0), 0u) << a;
  EXPECT_NE(a.find("." + std::to_string(::getpid()) + "."), std::string::npos) << a;
  char host[256] = {};
  ASSERT_EQ(::gethostname(host, sizeof host - 1), 0);
  EXPECT_NE(a.find(std::string(".tmp.") + host + "."), std::string::npos) << a;
  EXPECT_EQ(b.substr(b.size() - 4), ".vtp");
  std::vector<std::string> names(4 * 1000);
  std::vector<std::thread> pool;
  for (int t = 0; t < 4; ++t)
    pool.emplace_back([&, t] {
      for (int k = 0; k < 1000; ++k)
        names[t * 1000 + k] = temporary_name_beside("p");
    });
  for (auto& th : pool)
    th.join();
  std::sort(names.begin(), names.end());
  EXPECT_EQ(std::adjacent_find(names.begin(), names.end()), names.end());
}
