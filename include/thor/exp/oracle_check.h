// The oracle's error where the learner goes (docs/method.md §11): Theorem 2's epsilon is
// |V^e_hat - V^e| on the states the learner visits, not on the expert's own states that the held-out
// accuracy of the fit measures. The check
//   1. samples states with their step index t from a chosen policy's own rollouts in the task: uniformly
//      random actions, the learner's initial policy (the one a run with a given config starts from),
//      or a saved policy (policy.bin, policy_iterNNNN.bin of checkpoint_every); `episodes` whole episodes are run
//      and `states` of their steps drawn uniformly without replacement (so a state is drawn with the
//      weight it has in a policy-search batch);
//   2. restores each (s, t) in the simulator (Env::SetState, with the time limit H - t from there, so
//      truncation and a sparse task's reward at H fall where they would) and rolls the stochastic
//      expert out `rollouts` times to H: V^e(s, t) = mean of sum_{i<H-t} gamma^i r_{t+i}, in the
//      rewards of the task the oracle was fitted on (the demonstrations' task: for SR-CartPole its
//      sparse reward, though the expert was trained on CartPole), with the oracle's discount; the
//      standard error per state is the rollouts' sample std / sqrt(rollouts);
//   3. compares the oracle's V^e_hat(s, t) (or V^e_hat(s) for a stationary oracle): mean and max
//      |error|, bias (mean signed error), RMSE and the mean standard error, overall and by step-index
//      bin, with the standard errors that the Monte-Carlo noise calls for (OracleErrorStats), and
//      Theorem 2's bound 2 gamma^k eps / (1 - gamma^k) with eps the mean and the max |error|.
// Rewards, as everywhere: V^e is a reward-to-go (the paper's cost is -reward); error = V^e_hat - V^e.
//
// Seeds (all from `seed`): the sampling episodes' resets DeriveSeed(seed, "check/sample_reset"), their
// actions "check/sample_actions", the draw of the states "check/sample_pick", the expert's actions
// "check/expert_actions" (one stream, in copy order) and the resets of its copies, chunk c,
// DeriveSeed(DeriveSeed(seed, "check/expert_reset"), c). Results do not depend on `num_threads`.
#ifndef THOR_EXP_ORACLE_CHECK_H_
#define THOR_EXP_ORACLE_CHECK_H_

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "thor/algos/oracle.h"
#include "thor/algos/policy_search.h"
#include "thor/core/config_fields.h"
#include "thor/core/json_config.h"
#include "thor/core/messages.h"
#include "thor/core/types.h"
#include "thor/envs/registry.h"
#include "thor/nn/obs_filter.h"
#include "thor/nn/policy.h"

namespace thor::exp {

// States drawn from a policy's rollouts: column j of `states` (the simulator's full state) and of
// `obs` (the raw observation there) was reached at step `time_steps[j]`.
struct SampledStates {
  Mat states;        // state_dim x n
  Mat obs;           // obs_dim x n
  IVec time_steps;   // n, each in [0, H)
  int episodes = 0;  // episodes run
  Index pool_steps = 0;  // steps they made, the pool the states were drawn from
  Vec episode_returns;   // undiscounted return of each episode
};

// Who acts while states are sampled: `policy` on its filtered observations (`update_filter`: the
// filter takes in every observation first, as in a run's first iteration), or, with no policy,
// uniformly random actions (Box action spaces must then be bounded).
struct StatePolicy {
  const nn::Policy* policy = nullptr;  // null: uniformly random actions
  nn::ObsFilter filter;                // the policy's observation filter
  bool update_filter = false;          // true for a fresh learner, false for a saved policy
};

// Runs `episodes` whole episodes on copies made by `make_env` (stepped together) and draws `states`
// of their steps uniformly without replacement, kept in the order they were visited. Throws
// thor::Error when the episodes make fewer steps than `states` (naming both) or when `source` does
// not fit the env.
SampledStates SampleStates(const envs::EnvFactory& make_env, const StatePolicy& source, int episodes,
                           int states, uint64_t seed, int num_threads = 1);

// At most this many env copies are stepped together for the expert's rollouts (the states are taken in
// chunks of whole states), which bounds the memory the copies hold.
inline constexpr int kOracleCheckMaxCopies = 2048;

// How far the expert's rollouts have got: `done` of `total` (states x rollouts) have ended, at H or by
// termination. Called after every step of the copies, so keep it cheap (ProgressLine redraws at most
// every 0.2 s).
using RolloutProgress = std::function<void(Index done, Index total)>;

// Monte-Carlo estimate of the expert's value at each sampled (s, t).
struct ExpertValues {
  Vec mean;        // n: mean discounted return to H of the rollouts from (s, t)
  Vec se;          // n: their sample std / sqrt(rollouts)
  Index env_steps = 0;  // steps of all rollouts
};

// `rollouts` (>= 2) rollouts of the stochastic `expert` (acting on `expert_filter`, frozen) from each
// state of `at`, on copies made by `make_env` whose time limit is `horizon` from step 0: copy state j
// is restored with the time limit horizon - t_j. Discounted by `discount`. Throws thor::Error when
// the expert or the states do not fit the env. `progress`, when given, follows the rollouts.
ExpertValues EstimateExpertValues(const envs::EnvFactory& make_env, const nn::Policy& expert,
                                  const nn::ObsFilter& expert_filter, const SampledStates& at,
                                  double discount, int horizon, int rollouts, uint64_t seed,
                                  int num_threads = 1, const RolloutProgress& progress = {});

// The oracle's error on a set of states (error = oracle - expert).
struct OracleErrorStats {
  int t_begin = 0, t_end = 0;  // step indices [t_begin, t_end) covered
  int states = 0;
  double mean_abs = 0;   // mean |error|
  double max_abs = 0;    // max |error|
  double bias = 0;       // mean error
  double rmse = 0;
  double mean_se = 0;    // mean standard error of the Monte-Carlo values
  double oracle_mean = 0;  // mean V^e_hat
  double expert_mean = 0;  // mean Monte-Carlo V^e
  // The Monte-Carlo values carry noise of their own, which |error| takes in: a state's |error| is
  // biased upward by it, and the max over states most of all. These say how far the figures above
  // can be trusted.
  double mean_abs_se = 0;     // standard error of mean_abs over the states (sample std / sqrt(n))
  double max_abs_se = 0;      // bootstrap standard error of max_abs (states resampled, kBootstrapDraws)
  double max_abs_beyond_noise = 0;  // max over states of |error| - 2 SE of that state's V^e, at least 0:
                                    // the largest error that the rollouts' noise cannot explain
  double rmse_noise_corrected = 0;  // sqrt(max(0, mean error^2 - mean SE^2)): the noise's share taken
                                    // out of the mean squared error (an unbiased correction)
};

// Bootstrap draws of the max |error|'s standard error (fixed seed: the check's numbers repeat).
constexpr int kBootstrapDraws = 1000;

// Theorem 2's bound 2 gamma^k eps / (1 - gamma^k) (tabular::StationaryBound) for one k. The theorem's
// eps bounds |V^e_hat - V*| uniformly; the check measures the error against the expert's value V^e on
// the sampled states, so these rows put a proxy for eps into the bound, not eps itself.
struct BoundRow {
  int horizon_k = 0;
  double with_mean_abs = 0;  // eps = the mean |error|
  double with_max_abs = 0;   // eps = the max |error|
};

struct OracleComparison {
  OracleErrorStats overall;
  std::vector<OracleErrorStats> bins;  // equal bins of [0, H) by step index (empty bins included)
  std::vector<BoundRow> bounds;        // per k
};

// Compares oracle values with Monte-Carlo expert values at states reached at `time_steps` (all in
// [0, horizon)); `bins` >= 1 equal bins of [0, horizon) with edges round(b H / bins).
OracleComparison CompareOracle(const Eigen::Ref<const Vec>& oracle_values, const ExpertValues& expert,
                               const Eigen::Ref<const IVec>& time_steps, int horizon, double discount,
                               int bins, const std::vector<int>& k_values);

// The whole check from files, as `thor oracle check` runs it.
struct OracleCheckConfig {
  std::string oracle;                // oracle file written by `thor oracle`
  std::string expert;                // the expert's policy file, or a run directory holding policy.bin
  std::string env;                   // task whose states are sampled ("": the oracle's task)
  int horizon = 0;                   // H; 0: the oracle's (any other value must equal it)
  std::string policy = "random";     // random | initial | a policy file or run directory (policy.bin)
  std::string run_config;            // initial: the run's config file ("": defaults on env and H)
  ConfigOverrides<algos::PolicySearchConfig> set;  // initial: overrides of that config (e.g. seed 3)
  int states = 200;                  // N states drawn
  int rollouts = 8;                  // M expert rollouts per state (>= 2)
  int episodes = 50;                 // sampling episodes whose steps the states are drawn from
  std::vector<int> k_values;         // k of Theorem 2's bound (empty: 1, 10, 50, 100 and H, up to H)
  int bins = 5;                      // step-index bins of [0, H)
  uint64_t seed = 0;                 // the check's seed
  int num_threads = 1;               // threads stepping the env copies (never changes the result)
  bool oracle_clip = false;          // check V^e clipped to its task's return range, as the runs
                                     // with the policy search's oracle_clip use it

  template <class Self, class Field>
  static void Fields(Self& c, Field&& field) {
    field("oracle", c.oracle);
    field("expert", c.expert);
    field("env", c.env);
    field("horizon", c.horizon, AtLeast(0));
    field("policy", c.policy);
    field("run_config", c.run_config);
    field("set", c.set);
    field("states", c.states, AtLeast(1));
    field("rollouts", c.rollouts, AtLeast(2));
    field("episodes", c.episodes, AtLeast(1));
    field("k_values", c.k_values, AtLeast(1));
    field("bins", c.bins, AtLeast(1));
    field("seed", c.seed);
    field("num_threads", c.num_threads, InRange(1, 256));
    field("oracle_clip", c.oracle_clip);
  }

  // False, with a message naming the field, its value and the expected range (the files are
  // checked when the check reads them).
  bool Validate(std::string* error) const;
  Json ToJson() const { return ConfigToJson(*this); }
};

struct OracleCheckReport {
  OracleCheckConfig config;  // as run, with horizon and k_values resolved
  std::string env;           // task the states were sampled on
  std::string value_env;     // task whose rewards V^e is estimated in (the oracle's)
  std::string policy_desc;   // what sampled the states
  bool time_input = true;    // the oracle's form: V^e(s, t) or stationary V^e(s)
  double discount = 0;       // the oracle's
  SampledStates sampled;
  Vec oracle_values;         // V^e_hat at the sampled states
  ExpertValues expert;
  OracleComparison comparison;
  double wall_s = 0;
  double peak_resident_bytes = 0;  // the process's resident set at its peak during the check (NaN: unknown)

  // Everything, per-state values included (keys: config, env, value_env, policy, oracle_form, ...).
  Json ToJson() const;
};

// Runs the check; throws thor::Error for bad input (file, key, value and expected range named).
// `progress`, when given, follows the expert's rollouts (the bulk of the check's time).
OracleCheckReport CheckOracle(const OracleCheckConfig& config, const MessageSink& say = {},
                              const RolloutProgress& progress = {});

// The report as the CLI's text: a header naming the oracle's form, the error table overall and by
// step-index bin, and the bound table.
std::string FormatOracleCheck(const OracleCheckReport& report);

}  // namespace thor::exp

#endif  // THOR_EXP_ORACLE_CHECK_H_
