// The memory a process can still allocate, for checking a run's needs before it allocates them
// (an allocation the machine cannot serve would otherwise end the process with std::bad_alloc).
#ifndef THOR_CORE_MEMORY_H_
#define THOR_CORE_MEMORY_H_

#include <string>

namespace thor {

// Bytes this process can still allocate, the least of: the system's MemAvailable (/proc/meminfo),
// its memory cgroup's limit less its usage (v2, or v1's), and the address-space and data rlimits
// less what the process has mapped. Infinity when none of them is known.
double AvailableMemoryBytes();

// The ranks of an MPI job on this machine, which share its memory: Open MPI's, MPICH's or Slurm's
// count of local ranks, else `ranks` (all of them, the cautious guess).
int LocalRanks(int ranks);

// "1.5 GB", "320 MB", "12 kB" (powers of 1000).
std::string FormatBytes(double bytes);

}  // namespace thor

#endif  // THOR_CORE_MEMORY_H_
