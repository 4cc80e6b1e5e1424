// N copies of a task stepped together, with automatic reset. In the default same-step mode (Gymnasium's
// AutoresetMode.SAME_STEP), when copy i terminates or truncates, its final observation is kept in
// final_observations() (and its info in final_info(i)) and the copy is reset at once, so observations()
// always holds the observation to act on. In next-step mode (Gymnasium's default) the step that ends a
// copy returns its last observation and the next Step resets it instead of stepping it (reward 0, both
// flags false); in disabled mode a copy that ended must be reset with ResetCopies before it is stepped
// again (Step checks this). Optionally steps the
// copies over worker threads; results never depend on the thread count because each copy owns its
// RNG stream (copy i is seeded with DeriveSeed(seed, i)). A VectorEnv may hold copies first_copy ..
// first_copy + N - 1 of a larger batch (one rank's share): each is seeded as it would be in the whole.
#ifndef THOR_ENVS_VECTOR_ENV_H_
#define THOR_ENVS_VECTOR_ENV_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "thor/core/types.h"
#include "thor/envs/env.h"

namespace thor::envs {

enum class AutoresetMode { kSameStep, kNextStep, kDisabled };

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
  // Resets copy i when mask[i] != 0 (every copy when `mask` is empty): from seeds[i] when it has a
  // value, else continuing its own reset stream. The other copies keep their observation and flags.
  void ResetCopies(const std::vector<std::optional<uint64_t>>& seeds, const std::vector<uint8_t>& mask);
  // Steps copy i with column i of `actions` (act_dim x N) and autoresets as the mode says. A failure
  // in a worker thread is rethrown here once every block has finished.
  void Step(const Eigen::Ref<const Mat>& actions);

  // Takes effect from the next Step.
  void set_autoreset_mode(AutoresetMode mode);
  AutoresetMode autoreset_mode() const;

  int num_envs() const;
  int obs_dim() const;
  int act_dim() const;
  Env& env(int i);
  const Env& env(int i) const;

  const Mat& observations() const;        // obs_dim x N: what to act on next
  const Mat& final_observations() const;  // obs_dim x N: last observation of copies that just ended (same-step)
  // Info of the step that ended copy i, taken before its same-step reset when keep_final_infos is
  // set (off by default: env.info() allocates, and the policy search's Step allocates nothing).
  const Info& final_info(int i) const;
  void set_keep_final_infos(bool keep);
  // 1 for a copy whose last step ended it and that was not reset since (next-step and disabled modes).
  const std::vector<uint8_t>& ended() const;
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
