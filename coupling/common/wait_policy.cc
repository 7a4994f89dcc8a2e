#include "coupling/common/wait_policy.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

namespace viscol
{
namespace
{
const char* const reason_variable = "VISCOL_OMP_WAIT_REASON";

std::string env(const char* name)
{
  const char* v = std::getenv(name);
  return v ? v : "";
}

bool read_cpu_times(unsigned long long& idle, unsigned long long& total)
{
  std::ifstream f("/proc/stat");
  std::string label;
  if (!(f >> label) || label != "cpu")
    return false;
  unsigned long long v[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  for (auto& x : v)
    if (!(f >> x))
      return false;
  idle = v[3] + v[4];  // idle + iowait
  total = 0;
  for (auto x : v)
    total += x;  // user nice system idle iowait irq softirq steal
  return total > 0;
}
}  // namespace

WaitChoice choose_wait_policy(double idle_cores, int threads, int local_processes)
{
  const int demand = std::max(1, threads) * std::max(1, local_processes);
  if (demand <= 1)
    return {};
  std::ostringstream why;
  why << demand << " threads on this node, "
      << (idle_cores < 0 ? std::string("idle cores unknown") : [&] {
           std::ostringstream s;
           s.precision(2);
           s << std::fixed << idle_cores << " idle cores";
           return s.str();
         }());
  if (idle_cores >= demand - 0.3)
    return {"GOMP_SPINCOUNT", "100000", why.str() + ": spinning waits (bounded)"};
  return {"OMP_WAIT_POLICY", "passive", why.str() + ": passive waits (cores are busy)"};
}

double measure_idle_cores(double seconds)
{
  unsigned long long i0, t0, i1, t1;
  if (!read_cpu_times(i0, t0))
    return -1;
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  if (!read_cpu_times(i1, t1) || t1 <= t0)
    return -1;
  const long cpus = sysconf(_SC_NPROCESSORS_ONLN);
  return double(i1 - i0) / double(t1 - t0) * double(cpus > 0 ? cpus : 1);
}

int local_processes()
{
  for (const char* name : {"OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS"})
  {
    const int n = std::atoi(env(name).c_str());
    if (n > 0)
      return n;
  }
  return 1;
}

std::string wait_policy_in_force()
{
  const std::string reason = env(reason_variable);
  const std::string policy = env("OMP_WAIT_POLICY"), spin = env("GOMP_SPINCOUNT");
  std::string set;
  if (!policy.empty())
    set = "OMP_WAIT_POLICY=" + policy;
  if (!spin.empty())
    set += (set.empty() ? "" : " ") + std::string("GOMP_SPINCOUNT=") + spin;
  if (set.empty())
    return reason.empty() ? "libgomp default" : "libgomp default (" + reason + ")";
  return set + (reason.empty() ? " (set by the user)" : " (chosen by viscol: " + reason + ")");
}

void choose_wait_policy_and_reexec(char** argv, int threads)
{
  if (!env("OMP_WAIT_POLICY").empty() || !env("GOMP_SPINCOUNT").empty() ||
      !env(reason_variable).empty())
    return;
  const int processes = local_processes();
  if (threads * processes <= 1)
    return;
  const WaitChoice c = choose_wait_policy(measure_idle_cores(0.1), threads, processes);
  if (c.variable.empty())
    return;
  setenv(c.variable.c_str(), c.value.c_str(), 1);
  setenv(reason_variable, c.reason.c_str(), 1);
  std::fflush(nullptr);
  execv("/proc/self/exe", argv);
  // Re-execution failed: libgomp keeps its default for this run; say so in the provenance.
  unsetenv(c.variable.c_str());
  setenv(reason_variable, "viscol could not re-execute itself with its choice", 1);
}
}  // namespace viscol
