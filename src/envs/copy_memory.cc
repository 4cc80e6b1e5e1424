#include "thor/envs/copy_memory.h"

#include <cmath>

#include "thor/core/error.h"
#include "thor/core/format.h"
#include "thor/core/memory.h"
#include "thor/core/rng.h"

namespace thor::envs {

CopyMemory MeasureCopyMemory(const VectorEnv::Factory& make_env, int copies, int steps_per_copy, uint64_t seed) {
  Require(copies >= 1, Str("env memory: copies must be >= 1, got ", copies));
  Require(steps_per_copy >= 0, Str("env memory: steps must be >= 0, got ", steps_per_copy));
  const double start = ResidentBytes();
  Require(std::isfinite(start), "env memory: this system does not show the resident set (/proc/self/statm)");
  CopyMemory out;
  out.copies = copies;
  VectorEnv vec(make_env, copies);
  vec.Reset(seed);
  out.env = vec.env(0).id();
  out.made_bytes = ResidentBytes() - start;

  // uniform actions, drawn once per step for every copy
  const Space& space = vec.env(0).action_space();
  Mat actions = Mat::Zero(space.dim(), copies);
  Rng rng(DeriveSeed(seed, "env_memory/actions"));
  for (int t = 0; t < steps_per_copy; ++t) {
    for (int i = 0; i < copies; ++i) {
      if (space.is_discrete()) {
        actions(0, i) = double(rng.UniformInt(uint64_t(space.n)));
        continue;
      }
      for (Index r = 0; r < actions.rows(); ++r)
        if (std::isfinite(space.low[r]) && std::isfinite(space.high[r]))
          actions(r, i) = rng.Uniform(space.low[r], space.high[r]);
    }
    vec.Step(actions);
    out.steps += copies;
  }
  out.stepped_bytes = ResidentBytes() - start;
  return out;
}

}  // namespace thor::envs
