// Training the oracle V^e from expert demonstrations by TD learning (docs/method.md §9, the authors'
// procedure); the network oracle it produces is algos/mlp_oracle.h, its file algos/oracle_file.h.
//
// Network: input (raw observation, step index t) standardised by the training demonstrations' mean and
// std; one hidden layer of 64 tanh units; linear output; MSE + l2 * sum of squared weights (biases
// free); Adam; minibatches of 32; Glorot-uniform weights, zero biases.
// Schedule (method td-schedule): Monte-Carlo discounted returns for 10 epochs, then TD fits with
// lookahead n = 49, 47, ..., 3, 1 (5 epochs each) on the targets
//   y_t = sum_{i<m} gamma^i r_{t+i} + gamma^m f(s_{t+m}, t+m),   m = min(n, T - t),
// with f frozen at the start of each stage. The lookahead is cut at the path end; the value there is 0
// when the path is finished (terminated, or reached the horizon H, after which the value is 0, docs/method.md §1.2),
// and f(s_T) otherwise (a demonstration cut before H; its Monte-Carlo return takes 0 there).
// Options: method td0 (stages of n = 1 only, from the initial network) and mc (Monte-Carlo only).
//
// Choice of this project (the authors' procedure does not say): targets are standardised by the training set's
// Monte-Carlo returns (mean and std, fixed for the whole fit) and the network predicts the standardised
// value, so that Adam's step size suits tasks whose returns are O(100). `standardize_targets = false`
// gives the literal procedure.
//
// Reward convention: V^e is a reward-to-go (the paper's cost-to-go is -V^e).
#ifndef THOR_ALGOS_ORACLE_FIT_H_
#define THOR_ALGOS_ORACLE_FIT_H_

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "thor/algos/mlp_oracle.h"
#include "thor/algos/oracle.h"
#include "thor/core/config_fields.h"
#include "thor/core/enum_names.h"
#include "thor/core/json_config.h"
#include "thor/core/types.h"
#include "thor/data/demonstrations.h"
#include "thor/nn/adam.h"

namespace thor::algos {

// The oracle form of a task when the user does not choose one: V^e(s, t) where the task's reward
// depends on t (the sparse-reward tasks: +1 only on reaching H, so the value is a function of t), and
// the stationary V^e(s) everywhere else, the form the Figure 1 measurements favour on every task whose
// reward does not depend on t (on Acrobot and MountainCar the time-input form overvalues the states of
// a failing policy, and THOR with k < H fails where it does not with V^e(s); docs/results/fig1a, fig1c,
// fig1d); Figure 1b chose V^e(s, t) on SR-CartPole. Tasks outside the built-in registry count as not
// depending on t.
bool DefaultTimeInput(const std::string& env_id);

// ------------------------------------------------------------------------------------------------
// Targets over one path (pure functions). `values` has T + 1 entries: f at s_0 .. s_T, where the last
// entry is the value after the path end (0 for a finished path).

// n-step targets y_t = sum_{i<m} gamma^i r_{t+i} + gamma^m values[t+m], m = min(n, T - t); n >= 1.
void NStepTargets(const Eigen::Ref<const Vec>& rewards, const Eigen::Ref<const Vec>& values,
                  double discount, int lookahead, Eigen::Ref<Vec> targets);

// Monte-Carlo discounted returns G_t = sum_{i<T-t} gamma^i r_{t+i} + gamma^{T-t} end_value.
void DiscountedReturns(const Eigen::Ref<const Vec>& rewards, double discount, double end_value,
                       Eigen::Ref<Vec> returns);

// Targets of one demonstrated episode: `values` holds f at s_0 .. s_T (T + 1 entries); they are
// replaced by 0 at step indices >= horizon and at s_T when the episode is finished (terminated or at
// the horizon). lookahead >= 1 gives NStepTargets; lookahead = 0 the Monte-Carlo returns (0 after
// the path end, whatever `values` holds).
void EpisodeTargets(const data::Episode& episode, int horizon, const Eigen::Ref<const Vec>& values,
                    double discount, int lookahead, Eigen::Ref<Vec> targets);

// The lookaheads of the TD schedule: max, max - stride, ..., down to 1 (or the last value >= 1 and
// then 1), e.g. 49, 47, ..., 3, 1.
std::vector<int> TdScheduleLookaheads(int max_lookahead, int stride);

// ------------------------------------------------------------------------------------------------

enum class OracleFitMethod { kTdSchedule, kTd0, kMonteCarlo };

}  // namespace thor::algos

namespace thor {
template <>
struct EnumTable<algos::OracleFitMethod> {
  static constexpr const char* kWhat = "oracle fit method";
  static constexpr std::array<std::pair<algos::OracleFitMethod, const char*>, 3> kNames{
      {{algos::OracleFitMethod::kTdSchedule, "td-schedule"},
       {algos::OracleFitMethod::kTd0, "td0"},
       {algos::OracleFitMethod::kMonteCarlo, "mc"}}};
};
}  // namespace thor

namespace thor::algos {

struct OracleFitConfig {
  OracleFitMethod method = OracleFitMethod::kTdSchedule;
  double discount = 0.995;         // gamma of V^e: use the policy search's (docs/method.md §9)
  int hidden = 64;                 // tanh units of the one hidden layer
  double l2 = 1e-5;                // weight of the sum of squared weights in the loss
  nn::AdamConfig adam;             // Adam (lr 1e-3 default)
  int minibatch = 32;              // minibatch size
  int mc_epochs = 10;              // epochs of the Monte-Carlo stage (td-schedule and mc)
  int td_epochs = 5;               // epochs of each TD stage
  int max_lookahead = 49;          // first lookahead of the TD schedule
  int lookahead_stride = 2;        // decrease of the lookahead between stages
  int td0_stages = 30;             // number of n = 1 stages of method td0
  bool standardize_targets = true; // predict standardised values (see the file comment)
  // V^e(s, t) (docs/method.md §8.2, the authors') or V^e(s) (the paper's stationary oracle). Demonstrations that
  // end at the goal tie late t to states near it, and a learner far from the goal at a late t is
  // then credited by t alone: a time-input oracle extrapolates to t the expert never reached.
  bool time_input = true;
  double holdout_fraction = 0.2;   // share of episodes held out for the accuracy report
  uint64_t seed = 0;               // split, init and minibatch order

  template <class Self, class Field>
  static void Fields(Self& c, Field&& field) {
    field("method", c.method);
    field("discount", c.discount, Range{0, 1, /*lo_open=*/true, /*hi_open=*/false});
    field("hidden", c.hidden, AtLeast(1));
    field("l2", c.l2, AtLeast(0));
    field("learning_rate", c.adam.learning_rate, Positive());
    field("beta1", c.adam.beta1, Range{0, 1, /*lo_open=*/false, /*hi_open=*/true});
    field("beta2", c.adam.beta2, Range{0, 1, /*lo_open=*/false, /*hi_open=*/true});
    field("epsilon", c.adam.epsilon, Positive());
    field("minibatch", c.minibatch, AtLeast(1));
    field("mc_epochs", c.mc_epochs, AtLeast(0));
    field("td_epochs", c.td_epochs, AtLeast(1));
    field("max_lookahead", c.max_lookahead, AtLeast(1));
    field("lookahead_stride", c.lookahead_stride, AtLeast(1));
    field("td0_stages", c.td0_stages, AtLeast(1));
    field("standardize_targets", c.standardize_targets);
    field("time_input", c.time_input);
    field("holdout_fraction", c.holdout_fraction, Range{0, 1, /*lo_open=*/false, /*hi_open=*/true});
    field("seed", c.seed);
  }

  bool Validate(std::string* error) const;
  Json ToJson() const { return ConfigToJson(*this); }
  // Reads the keys above from `j` over the defaults and validates; `where` names the source.
  static OracleFitConfig FromJson(const Json& j, const std::string& where);
};

// Accuracy of V^e against the discounted Monte-Carlo returns of a set of episodes (every state
// s_t with t < T). An episode cut before its end (not data::Episode::Finished: a coverage episode's
// max_steps) is left out: its return after the cut is not known, and a Monte-Carlo return that takes
// 0 there would count the oracle's bootstrapped value as its error.
struct OracleAccuracy {
  int episodes = 0;          // episodes measured
  int cut_episodes = 0;      // of the set, left out as cut
  int64_t states = 0;
  double rmse = 0.0;
  double mae = 0.0;
  double r2 = 0.0;           // 1 - SSE / SST (SST about the set's own mean return)
  double return_mean = 0.0;  // mean MC return of the set
  double return_std = 0.0;
  // RMSE per bin of step indices [bin_edges[i], bin_edges[i+1]); empty bins have states 0.
  std::vector<int> bin_edges;
  std::vector<double> bin_rmse;
  std::vector<int64_t> bin_states;

  Json ToJson() const;
};

// One stage of the fit.
struct OracleStageLog {
  std::string name;     // "mc", "td49", ..., "td1"
  int lookahead = 0;    // 0 for mc
  int epochs = 0;
  double train_loss = 0.0;     // mean minibatch MSE (standardised units) of the last epoch
  double holdout_rmse = 0.0;   // against held-out MC returns after the stage (NaN without holdout)
};

struct OracleFitResult {
  MlpOracle oracle;
  std::vector<int> train_episodes;    // indices into demos.episodes
  std::vector<int> holdout_episodes;
  OracleAccuracy train_accuracy;
  OracleAccuracy holdout_accuracy;    // episodes = 0 without holdout
  std::vector<OracleStageLog> stages;

  Json ToJson() const;  // everything but the network
};

// Accuracy of `oracle` on the episodes `which` of `demos` (all if empty) with `bins` step-index bins
// over [0, horizon).
OracleAccuracy EvaluateOracle(const CostToGoOracle& oracle, const data::Demonstrations& demos,
                              const std::vector<int>& which, double discount, int bins = 10);

// Fits V^e to `demos` (validated) by `config`. `progress`, if set, is called after every stage.
OracleFitResult FitOracle(const data::Demonstrations& demos, const OracleFitConfig& config,
                          const std::function<void(const OracleStageLog&)>& progress = {});

}  // namespace thor::algos

#endif  // THOR_ALGOS_ORACLE_FIT_H_
