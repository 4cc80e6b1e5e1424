// MPI's world communicator (compiled only when the build finds MPI), on MPI's C API: the C++
// bindings Open MPI's mpi.h would pull into a C++ file are skipped.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <memory>

#include "thor/core/check.h"
#include "thor/core/comm.h"

namespace thor {
namespace {

constexpr int kMessageTag = 7;
constexpr int kChainTag = 8;  // SendDoubles: never taken by the dispatcher's Receive

class MpiComm final : public Comm {
 public:
  MpiComm() {
    int initialized = 0;
    MPI_Initialized(&initialized);
    if (!initialized) {
      // MPI is called from the main thread only (the worker threads of a run never call it)
      int provided = 0;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
      owns_ = true;
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiComm() override {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (owns_ && !finalized) MPI_Finalize();
  }

  int rank() const override { return rank_; }
  int size() const override { return size_; }

  void AllGather(const double* mine, const std::vector<int>& counts, double* all) override {
    THOR_CHECK_EQ(int(counts.size()), size_);
    displs_.resize(counts.size());
    int at = 0;
    for (size_t r = 0; r < counts.size(); ++r) {
      displs_[r] = at;
      at += counts[r];
    }
    MPI_Allgatherv(mine, counts[size_t(rank_)], MPI_DOUBLE, all, counts.data(), displs_.data(), MPI_DOUBLE,
                   MPI_COMM_WORLD);
  }

  void Broadcast(std::string* text) override {
    long long n = static_cast<long long>(text->size());
    MPI_Bcast(&n, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
    text->resize(size_t(n));
    if (n > 0) MPI_Bcast(text->data(), int(n), MPI_CHAR, 0, MPI_COMM_WORLD);
  }

  void Broadcast(double* data, int n, int root) override { MPI_Bcast(data, n, MPI_DOUBLE, root, MPI_COMM_WORLD); }

  void SendDoubles(int dest, const double* data, int n) override {
    MPI_Send(data, n, MPI_DOUBLE, dest, kChainTag, MPI_COMM_WORLD);
  }

  void ReceiveDoubles(int source, double* data, int n) override {
    MPI_Recv(data, n, MPI_DOUBLE, source, kChainTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  }

  void Barrier() override { MPI_Barrier(MPI_COMM_WORLD); }

  void Send(int dest, const std::vector<int64_t>& message) override {
    MPI_Send(message.data(), int(message.size()), MPI_INT64_T, dest, kMessageTag, MPI_COMM_WORLD);
  }

  bool Receive(std::vector<int64_t>* message, int* source, bool wait) override {
    MPI_Status status;
    if (wait) {
      MPI_Probe(MPI_ANY_SOURCE, kMessageTag, MPI_COMM_WORLD, &status);
    } else {
      int flag = 0;
      MPI_Iprobe(MPI_ANY_SOURCE, kMessageTag, MPI_COMM_WORLD, &flag, &status);
      if (!flag) return false;
    }
    int count = 0;
    MPI_Get_count(&status, MPI_INT64_T, &count);
    message->resize(size_t(count));
    MPI_Recv(message->data(), count, MPI_INT64_T, status.MPI_SOURCE, kMessageTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    *source = status.MPI_SOURCE;
    return true;
  }

  [[noreturn]] void Abort(int code) override {
    MPI_Abort(MPI_COMM_WORLD, code);
    std::_Exit(code);
  }

 private:
  int rank_ = 0, size_ = 1;
  bool owns_ = false;
  std::vector<int> displs_;
};

}  // namespace

std::unique_ptr<Comm> MakeMpiWorld() { return std::make_unique<MpiComm>(); }

}  // namespace thor
