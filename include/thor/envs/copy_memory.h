// The memory one env copy holds, measured rather than estimated: the growth of this process's resident
// set while it makes `copies` copies of a task in a VectorEnv (as the policy search and the oracle check
// hold them), resets them, and steps each `steps_per_copy` times with uniformly random actions, divided
// by the copies. The allocator's own bookkeeping moves a resident set too, so measure many copies (a
// thousand) in a process that holds little else (`thor env memory`).
#ifndef THOR_ENVS_COPY_MEMORY_H_
#define THOR_ENVS_COPY_MEMORY_H_

#include <cstdint>
#include <string>

#include "thor/envs/vector_env.h"

namespace thor::envs {

struct CopyMemory {
  std::string env;
  int copies = 0;
  long long steps = 0;       // env steps made, over all copies
  double made_bytes = 0;     // resident growth once the copies are made and reset
  double stepped_bytes = 0;  // resident growth once each has also made its steps

  double MadePerCopy() const { return copies > 0 ? made_bytes / copies : 0.0; }
  double PerCopy() const { return copies > 0 ? stepped_bytes / copies : 0.0; }
};

// Measures `copies` (>= 1) copies made by `make_env`, each stepped `steps_per_copy` (>= 0) times with
// actions uniform in the action space (0 on an unbounded Box coordinate). Throws thor::Error for
// copies < 1 or steps_per_copy < 0, and where the resident set cannot be read.
CopyMemory MeasureCopyMemory(const VectorEnv::Factory& make_env, int copies, int steps_per_copy, uint64_t seed = 0);

}  // namespace thor::envs

#endif  // THOR_ENVS_COPY_MEMORY_H_
