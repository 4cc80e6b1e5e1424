// The one policy-search loop of THOR-cpp (paper Alg. 1; docs/method.md §2-6). TRPO-GAE, AggreVaTeD and
// THOR are settings of it, not separate code:
//   algo = thor:       k = horizon_k, oracle V^e from the run's RunOracle (none: V^e = 0), tail none|critic
//   algo = aggrevated: THOR with k = 1 (an oracle is required)
//   algo = trpo:       THOR with k >= H and no oracle (TRPO-GAE)
// Per iteration: Collect (whole episodes, >= timesteps_per_batch steps) -> Update: shaped rewards r'
// (eq. 1) -> old critic on (filtered obs, t/H) -> k-step truncated GAE per path -> standardised
// advantages -> critic refit on the truncated shaped return G -> one TRPO step.
//
// The loop takes any env through a factory; the registry (envs::BuiltinFactory) is one way to make
// one. A run is described by one resolved PolicySearchConfig (H and k explicit) that travels whole:
// the CLI, a sweep's child runs and the library hand the same struct (or its JSON file) to
// RunPolicySearch, with the oracle beside it as one value (thor/algos/run_oracle.h). Defaults are the TRPO-GAE code base's (docs/method.md §12); every one is a config key.
//
// Data-parallel over ranks (a Comm of size N, e.g. `mpirun -np N thor train`) and threads
// (RunSchedule::num_threads): the num_envs copies are split over the ranks, each rank rolls out and differentiates
// its copies' episodes over its threads, and every sum over the batch (gradient, Fisher-vector
// products, surrogate, KL, entropy, critic loss and gradient, advantage and explained-variance
// moments, episode statistics, the filter's statistics) is a per-copy sum added in copy order
// (CopySum), so the run's progress.csv is the same for every N and thread count; only rank 0 writes
// the run directory.
#ifndef THOR_ALGOS_POLICY_SEARCH_H_
#define THOR_ALGOS_POLICY_SEARCH_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "thor/algos/advantage.h"
#include "thor/algos/oracle.h"
#include "thor/algos/rollout.h"
#include "thor/algos/run_oracle.h"
#include "thor/core/config_fields.h"
#include "thor/core/enum_names.h"
#include "thor/core/logger.h"
#include "thor/core/types.h"
#include "thor/envs/registry.h"
#include "thor/nn/mlp.h"
#include "thor/nn/obs_filter.h"
#include "thor/nn/policy.h"


namespace thor::algos {

enum class Algo { kTrpo, kThor, kAggrevated };

}  // namespace thor::algos

namespace thor {
template <>
struct EnumTable<algos::Algo> {
  static constexpr const char* kWhat = "algo";
  static constexpr std::array<std::pair<algos::Algo, const char*>, 3> kNames{
      {{algos::Algo::kTrpo, "trpo"}, {algos::Algo::kThor, "thor"}, {algos::Algo::kAggrevated, "aggrevated"}}};
};
}  // namespace thor

namespace thor::algos {

struct PolicySearchConfig {
  std::string env = "CartPole-v1";     // task id (a registered task, or the name of the caller's env)
  int horizon = 0;                     // time limit H; 0 keeps the env's own (resolved: H)
  Algo algo = Algo::kTrpo;             // trpo | thor | aggrevated
  int horizon_k = 0;                   // THOR's truncation k, 0 = not set (k = H); resolved: 1..H
  Tail tail = Tail::kNone;             // none | critic (docs/method.md §4.2)
  bool oracle_clip = false;            // clip V^e(s, t) to the task's return range from step t
                                       // (envs/return_range.h; false: the oracle as fitted)
  uint64_t seed = 0;                   // run seed
  int iterations = 200;                // policy updates
  int timesteps_per_batch = 5000;      // minimum steps per batch
  int num_envs = 1;                    // env copies, each running its share of the batch alone (more
                                       // copies overshoot the batch by more: each finishes its episodes)
  double discount = 0.995;             // gamma
  double gae_lambda = 0.97;            // lambda
  std::vector<int> policy_hidden{64, 64};  // policy MLP hidden sizes
  std::vector<int> critic_hidden{64, 64};  // critic MLP hidden sizes
  nn::Activation activation = nn::Activation::kTanh;    // hidden activation of both networks
  // arithmetic of both networks: float32 gave Figures 1b and 1a the same curves as float64 within
  // seed noise at 25 seeds (docs/results/fig1{b,a}-float32/parity.md) in runs 2.3-2.7x shorter; Figure 1's
  // configs state float64, the precision of their committed runs
  nn::Precision precision = nn::Precision::kFloat32;
  double output_scale = 0.1;           // Glorot scale of the policy's output layer
  double init_log_std = 0.0;           // Gaussian policies' initial log-std
  double obs_clip = 5.0;               // observation filter clip
  double max_kl = 0.01;                // TRPO KL bound
  int cg_iters = 10;                   // conjugate-gradient iterations
  double cg_damping = 0.1;             // Fisher damping
  int max_backtracks = 10;             // line-search halvings
  double accept_ratio = 0.1;           // actual / expected improvement to accept
  double critic_mix = 0.1;             // weight of the new target in the critic fit
  double critic_l2 = 1e-3;             // critic weight decay
  int critic_lbfgs_iters = 25;         // L-BFGS iterations per critic fit
  bool critic_standardize = false;     // fit the critic in its targets' batch units (algos/critic.h;
                                       // false: the reference)
  double critic_output_scale = 1.0;    // Glorot scale of the critic's output layer (1: the reference)

  template <class Self, class Field>
  static void Fields(Self& c, Field&& field) {
    field("env", c.env);
    field("horizon", c.horizon, AtLeast(0));
    field("algo", c.algo);
    field("horizon_k", c.horizon_k, AtLeast(0));
    field("tail", c.tail);
    field("oracle_clip", c.oracle_clip);
    field("seed", c.seed);
    field("iterations", c.iterations, AtLeast(1));
    field("timesteps_per_batch", c.timesteps_per_batch, AtLeast(1));
    field("num_envs", c.num_envs, InRange(1, 4096));
    field("discount", c.discount, InRange(0, 1));
    field("gae_lambda", c.gae_lambda, InRange(0, 1));
    field("policy_hidden", c.policy_hidden, AtLeast(1));
    field("critic_hidden", c.critic_hidden, AtLeast(1));
    field("activation", c.activation);
    field("precision", c.precision);
    field("output_scale", c.output_scale, Positive());
    field("init_log_std", c.init_log_std, Finite());
    field("obs_clip", c.obs_clip, Positive());
    field("max_kl", c.max_kl, Positive());
    field("cg_iters", c.cg_iters, AtLeast(1));
    field("cg_damping", c.cg_damping, AtLeast(0));
    field("max_backtracks", c.max_backtracks, AtLeast(1));
    field("accept_ratio", c.accept_ratio, AtLeast(0));
    field("critic_mix", c.critic_mix, Range{0, 1, /*lo_open=*/true, /*hi_open=*/false});
    field("critic_l2", c.critic_l2, AtLeast(0));
    field("critic_lbfgs_iters", c.critic_lbfgs_iters, AtLeast(0));
    field("critic_standardize", c.critic_standardize);
    field("critic_output_scale", c.critic_output_scale, AtLeast(0));
  }

  // Ranges of every key, then the rules between keys (those with the oracle are PolicySearch's).
  bool Validate(std::string* error) const;
  Json ToJson() const { return ConfigToJson(*this); }
  // Reads the keys present in `j` over the defaults; unknown keys, wrong types and out-of-range
  // values throw thor::Error naming `where` and the key.
  static PolicySearchConfig FromJson(const Json& j, const std::string& where);
};

// How a run is carried out and kept, beside what it learns: the threads it runs on, how often it saves
// its state and extra checkpoints, and a reward to stop at. The run's numbers never depend on the
// threads or the intervals, so two runs that differ only in them are the same run (RunPolicySearch
// returns a finished one as it is and resumes an unfinished one); stop_reward ends a run early, as a
// callback would, and a finished run is returned whatever its stop was. Files keep these keys beside
// the config's (RunConfigJson), as files of every version have them.
struct RunSchedule {
  int num_threads = 1;       // threads running every phase over the copies (at most num_envs are used)
  int checkpoint_every = 0;  // extra policy_iterNNNN.bin every N iterations (0: final only)
  int state_every = 1;       // the whole run state (state.json) every N iterations, so that an
                             // interrupted run resumes exactly (0: never)
  double stop_reward = 0.0;  // with stop_early: end the run once ep_reward_mean >= stop_reward
  bool stop_early = false;

  template <class Self, class Field>
  static void Fields(Self& s, Field&& field) {
    field("num_threads", s.num_threads, InRange(1, 256));
    field("checkpoint_every", s.checkpoint_every, AtLeast(0));
    field("state_every", s.state_every, AtLeast(0));
    field("stop_reward", s.stop_reward, Finite());
    field("stop_early", s.stop_early);
  }
  Json ToJson() const { return ConfigToJson(*this); }
};
// True for the keys of RunSchedule: a file's keys split into the learner's config and the schedule.
bool IsScheduleKey(const std::string& key);
// Moves the schedule's keys out of `*keys` into the schedule they state (the rest at their defaults);
// throws thor::Error naming `where` and the key for a wrong type or range.
RunSchedule TakeSchedule(Json* keys, const std::string& where);

// The config with H and k explicit for an env whose own time limit is `env_horizon`: horizon = the
// config's H (or the env's when 0), horizon_k = H for trpo, 1 for aggrevated, min(k, H) for thor (H
// when not set). Resolving a resolved config changes nothing. Throws thor::Error for an invalid
// config and for one that contradicts itself (trpo or aggrevated with another k).
PolicySearchConfig Resolve(const PolicySearchConfig& config, int env_horizon);
// Resolve against the registered task `config.env` (throws, listing the known ids, if unknown).
PolicySearchConfig ResolveBuiltin(const PolicySearchConfig& config);

// runs/<env>__<algo>__k<k>__s<seed> name component of a resolved config ("kH" when k >= H).
std::string RunName(const PolicySearchConfig& resolved);

// A run as its files describe it: a config file for `thor train --config`, a sweep's run_config.json
// and the "config" object of a run directory's config.json hold the config's keys, the schedule's and
// "oracle", the path of the oracle file that shapes the run ("" for none). The key is the oracle's
// file, read beside the config, not one of its keys; files of every version have it.
struct RunConfigFile {
  PolicySearchConfig config;
  RunSchedule schedule;
  std::string oracle_file;    // "" for none
  std::string oracle_object;  // a run directory's run shaped by an oracle object: its label
};
// A run's settings as its caller states them (flags, --set values, Python keyword arguments): the
// config's keys and the schedule's, without the oracle.
struct RunSettings {
  PolicySearchConfig config;
  RunSchedule schedule;
};
Json RunSettingsJson(const PolicySearchConfig& config, const RunSchedule& schedule);
// Reads that form (`keys` split by TakeSchedule); throws thor::Error naming `where` and the key, for an
// unknown one ("oracle" included) as well.
RunSettings RunSettingsFromJson(Json keys, const std::string& where);
// The file's form: the settings' keys and "oracle": `oracle_file`.
Json RunConfigJson(const PolicySearchConfig& config, const std::string& oracle_file,
                   const RunSchedule& schedule = RunSchedule());
// Reads that form (a missing "oracle" is none); throws thor::Error naming `where` and the key.
RunConfigFile RunConfigFromJson(const Json& j, const std::string& where);
// A plain config file, or the config.json a run directory holds (its "config" object, and from the
// provenance around it the label of an oracle object). Throws thor::Error naming the file.
RunConfigFile ReadRunConfigFile(const std::string& path);

// Env copies of the registered task `config.env` with the config's horizon.
envs::EnvFactory BuiltinEnvFactory(const PolicySearchConfig& config);

// What one iteration did: the metrics of its progress.csv row (the field table names them, in
// column order), work counts (for FLOP accounting) and wall time per phase.
struct IterationStats {
  int iteration = 0;
  double env_steps = 0;      // steps of all iterations so far, this one included
  // rollout
  double ep_reward_mean = 0, ep_reward_std = 0;
  // the batch's worst and best episode: on a sparse task the best shows whether any episode
  // reached the reward at all, which the mean hides
  double ep_reward_min = 0, ep_reward_max = 0;
  int ep_count = 0;
  double ep_len_mean = 0;
  double shaped_reward_mean = 0;
  // the shaped reward's mean over the steps t >= H - k (the last window before the time limit, where
  // the oracle's value at the horizon matters) and over t < H - k; NaN where the batch has no such step
  double shaped_reward_last_k_mean = 0, shaped_reward_before_last_k_mean = 0;
  // train
  double kl = 0, entropy = 0, surrogate_improvement = 0, expected_improvement = 0;
  double line_search_fraction = 0;
  bool step_accepted = false;
  int cg_iterations = 0;
  double cg_residual = 0;
  double critic_loss_before = 0, critic_loss_after = 0;
  int critic_evals = 0;      // L-BFGS objective evaluations
  int critic_gradients = 0;  // of which also differentiated (not logged, so progress.csv keeps its columns)
  double explained_variance_before = 0, explained_variance_after = 0;
  double wall_s = 0;         // since the run started, resumed runs included (set by RunPolicySearch)
  // not recorded: work counts and phase times (they differ between machines)
  Index steps = 0;           // steps in the batch
  int line_search_evals = 0;
  Index policy_columns = 0;  // columns the policy's forward pass ran on during the rollout
  double rollout_s = 0, advantage_s = 0, critic_s = 0, policy_s = 0;
  double env_s = 0;   // of rollout_s: stepping this rank's env copies, in wall time (their threads' mean)
  double comm_s = 0;  // exchanges and reductions between ranks (inside the other phases)
  double per_copy_s = 0;  // inside the other phases: the per-copy work, over the threads
  int64_t reductions = 0, doubles_sent = 0;  // this rank's reductions over the ranks, and the doubles it sent

  // The progress.csv columns, namespaced (rollout/, train/, time/), in order.
  template <class Self, class Field>
  static void Fields(Self& s, Field&& field) {
    field("time/iteration", s.iteration);
    field("time/env_steps", s.env_steps);
    field("rollout/ep_reward_mean", s.ep_reward_mean);
    field("rollout/ep_reward_std", s.ep_reward_std);
    field("rollout/ep_count", s.ep_count);
    field("rollout/ep_len_mean", s.ep_len_mean);
    field("rollout/ep_reward_min", s.ep_reward_min);
    field("rollout/ep_reward_max", s.ep_reward_max);
    field("train/kl", s.kl);
    field("train/entropy", s.entropy);
    field("train/surrogate_improvement", s.surrogate_improvement);
    field("train/expected_improvement", s.expected_improvement);
    field("train/line_search_fraction", s.line_search_fraction);
    field("train/step_accepted", s.step_accepted);
    field("train/cg_iterations", s.cg_iterations);
    field("train/cg_residual", s.cg_residual);
    field("train/critic_loss_before", s.critic_loss_before);
    field("train/critic_loss_after", s.critic_loss_after);
    field("train/critic_evals", s.critic_evals);
    field("train/explained_variance_before", s.explained_variance_before);
    field("train/explained_variance_after", s.explained_variance_after);
    field("rollout/shaped_reward_mean", s.shaped_reward_mean);
    field("rollout/shaped_reward_last_k_mean", s.shaped_reward_last_k_mean);
    field("rollout/shaped_reward_before_last_k_mean", s.shaped_reward_before_last_k_mean);
    field("time/wall_s", s.wall_s);
  }
};

// The shaped rewards of the steps before t = window_start and from it on (the last k steps before the
// time limit: window_start = H - k), as {sum before, count before, sum from, count from}: sums over a
// batch's pieces add up. The means from such sums, NaN for a side without steps.
Vec ShapedRewardWindowSums(const Eigen::Ref<const IVec>& time_steps, const Eigen::Ref<const Vec>& shaped,
                           int window_start);
void ShapedRewardWindowMeans(const Eigen::Ref<const Vec>& sums, double* before_mean, double* last_mean);

// Records one progress row under the namespaced metric keys (rollout/..., train/..., time/...).
void RecordMetrics(const IterationStats& stats, Logger* logger);
// The rows of a progress.csv that RecordMetrics wrote (for a resumed run's curve); throws thor::Error
// naming the file and row when it does not parse.
std::vector<IterationStats> ReadProgress(const std::string& progress_csv);

// The terms of the update computed from one batch with the current critic (docs/method.md §3-4).
struct AdvantageTerms {
  Vec shaped;      // r' (eq. 1): r + gamma V^e(s', t+1) - V^e(s, t), V^e = 0 after a path's end
  Vec values;      // b(s, t) of the critic before the refit
  Vec advantages;  // k-step truncated GAE, not yet standardised
  Vec returns;     // G: truncated shaped returns, the critic's regression target
};

class PolicySearchImpl;

// The loop's state, one step at a time (RunPolicySearch drives it; benchmarks and tests time and
// inspect the steps).
class PolicySearch {
 public:
  // `make_env` builds each env copy (the config's horizon, when set, overrides the env's own);
  // `oracle` (none: V^e = 0) is kept by the search (an object it holds must outlive it); `comm`
  // (null: one rank) splits the copies over ranks and must outlive it. Throws thor::Error for an
  // invalid config, an oracle where the algo takes none (trpo) or none where it needs one
  // (aggrevated, oracle_clip), an oracle fitted for another task, discount or horizon
  // (RunOracle::RequireFits) or of another observation dimension, and fewer copies than ranks.
  // Every phase of an iteration runs over `num_threads` threads (at most num_envs are used).
  PolicySearch(const PolicySearchConfig& config, envs::EnvFactory make_env, const RunOracle& oracle,
               Comm* comm = nullptr, int num_threads = 1);
  ~PolicySearch();

  // Alg. 1 line 4: whole episodes of the current stochastic policy, >= timesteps_per_batch steps.
  void Collect(int iteration, Rollout* rollout);
  // eq. 1 and the truncated GAE of one env copy's episodes with the current critic and oracle.
  void ComputeAdvantages(const Batch& copy, AdvantageTerms* terms);
  // Alg. 1 lines 5-8 on `rollout`: advantages, critic refit on G, one TRPO step on the policy. Fills
  // the train/ fields and advantage_s, critic_s, policy_s of `stats`.
  void Update(const Rollout& rollout, IterationStats* stats);
  // Collect then Update, with the rollout/ fields filled.
  IterationStats Iterate(int iteration);

  const PolicySearchConfig& config() const;  // resolved
  const RunOracle& oracle() const;           // as given (before oracle_clip)

  // The whole state between two iterations (policy, critic, observation filter, env steps so far; the
  // rollout's random streams derive from the seed and the iteration): restoring it into a search of
  // the same config continues the run exactly.
  Json SaveState() const;
  // Throws thor::Error when `state` does not fit this search (another size or a corrupt entry).
  void RestoreState(const Json& state);
  // A warm start: the policy and observation filter become `policy` and `filter` (of a checkpoint:
  // a run's or an expert's policy.bin); the critic keeps its initial weights. Throws thor::Error,
  // naming `where`, for a policy of another kind or size than the config's, or a filter of another
  // observation dimension.
  void StartFrom(const nn::Policy& policy, const nn::ObsFilter& filter, const std::string& where);
  int horizon() const;
  int horizon_k() const;
  int obs_dim() const;
  bool Finite() const;  // policy and critic parameters are finite
  void Save(const std::string& path, const Json& meta) const;
  // The current policy and its observation filter (before the first iteration: the run's initial ones).
  const nn::Policy& policy() const;
  const nn::ObsFilter& filter() const;
  std::vector<int> policy_sizes() const;
  std::vector<int> critic_sizes() const;

 private:
  std::unique_ptr<PolicySearchImpl> impl_;
};

class RunCallback;

struct RunOptions {
  std::string out_dir;       // run directory (config.json, progress.csv/.jsonl, summary.json, policy.bin)
  std::string command_line;  // recorded in config.json
  // Called after each iteration's row is written (the CLI draws its progress line with it).
  std::function<void(const IterationStats&)> on_iteration;
  // Threads, the state and checkpoint intervals and the reward to stop at: the run's own callbacks
  // (StateCallback, CheckpointCallback, StopAtRewardCallback, and DivergenceCallback always) are made
  // from it (thor/algos/run_callback.h).
  RunSchedule schedule;
  // The caller's callbacks, after the run's own, on rank 0 after each iteration (e.g. an expert
  // trained until its curve plateaus, EvalCallback); the others follow rank 0's decision.
  std::vector<std::shared_ptr<RunCallback>> callbacks;
  // Called once when the run directory holds an unfinished run of the same config and the run
  // continues from its state.json at `iteration` (0-based, the next one to run).
  std::function<void(int iteration)> on_resume;
  // The ranks the run is split over (null: one rank). Rank 0 reads and writes the run directory
  // (and hands a resumed state to the others); the other ranks write nothing.
  Comm* comm = nullptr;
  // Replace whatever run the directory holds (finished or not) with a fresh one. Without it a
  // finished run is never rewritten: of the same learner settings it is returned as it is, of others
  // it is refused.
  bool overwrite = false;
  // A policy.bin (a run's or an expert's) that a fresh run starts from: its policy and observation
  // filter (PolicySearch::StartFrom), e.g. to fine-tune an expert or to time late training; empty:
  // the config's initial policy. config.json records its path and checksum, and a run the directory
  // already holds counts as this run only when it started from the same file.
  std::string init_policy;
};

struct RunResult {
  PolicySearchConfig config;  // resolved
  RunSchedule schedule;       // as the run directory records it (a finished run's own)
  std::vector<IterationStats> curve;  // every iteration, those before a resumption included (on the
                                      // other ranks than 0: this process's iterations only)
  int resumed_at = -1;                // the iteration the run resumed at (-1: started afresh)
  int stopped_at = -1;                // iterations run when a callback ended it early (-1: none did)
  bool diverged = false;
  double wall_s = 0;
  // the directory held a finished run of the same learner settings, returned as it is (config,
  // curve, resumed_at, diverged and wall_s are that run's); nothing was run or written
  bool already_finished = false;
  // temporaries of writes killed midway (<name>.tmp.<pid> of a dead process) removed from the
  // directory before the run started
  std::vector<std::string> removed_temporaries;
};

// The learner settings that differ between the config a run recorded (`there`) and `here` (files'
// forms), one "key 'k' is A there, B here" each (the schedule's keys left out); empty when they are
// the same run.
std::vector<std::string> LearnerDifferences(const Json& there, const Json& here);

// Writes the run state file (state.json) atomically: `search`'s state before iteration
// `next_iteration`, its config with its oracle's file, the oracle's checksum (or label), the wall
// time so far and where its progress files stood.
void SaveRunState(const std::string& path, const PolicySearch& search, int next_iteration, double wall_s,
                  const Logger::Offsets& progress);
// The text SaveRunState writes (the part of a save that reads the search, so it runs between two
// iterations; the write and its syncs can follow on another thread).
std::string RunStateText(const PolicySearch& search, int next_iteration, double wall_s, const Logger::Offsets& progress);

// Runs the loop on `make_env`'s envs, shaped by `oracle`, writing `options.out_dir`: config.json holds
// the config with the oracle's file (RunConfigJson) and, in its provenance, the oracle's checksum
// ("oracle_checksum": a path can be refitted in place) or an object's label ("oracle_object"), as
// the run state does, so that an interrupted run resumes only with the oracle it started with.
// When the directory holds an unfinished run (a state.json and no finished summary.json), the run
// resumes from it, and its progress.csv ends as that of an uninterrupted run (but for time/wall_s);
// a state.json of another config or oracle is refused, naming every learner key that differs. A
// finished run in the directory is left as it is unless options.overwrite: of the same learner
// settings and oracle it is returned (already_finished), of others refused with thor::Error naming
// each key that differs and both values.
RunResult RunPolicySearch(const PolicySearchConfig& config, envs::EnvFactory make_env, const RunOracle& oracle,
                          const RunOptions& options);
// The same on the registered task `config.env`.
RunResult RunPolicySearch(const PolicySearchConfig& config, const RunOracle& oracle, const RunOptions& options);

}  // namespace thor::algos

#endif  // THOR_ALGOS_POLICY_SEARCH_H_
