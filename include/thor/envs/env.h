// The environment API, in Gymnasium's shape (Gymnasium 1.4.0 semantics, docs/tasks.md §1):
// Reset(seed) gives the first observation; Step(action) gives reward, terminated, truncated and the
// next observation. The time limit H is part of the task (Gymnasium's TimeLimit): Step counts calls
// since Reset and sets `truncated` when the count reaches the horizon, whether or not the step also
// terminated. `terminated` means an absorbing state (value 0 afterwards); `truncated` the time limit.
//
// Actions are passed as a vector for both kinds of space: a Discrete(n) action is one element holding
// the integer index. Observations are double vectors; tasks whose Gymnasium observation is float32
// store the float32 values exactly.
#ifndef THOR_ENVS_ENV_H_
#define THOR_ENVS_ENV_H_

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "thor/core/rng.h"
#include "thor/core/types.h"

namespace thor::envs {

enum class SpaceKind { kDiscrete, kBox };

// Observation or action space: Discrete(n) or Box(low, high).
struct Space {
  SpaceKind kind = SpaceKind::kBox;
  int n = 0;  // number of discrete values (kDiscrete)
  Vec low;    // lower bounds (kBox; may hold -inf)
  Vec high;   // upper bounds (kBox; may hold +inf)

  static Space Discrete(int n);
  static Space Box(Vec low, Vec high);

  // Number of doubles one element occupies: 1 for Discrete, the dimension for Box.
  int dim() const { return kind == SpaceKind::kDiscrete ? 1 : static_cast<int>(low.size()); }
  bool is_discrete() const { return kind == SpaceKind::kDiscrete; }
  // Whether `x` is a valid element (an integer in [0, n) for Discrete; within bounds for Box).
  bool Contains(const Eigen::Ref<const Vec>& x) const;
  // "Discrete(3)" or "Box(4, low=[...], high=[...])".
  std::string ToString() const;
};

// Outcome of one step. The observation is written to the caller's buffer.
struct StepResult {
  double reward = 0.0;
  bool terminated = false;  // absorbing: failure or success
  bool truncated = false;   // the time limit H was reached
};

// Static description of a registered task.
struct EnvSpec {
  std::string id;                 // e.g. "CartPole-v1"
  int max_episode_steps = 0;      // default horizon H
  double reward_threshold = 0.0;  // Gymnasium's "solved" threshold (NaN if none)
  std::string reference;          // where the dynamics come from
  std::string reward_summary;     // one line on the reward definition
  std::string dense_twin;         // for sparse-reward tasks: the dense task an expert trains on
  // Bounds of one step's reward under the default options (Gymnasium's reward_range is (-inf, inf)
  // for every task; these are tighter where the task allows it).
  double reward_min = -std::numeric_limits<double>::infinity();
  double reward_max = std::numeric_limits<double>::infinity();
  // Every step's reward is 0 but the one that reaches the time limit (the sparse-reward tasks): the
  // bounds above then hold for that step alone (envs/return_range.h).
  bool reward_at_horizon_only = false;
  // Gymnasium's observation dtype is float32 (the observations are float32 values); else float64.
  bool float32_observations = false;
};

// Named extra values of the last step (Gymnasium's info dict), e.g. reward components.
using Info = std::vector<std::pair<std::string, double>>;

class Env {
 public:
  virtual ~Env() = default;

  // Gymnasium's reset(seed=...): restarts the reset stream from `seed`, draws a start state.
  void Reset(uint64_t seed, Eigen::Ref<Vec> obs);
  // Gymnasium's reset() without a seed: continues the current stream.
  void Reset(Eigen::Ref<Vec> obs);
  // One step with the time limit: `truncated` once `elapsed_steps() >= horizon()`.
  StepResult Step(const Eigen::Ref<const Vec>& action, Eigen::Ref<Vec> obs);
  // The bare dynamics, as the unwrapped Gymnasium env: no step count, never truncated.
  StepResult StepRaw(const Eigen::Ref<const Vec>& action, Eigen::Ref<Vec> obs);

  const EnvSpec& spec() const { return spec_; }
  const std::string& id() const { return spec_.id; }
  const Space& observation_space() const { return observation_space_; }
  const Space& action_space() const { return action_space_; }
  int obs_dim() const { return observation_space_.dim(); }
  int act_dim() const { return action_space_.dim(); }
  int horizon() const { return horizon_; }
  // Overrides the time limit H (> 0); takes effect from the next step.
  void set_horizon(int horizon);
  int elapsed_steps() const { return elapsed_steps_; }

  // Full simulator state (the replay state; excludes the step count and the RNG).
  virtual int state_dim() const = 0;
  virtual Vec GetState() const = 0;
  // Sets the simulator state; the step count is left unchanged. The caller validates the length.
  virtual void SetState(const Eigen::Ref<const Vec>& state) = 0;
  // Everything the continuation of a trajectory depends on: the replay state plus what a simulator
  // carries between steps beyond it (MuJoCo's time, actuator activations and the constraint solver's
  // warm start). The default is the replay state, which is all a task without such history has.
  virtual int full_state_dim() const { return state_dim(); }
  virtual Vec GetFullState() const { return GetState(); }
  // Sets the full state; the step count is left unchanged. The caller validates the length.
  virtual void SetFullState(const Eigen::Ref<const Vec>& full_state) { SetState(full_state); }
  // Puts the env back at a point of a trajectory: the full state (GetFullState) and the step count
  // `elapsed_steps` in [0, horizon()), so that the time limit, and a sparse task's reward at H, fall
  // where they would have. Stepping on with the trajectory's actions reproduces its rewards, flags and
  // observations bit for bit. `Observe` right after it may differ from the observation the trajectory
  // showed there where a task observes quantities MuJoCo derives during a step (constraint forces):
  // callers that need that observation keep it. Throws thor::Error for a wrong length or step count.
  void Restore(const Eigen::Ref<const Vec>& full_state, int elapsed_steps);
  // Observation of the current state.
  virtual void Observe(Eigen::Ref<Vec> obs) const = 0;
  // Extra values of the last step or reset (reward components and the like).
  virtual Info info() const { return {}; }
  // Names of the state components, for CSV headers ("x", "x_dot", ...).
  virtual std::vector<std::string> state_names() const;

 protected:
  Env(EnvSpec spec, Space observation_space, Space action_space);
  // Draws a start state with `rng`.
  virtual void DoReset(Rng& rng) = 0;
  // Advances the dynamics; returns reward and termination (truncated is set by Step).
  virtual StepResult DoStep(const Eigen::Ref<const Vec>& action) = 0;
  // Hook after the time-limit bookkeeping of Step (sparse-reward tasks set their reward here).
  virtual void AfterTimeLimit(StepResult* /*result*/) {}

  Rng& rng() { return rng_; }

 private:
  friend class SparseRewardEnv;  // drives its base task's DoReset/DoStep directly

  EnvSpec spec_;
  Space observation_space_;
  Space action_space_;
  int horizon_ = 0;
  int elapsed_steps_ = 0;
  Rng rng_;
};

}  // namespace thor::envs

#endif  // THOR_ENVS_ENV_H_
