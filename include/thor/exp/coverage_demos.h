// Coverage demonstrations (docs/method.md §10, step 3): expert episodes that start where a perturbed
// expert goes rather than where the task resets, so that the oracle fitted on them has seen the states
// a learner reaches early, while every recorded step is still the expert's own. Theorem 2's epsilon
// is the oracle's error on the states the learner visits, and the expert's own demonstrations never
// visit most of them.
//
// Each coverage episode:
//   1. a source episode of the perturbed expert from a reset of the task: a level u ~ U(0, 1) is drawn
//      for the episode; at each step, with probability u * epsilon a uniformly random action, else the
//      stochastic expert's action plus Gaussian noise of std u * action_noise times the half-range of
//      each action dimension (Box spaces only), so that the sources spread from the expert's own
//      states (u near 0) to far from them;
//   2. one step index t of that episode drawn uniformly (a state counts with its weight in a batch);
//   3. the env restored there (Env::Restore: the full simulator state and the step count t, so the time
//      limit and a sparse task's reward at H fall where they would), and the stochastic expert, unperturbed,
//      rolled out from it to the end of the episode (or for max_steps steps). The episode is recorded
//      from step t: its first observation is the one the source saw at t, its time_steps run t, t + 1, ...
// The stochastic expert acts, as in the ordinary demonstrations, because the oracle is fitted to the
// value of the expert whose demonstrations it has, and the oracle check measures it against that
// same stochastic expert.
//
// Seeds: source episode e resets with DeriveSeed(seed, "demos/coverage/reset/<e>") (stored as the
// episode's seed); the levels, perturbations, source actions and the draws of t come from
// DeriveSeed(seed, "demos/coverage/source"); the expert's actions from the recorded point on from
// DeriveSeed(seed, "demos/coverage/expert_actions").
#ifndef THOR_EXP_COVERAGE_DEMOS_H_
#define THOR_EXP_COVERAGE_DEMOS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "thor/core/config_fields.h"
#include "thor/data/demonstrations.h"
#include "thor/envs/env.h"
#include "thor/nn/obs_filter.h"
#include "thor/nn/policy.h"

namespace thor::exp {

// Which share of the demonstrations start where a perturbed expert goes, and how it is perturbed.
struct CoverageConfig {
  double fraction = 0.0;      // share of the demonstration steps in coverage episodes; 0: none (default)
  double action_noise = 0.0;  // largest noise std on the source's actions, in half-ranges of the action
                              // space (Box spaces)
  double epsilon = 0.0;       // largest probability of a uniformly random action per source step
  int max_steps = 0;          // cut each coverage episode after this many of the expert's steps (its
                              // value there bootstrapped by the TD fit), so that a budget of steps holds
                              // more starting states on a long horizon; 0: to the episode's end

  template <class Self, class Field>
  static void Fields(Self& c, Field&& field) {
    field("fraction", c.fraction, Range{0, 1, false, true});
    field("action_noise", c.action_noise, AtLeast(0));
    field("epsilon", c.epsilon, InRange(0, 1));
    field("max_steps", c.max_steps, AtLeast(0));
  }

  bool enabled() const { return fraction > 0; }
  // False, with a message, for values out of range or an enabled config that perturbs nothing.
  bool Validate(std::string* error) const;
  Json ToJson() const { return ConfigToJson(*this); }
};

// What the coverage episodes did, for the pipeline's message.
struct CoverageSummary {
  int episodes = 0;
  int64_t steps = 0;          // recorded (the expert's) steps
  int64_t source_steps = 0;   // steps of the perturbed source episodes, not recorded
  double start_t_mean = 0;    // mean step index the episodes start at
  int terminated = 0;         // episodes that ended in an absorbing state before H
  int cut = 0;                // episodes cut at max_steps
};

// Coverage episodes of the stochastic `policy` (acting on its frozen `filter`) on `env` until at least
// `min_steps` steps are recorded, with ids from `first_id`. `env` needs a bounded action space when
// epsilon > 0 and a Box one when action_noise > 0. Throws thor::Error for a config that does not
// validate or a policy that does not fit the env.
std::vector<data::Episode> RollOutCoverage(envs::Env& env, const nn::Policy& policy, const nn::ObsFilter& filter,
                                           const CoverageConfig& config, int64_t min_steps, uint64_t seed,
                                           int64_t first_id, CoverageSummary* summary = nullptr);

}  // namespace thor::exp

#endif  // THOR_EXP_COVERAGE_DEMOS_H_
