// N copies of a task stepped together, with automatic reset (Gymnasium's "same-step" autoreset): when
// copy i terminates or truncates, its final observation is kept in final_observations() and the copy
// is reset at once, so observations() always holds the observation to act on. Optionally steps the
// copies over worker threads; results never depend on the thread count because each copy owns its
// RNG stream (copy i is seeded with DeriveSeed(seed, i)). A VectorEnv may hold copies first_copy ..
// first_copy + N - 1 of a larger batch (one rank's share): each is seeded as it would be in the whole.
#ifndef THOR_ENVS_VECTOR_ENV_H_
#define THOR_ENVS_VECTOR_ENV_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "thor/core/types.h"
#include "thor/envs/env.h"

namespace thor::envs {

class VectorEnv {
 public:
  using Factory = std::function<std::unique_ptr<Env>()>;

  // `num_threads` <= 1 steps every copy in the calling thread; `first_copy` is the batch-wide index
  // of copy 0.
  VectorEnv(const Factory& factory, int num_envs, int num_threads = 1, int first_copy = 0);
  ~VectorEnv();
  VectorEnv(const VectorEnv&) = delete;
  VectorEnv& operator=(const VectorEnv&) = delete;

  // Resets every copy; copy i uses seed DeriveSeed(seed, first_copy + i).
  void Reset(uint64_t seed);
  // Steps copy i with column i of `actions` (act_dim x N); resets copies that ended.
  void Step(const Eigen::Ref<const Mat>& actions);

  int num_envs() const;
  int obs_dim() const;
  int act_dim() const;
  Env& env(int i);
  const Env& env(int i) const;

  const Mat& observations() const;        // obs_dim x N: what to act on next
  const Mat& final_observations() const;  // obs_dim x N: last observation of copies that just ended
  const Vec& rewards() const;             // N: reward of the last step
  const std::vector<uint8_t>& terminated() const;
  const std::vector<uint8_t>& truncated() const;
  // Step index t of the observation in observations() (0 right after a reset).
  const std::vector<int>& time_steps() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace thor::envs

#endif  // THOR_ENVS_VECTOR_ENV_H_
