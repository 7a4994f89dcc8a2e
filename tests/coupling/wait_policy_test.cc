// How idle OpenMP threads wait (coupling/common/wait_policy.h): the choice from idle cores.

#include "coupling/common/wait_policy.h"

#include <gtest/gtest.h>
#include <unistd.h>

using namespace viscol;

TEST(WaitPolicy, SpinsOnFreeCoresSleepsOnBusyOnes)
{
  // One thread in one process: nothing waits, nothing is set.
  EXPECT_TRUE(choose_wait_policy(2.0, 1, 1).variable.empty());
  // Two threads, two idle cores (a little noise allowed): bounded spinning.
  auto c = choose_wait_policy(1.8, 2, 1);
  EXPECT_EQ(c.variable, "GOMP_SPINCOUNT");
  EXPECT_EQ(c.value, "100000");
  EXPECT_EQ(c.reason, "2 threads on this node, 1.80 idle cores: spinning waits (bounded)");
  // One core busy with another job: passive.
  c = choose_wait_policy(1.0, 2, 1);
  EXPECT_EQ(c.variable, "OMP_WAIT_POLICY");
  EXPECT_EQ(c.value, "passive");
  // Two MPI ranks of two threads each on two idle cores oversubscribe them: passive.
  EXPECT_EQ(choose_wait_policy(2.0, 2, 2).value, "passive");
  // Idle cores unknown (no /proc/stat): passive, the safe side.
  c = choose_wait_policy(-1, 2, 1);
  EXPECT_EQ(c.value, "passive");
  EXPECT_NE(c.reason.find("idle cores unknown"), std::string::npos);
}

TEST(WaitPolicy, MeasuresIdleCoresWithinTheMachine)
{
  const double idle = measure_idle_cores(0.05);
  const long cpus = sysconf(_SC_NPROCESSORS_ONLN);
  EXPECT_GE(idle, 0.0);
  EXPECT_LE(idle, double(cpus) + 1e-9);
}
