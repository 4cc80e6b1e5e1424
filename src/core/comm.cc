#include "thor/core/comm.h"

#include <cstdlib>
#include <cstring>
#include <deque>
#include <memory>

#include "thor/core/check.h"
#include "thor/core/error.h"

namespace thor {

#if THOR_HAVE_MPI
std::unique_ptr<Comm> MakeMpiWorld();  // comm_mpi.cc
#endif

namespace {

class SerialCommImpl final : public Comm {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  void AllGather(const double* mine, const std::vector<int>& counts, double* all) override {
    THOR_CHECK_EQ(counts.size(), 1u);
    if (counts[0] > 0 && all != mine) std::memmove(all, mine, sizeof(double) * size_t(counts[0]));
  }
  void Broadcast(std::string*) override {}
  void Broadcast(double*, int, int root) override { THOR_CHECK_EQ(root, 0); }
  void SendDoubles(int, const double*, int) override { THOR_CHECK_MSG(false, "a one-rank job has no other rank"); }
  void ReceiveDoubles(int, double*, int) override { THOR_CHECK_MSG(false, "a one-rank job has no other rank"); }
  void Barrier() override {}
  void Send(int dest, const std::vector<int64_t>& message) override {
    THOR_CHECK_EQ(dest, 0);
    inbox_.push_back(message);
  }
  bool Receive(std::vector<int64_t>* message, int* source, bool wait) override {
    THOR_CHECK_MSG(!(wait && inbox_.empty()), "a one-rank job waits for a message nobody sends");
    if (inbox_.empty()) return false;
    *message = inbox_.front();
    inbox_.pop_front();
    *source = 0;
    return true;
  }
  [[noreturn]] void Abort(int code) override { std::exit(code); }

 private:
  std::deque<std::vector<int64_t>> inbox_;
};

int EnvInt(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::atoi(v) : 0;
}

}  // namespace

Comm& SerialComm() {
  static SerialCommImpl comm;
  return comm;
}

bool MpiBuilt() { return THOR_HAVE_MPI != 0; }

int LaunchedRanks() {
  if (std::getenv("THOR_SERIAL") != nullptr) return 1;
  int size = EnvInt("OMPI_COMM_WORLD_SIZE");
  const bool is_rank = std::getenv("PMI_RANK") != nullptr || std::getenv("PMIX_RANK") != nullptr;
  if (size == 0 && is_rank) size = EnvInt("PMI_SIZE");
  if (size == 0 && is_rank) size = EnvInt("SLURM_NTASKS");
  return size > 1 ? size : 1;
}

Comm& WorldComm() {
  const int ranks = LaunchedRanks();
  if (ranks <= 1) return SerialComm();
#if THOR_HAVE_MPI
  static std::unique_ptr<Comm> world = MakeMpiWorld();
  return *world;
#else
  throw Error(Str("this process was launched as one of ", ranks,
                  " ranks (mpirun or srun), but thor was built without MPI; install libopenmpi-dev and "
                  "openmpi-bin, then configure with -DTHOR_MPI=ON (or run without the launcher)"));
#endif
}

int BlockBegin(int items, int parts, int part) {
  THOR_CHECK_GT(parts, 0);
  return static_cast<int>(static_cast<int64_t>(items) * part / parts);
}

}  // namespace thor
