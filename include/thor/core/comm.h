// The ranks of one job and the few collectives the library needs. The algorithms depend on this
// interface, not on mpi.h: SerialComm is the one-rank job, and MpiComm (src/core/comm_mpi.cc,
// compiled only when the build finds MPI: CMake option THOR_MPI) is MPI's world communicator.
//
// A process is one of several ranks when a launcher (mpirun, srun) says so in its environment
// (OMPI_COMM_WORLD_SIZE, or PMI_SIZE / SLURM_NTASKS next to PMI_RANK / PMIX_RANK) and THOR_SERIAL is
// not set; WorldComm() then starts MPI on first use and ends it at exit.
#ifndef THOR_CORE_COMM_H_
#define THOR_CORE_COMM_H_

#include <cstdint>
#include <string>
#include <vector>

namespace thor {

class Comm {
 public:
  virtual ~Comm() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;

  // `all` receives every rank's `mine` concatenated in rank order, on every rank: rank r gives
  // counts[r] doubles (counts is the same on every rank).
  virtual void AllGather(const double* mine, const std::vector<int>& counts, double* all) = 0;
  // Rank 0's `text` on every rank.
  virtual void Broadcast(std::string* text) = 0;
  // Rank `root`'s `n` doubles at `data` on every rank.
  virtual void Broadcast(double* data, int n, int root) = 0;
  // A chain from rank to rank (a running sum passed on): `n` doubles to rank `dest`, which takes them
  // with ReceiveDoubles(this rank, ...); kept apart from the dispatcher's messages below.
  virtual void SendDoubles(int dest, const double* data, int n) = 0;
  virtual void ReceiveDoubles(int source, double* data, int n) = 0;
  virtual void Barrier() = 0;
  // Point to point, for a dispatcher: sends `message` to rank `dest`; Receive takes the next message
  // from any rank (blocking when `wait`, else returning false when none has arrived).
  virtual void Send(int dest, const std::vector<int64_t>& message) = 0;
  virtual bool Receive(std::vector<int64_t>* message, int* source, bool wait) = 0;
  // Ends every rank of the job with exit status `code` (after an error on one rank, the others would
  // wait for it forever).
  [[noreturn]] virtual void Abort(int code) = 0;
};

// The one-rank job.
Comm& SerialComm();

// Whether this build has MPI (THOR_MPI found it).
bool MpiBuilt();
// The number of ranks a launcher started this process among, from its environment; 1 when it was
// not launched as a rank, or when THOR_SERIAL is set (a sweep's child runs set it).
int LaunchedRanks();
// The job's communicator: MPI's world when LaunchedRanks() > 1 (MPI started on first use), else
// SerialComm(). Throws thor::Error when launched as several ranks by a build without MPI, saying how
// to build with it.
Comm& WorldComm();

// Items [BlockBegin(n, parts, p), BlockBegin(n, parts, p + 1)) are part p's of n items split into
// `parts` contiguous blocks of nearly equal size.
int BlockBegin(int items, int parts, int part);

}  // namespace thor

#endif  // THOR_CORE_COMM_H_
