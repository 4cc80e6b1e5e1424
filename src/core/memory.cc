#include "thor/core/memory.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

namespace thor {
namespace {

constexpr double kUnknown = std::numeric_limits<double>::infinity();

// The number in `path`'s first word ("max" and unreadable files: unknown).
double ReadNumberFile(const std::string& path) {
  std::ifstream in(path);
  std::string word;
  if (!(in >> word) || word == "max") return kUnknown;
  char* end = nullptr;
  const double v = std::strtod(word.c_str(), &end);
  return end != word.c_str() ? v : kUnknown;
}

// The value in kB of `key:` in a /proc file such as /proc/meminfo, in bytes.
double ReadProcKb(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key + ":", 0) == 0) return 1024.0 * std::strtod(line.c_str() + key.size() + 1, nullptr);
  return kUnknown;
}

// The memory cgroup's limit less its usage: v2 (the process's own cgroup, then the root of the
// namespace, as containers mount it), then v1.
double CgroupRoom() {
  std::ifstream self("/proc/self/cgroup");
  std::string line, v2_path;
  while (std::getline(self, line))
    if (line.rfind("0::", 0) == 0) v2_path = line.substr(3);
  for (const std::string& dir : {"/sys/fs/cgroup" + v2_path, std::string("/sys/fs/cgroup")}) {
    const double limit = ReadNumberFile(dir + "/memory.max");
    if (limit != kUnknown) return std::max(0.0, limit - std::min(limit, ReadNumberFile(dir + "/memory.current")));
  }
  const double limit = ReadNumberFile("/sys/fs/cgroup/memory/memory.limit_in_bytes");
  // v1 writes a page-rounded 2^63 for "no limit"
  if (limit == kUnknown || limit > 1e18) return kUnknown;
  const double usage = ReadNumberFile("/sys/fs/cgroup/memory/memory.usage_in_bytes");
  return std::max(0.0, limit - (usage == kUnknown ? 0.0 : usage));
}

// An rlimit less what counts against it (`used`), unknown when unlimited.
double RlimitRoom(int resource, double used) {
  rlimit r{};
  if (::getrlimit(resource, &r) != 0 || r.rlim_cur == RLIM_INFINITY) return kUnknown;
  return std::max(0.0, double(r.rlim_cur) - (used == kUnknown ? 0.0 : used));
}

}  // namespace

double AvailableMemoryBytes() {
  double room = ReadProcKb("/proc/meminfo", "MemAvailable");
  room = std::min(room, CgroupRoom());
  room = std::min(room, RlimitRoom(RLIMIT_AS, ReadProcKb("/proc/self/status", "VmSize")));
  room = std::min(room, RlimitRoom(RLIMIT_DATA, ReadProcKb("/proc/self/status", "VmData")));
  return room;
}

int LocalRanks(int ranks) {
  for (const char* name : {"OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS", "SLURM_NTASKS_PER_NODE"}) {
    const char* value = std::getenv(name);
    if (value == nullptr) continue;
    const int n = std::atoi(value);
    if (n >= 1) return std::min(n, std::max(ranks, 1));
  }
  return std::max(ranks, 1);
}

std::string FormatBytes(double bytes) {
  const char* units[] = {"bytes", "kB", "MB", "GB", "TB", "PB", "EB"};
  int u = 0;
  while (bytes >= 1000 && u < 6) {
    bytes /= 1000;
    ++u;
  }
  char text[32];
  std::snprintf(text, sizeof(text), u == 0 ? "%.0f %s" : "%.1f %s", bytes, units[u]);
  return text;
}

double ResidentBytes() {
  std::ifstream in("/proc/self/statm");
  double size = 0, resident = 0;
  if (!(in >> size >> resident)) return std::nan("");
  return resident * double(::sysconf(_SC_PAGESIZE));
}

double PeakResidentBytes() {
  const double peak = ReadProcKb("/proc/self/status", "VmHWM");
  return peak == kUnknown ? std::nan("") : peak;
}

PeakResidentSampler::PeakResidentSampler(std::chrono::milliseconds period)
    : period_(period), kernel_peak_at_start_(PeakResidentBytes()), peak_(ResidentBytes()) {
  thread_ = std::thread([this] {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!wake_.wait_for(lock, period_, [this] { return stop_; })) Sample();
  });
}

PeakResidentSampler::~PeakResidentSampler() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

void PeakResidentSampler::Sample() const {
  const double now = ResidentBytes();
  double seen = peak_.load();
  while (now > seen && !peak_.compare_exchange_weak(seen, now)) {
  }
}

double PeakResidentSampler::PeakBytes() const {
  Sample();
  // a kernel peak above the one at the start was reached during the work: the exact figure
  const double kernel_peak = PeakResidentBytes();
  if (kernel_peak > kernel_peak_at_start_) return kernel_peak;
  return peak_.load();
}

}  // namespace thor
