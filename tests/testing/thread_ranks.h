// A job of several ranks inside one test process: each rank is a thread with a Comm of its own, and
// the collectives pass their data through mailboxes, as MPI would between processes. For testing code
// that runs on every rank (sums over copies, rollouts) without mpirun.
#ifndef THOR_TESTING_THREAD_RANKS_H_
#define THOR_TESTING_THREAD_RANKS_H_

#include <functional>
#include <memory>

#include "thor/core/comm.h"

namespace thor::testing {

// Runs body(comm) on every rank of a job of `size` ranks, each in a thread of its own, and returns
// when all have returned (rethrowing the first failure). The dispatcher's Send/Receive are not
// provided.
void RunOnThreadRanks(int size, const std::function<void(Comm& comm)>& body);

}  // namespace thor::testing

#endif  // THOR_TESTING_THREAD_RANKS_H_
