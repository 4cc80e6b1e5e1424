// The memory a process can still allocate, for checking a run's needs before it allocates them
// (an allocation the machine cannot serve would otherwise end the process with std::bad_alloc), and
// the memory it holds: its resident set now and at its peak over a stretch of work.
#ifndef THOR_CORE_MEMORY_H_
#define THOR_CORE_MEMORY_H_

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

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

// This process's resident set in bytes (/proc/self/statm); NaN where it cannot be read.
double ResidentBytes();

// The peak of this process's resident set since it started (VmHWM of /proc/self/status); NaN where it
// cannot be read.
double PeakResidentBytes();

// The peak resident set while it is alive: a thread samples ResidentBytes() every `period`, and the
// kernel's own peak is taken instead when the work raised it (then it is exact). The kernel's peak is
// never reset, so that the process's own figure (getrusage, /usr/bin/time) stays whole.
class PeakResidentSampler {
 public:
  explicit PeakResidentSampler(std::chrono::milliseconds period = std::chrono::milliseconds(20));
  ~PeakResidentSampler();
  PeakResidentSampler(const PeakResidentSampler&) = delete;
  PeakResidentSampler& operator=(const PeakResidentSampler&) = delete;

  // The peak so far, in bytes (NaN where the resident set cannot be read).
  double PeakBytes() const;

 private:
  void Sample() const;

  std::chrono::milliseconds period_;
  double kernel_peak_at_start_;
  mutable std::atomic<double> peak_;  // the largest sample
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;  // under mutex_
  std::thread thread_;
};

}  // namespace thor

#endif  // THOR_CORE_MEMORY_H_
