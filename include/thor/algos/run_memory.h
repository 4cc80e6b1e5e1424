// The memory a policy-search run allocates, estimated from its config before it allocates any, so
// that a size the machine cannot hold (a batch, a horizon or networks too large) is refused with a
// message naming the setting instead of ending the process with std::bad_alloc. The estimate is a
// lower bound (the buffers and vectors the loop is sure to hold, not every temporary), so a run it
// refuses could not have run.
#ifndef THOR_ALGOS_RUN_MEMORY_H_
#define THOR_ALGOS_RUN_MEMORY_H_

#include <string>

#include "thor/algos/policy_search.h"

namespace thor::algos {

// Bytes one process of the run holds at least, by what causes them.
struct RunMemory {
  double rollout = 0;   // each of its env copies' step buffers: timesteps_per_batch / num_envs + 2 H steps
  double update = 0;    // the batch's per-step terms and the networks' activations over its steps
  double networks = 0;  // policy and critic parameters and the update's parameter-sized vectors
  double total() const { return rollout + update + networks; }
};

// The need of one of `ranks` processes of the resolved `config` on a task of `obs_dim` observations
// and the action space `actions`.
RunMemory EstimateRunMemory(const PolicySearchConfig& config, int obs_dim, const envs::Space& actions, int ranks = 1);

// "" when `need` fits in `available` bytes; else why not, naming the settings behind the largest
// part and what to lower (`ranks_here`: the ranks sharing this machine's memory).
std::string MemoryShortfall(const PolicySearchConfig& config, const RunMemory& need, double available,
                            int ranks_here = 1);

}  // namespace thor::algos

#endif  // THOR_ALGOS_RUN_MEMORY_H_
