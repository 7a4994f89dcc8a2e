// How idle OpenMP threads wait between the parallel regions of a DEM step.
//
// libgomp reads OMP_WAIT_POLICY / GOMP_SPINCOUNT once, when the library loads, so the choice is
// made before any parallel region and applied by re-executing viscol with the variable set
// (docs/dem.md "Threads: how idle threads wait"). Why: on idle cores of a virtual machine
// spinning waits double the 2-thread rate of the dry bench (a sleeping vCPU takes tens of
// microseconds to wake, ~7 times per step); with a third job on the cores passive waits are
// 2-3x faster than spinning.
#pragma once

#include <string>

namespace viscol
{
struct WaitChoice
{
  std::string variable;  // "GOMP_SPINCOUNT" or "OMP_WAIT_POLICY"; empty: set nothing
  std::string value;
  std::string reason;    // one line for the log and summary.json
};

// Spin (bounded: GOMP_SPINCOUNT 1e5) when the cores idle now cover every thread of every process
// of this run on the node, with a margin of 0.3 core; otherwise passive. threads * processes <= 1
// needs no choice.
WaitChoice choose_wait_policy(double idle_cores, int threads, int local_processes);

// Idle cores over `seconds` from /proc/stat (idle + iowait share of all CPU time, times the
// online CPUs); negative if it cannot be read.
double measure_idle_cores(double seconds);

// Processes of this run on this node (OpenMPI / MPICH local size; 1 without MPI).
int local_processes();

// The wait policy in force and why, for provenance: the user's variable, viscol's choice, or
// libgomp's default.
std::string wait_policy_in_force();

// If the user set neither variable and threads > 1: measure, choose, set the variable and
// re-execute /proc/self/exe with the same arguments (never returns then). Returns otherwise,
// also when re-execution is impossible (the run goes on with libgomp's default).
void choose_wait_policy_and_reexec(char** argv, int threads);
}  // namespace viscol
