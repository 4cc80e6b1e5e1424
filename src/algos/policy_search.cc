#include "thor/algos/policy_search.h"

#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <limits>
#include <memory>
#include <new>
#include <optional>
#include <sstream>
#include <string_view>
#include <thread>
#include <type_traits>
#include <utility>

#include "thor/algos/checkpoint.h"
#include "thor/algos/critic.h"
#include "thor/algos/run_callback.h"
#include "thor/algos/run_memory.h"
#include "thor/algos/trpo.h"
#include "thor/core/check.h"
#include "thor/core/dir_lock.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/format.h"
#include "thor/core/logger.h"
#include "thor/core/memory.h"
#include "thor/core/rng.h"
#include "thor/core/run_dir.h"

namespace thor::algos {

bool PolicySearchConfig::Validate(std::string* error) const {
  auto fail = [&](const std::string& msg) {
    *error = msg;
    return false;
  };
  if (!CheckConfigRanges(*this, error)) return false;
  if (env.empty()) return fail("env must name a task");
  if (oracle_clip && algo == Algo::kTrpo) return fail("oracle_clip clips an oracle; algo 'trpo' has none");
  return true;
}

PolicySearchConfig PolicySearchConfig::FromJson(const Json& j, const std::string& where) {
  return ConfigFromJson<PolicySearchConfig>(j, where);
}

PolicySearchConfig Resolve(const PolicySearchConfig& config, int env_horizon) {
  std::string error;
  if (!config.Validate(&error)) throw Error("config: " + error);
  PolicySearchConfig r = config;
  r.horizon = config.horizon > 0 ? config.horizon : env_horizon;
  Require(r.horizon >= 1, Str("config: the env '", config.env, "' has no time limit; set horizon"));
  const int H = r.horizon;
  const int k = config.horizon_k;
  switch (config.algo) {
    case Algo::kTrpo:
      Require(k == 0 || k >= H, Str("config: algo 'trpo' is the k >= H limit, got horizon_k ", k, " < H = ", H,
                                    " (use algo 'thor' to truncate)"));
      r.horizon_k = H;
      break;
    case Algo::kAggrevated:
      Require(k == 0 || k == 1, Str("config: algo 'aggrevated' is THOR with k = 1, got horizon_k ", k));
      r.horizon_k = 1;
      break;
    case Algo::kThor:
      r.horizon_k = (k == 0 || k >= H) ? H : k;
      break;
  }
  return r;
}

PolicySearchConfig ResolveBuiltin(const PolicySearchConfig& config) {
  return Resolve(config, envs::BuiltinRegistry().Spec(config.env).max_episode_steps);
}

std::string RunName(const PolicySearchConfig& resolved) {
  THOR_CHECK_GE(resolved.horizon_k, 1);
  const bool untruncated = resolved.horizon_k >= resolved.horizon;
  return Str(resolved.env, "__", EnumName(resolved.algo), "__k",
             untruncated ? std::string("H") : std::to_string(resolved.horizon_k), "__s", resolved.seed);
}

namespace {

// "64,64" (layer sizes as a config states them), or "4-64-64-2" with `separator` "-" (a network's)
std::string SizesText(const std::vector<int>& sizes, const char* separator = ",") {
  std::string out;
  for (int v : sizes) out += Str(out.empty() ? "" : separator, v);
  return out;
}

}  // namespace

bool IsScheduleKey(const std::string& key) {
  bool found = false;
  RunSchedule schedule;
  RunSchedule::Fields(schedule, [&](const char* name, auto&&...) { found = found || key == name; });
  return found;
}

RunSchedule TakeSchedule(Json* keys, const std::string& where) {
  Json stated = Json::object();
  for (auto it = keys->begin(); it != keys->end(); ++it)
    if (IsScheduleKey(it.key())) stated[it.key()] = it.value();
  for (auto it = stated.begin(); it != stated.end(); ++it) keys->erase(it.key());
  RunSchedule schedule;
  ConfigFromJsonInto(stated, where, &schedule);
  return schedule;
}

Json RunSettingsJson(const PolicySearchConfig& config, const RunSchedule& schedule) {
  Json j = config.ToJson();
  j.update(schedule.ToJson());
  return j;
}

RunSettings RunSettingsFromJson(Json keys, const std::string& where) {
  RunSettings settings;
  settings.schedule = TakeSchedule(&keys, where);
  settings.config = PolicySearchConfig::FromJson(keys, where);
  return settings;
}

Json RunConfigJson(const PolicySearchConfig& config, const std::string& oracle_file, const RunSchedule& schedule) {
  Json j = RunSettingsJson(config, schedule);
  j["oracle"] = oracle_file;
  return j;
}

RunConfigFile RunConfigFromJson(const Json& j, const std::string& where) {
  Require(j.is_object(), Str(where, ": expected a JSON object of config keys"));
  RunConfigFile file;
  Json keys = j;
  if (keys.contains("oracle")) {
    ReadKey(keys, "oracle", &file.oracle_file, where);
    keys.erase("oracle");
  }
  RunSettings settings = RunSettingsFromJson(std::move(keys), where);
  file.config = std::move(settings.config);
  file.schedule = settings.schedule;
  return file;
}

RunConfigFile ReadRunConfigFile(const std::string& path) {
  const Json j = ReadJsonFile(path);
  // a run directory's config.json: the config under "config", its provenance beside it
  if (j.is_object() && j.contains("config") && j.contains("commit")) {
    Json config = j["config"];
    config.erase("resolved");  // written inside the config by runs before the resolved config
    RunConfigFile file = RunConfigFromJson(config, path + ": config");
    if (j.contains("oracle_object")) ReadKey(j, "oracle_object", &file.oracle_object, path);
    return file;
  }
  return RunConfigFromJson(j, path);
}

envs::EnvFactory BuiltinEnvFactory(const PolicySearchConfig& config) {
  envs::BuiltinRegistry().Spec(config.env);  // throws now, naming the known ids, if unknown
  envs::EnvOptions options;
  options.horizon = config.horizon;
  const std::string id = config.env;
  return [id, options] { return envs::MakeEnv(id, options); };
}

void RecordMetrics(const IterationStats& s, Logger* logger) {
  IterationStats::Fields(s, [&](const char* key, const auto& value, Range = {}) { logger->Record(key, double(value)); });
}

Vec ShapedRewardWindowSums(const Eigen::Ref<const IVec>& time_steps, const Eigen::Ref<const Vec>& shaped,
                           int window_start) {
  Vec sums = Vec::Zero(4);
  for (Index i = 0; i < time_steps.size(); ++i) {
    const Index side = time_steps[i] >= window_start ? 2 : 0;
    sums[side] += shaped[i];
    sums[side + 1] += 1;
  }
  return sums;
}

void ShapedRewardWindowMeans(const Eigen::Ref<const Vec>& sums, double* before_mean, double* last_mean) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  *before_mean = sums[1] > 0 ? sums[0] / sums[1] : nan;
  *last_mean = sums[3] > 0 ? sums[2] / sums[3] : nan;
}

std::vector<IterationStats> ReadProgress(const std::string& progress_csv) {
  const CsvTable table = ReadCsvTable(progress_csv);
  std::vector<IterationStats> rows(table.rows());
  for (size_t r = 0; r < rows.size(); ++r)
    IterationStats::Fields(rows[r], [&](const char* key, auto& value, Range = {}) {
      if (const std::vector<double>* column = table.Find(key))
        value = static_cast<std::remove_reference_t<decltype(value)>>((*column)[r]);
    });
  return rows;
}

namespace {

// 1 - Var(target - pred) / Var(target) over the pieces of a batch of n samples (two passes: the
// means, then the squared deviations, each a per-copy sum)
double ExplainedVariance(const std::vector<Vec>& pred, const std::vector<Vec>& target, CopySum* sum, double n) {
  const Index pieces = Index(target.size());
  std::vector<Vec> diff(target.size());
  Mat partials(2, pieces);
  Vec totals(2);
  for (Index c = 0; c < pieces; ++c) {
    diff[size_t(c)] = target[size_t(c)] - pred[size_t(c)];
    partials(0, c) = target[size_t(c)].sum();
    partials(1, c) = diff[size_t(c)].sum();
  }
  sum->Sum(partials, totals);
  const double target_mean = totals[0] / n, diff_mean = totals[1] / n;
  for (Index c = 0; c < pieces; ++c) {
    partials(0, c) = (target[size_t(c)].array() - target_mean).square().sum();
    partials(1, c) = (diff[size_t(c)].array() - diff_mean).square().sum();
  }
  sum->Sum(partials, totals);
  const double var = totals[0] / n, var_res = totals[1] / n;
  return var > 0 ? 1.0 - var_res / var : std::nan("");
}

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// Each copy made by `make_env`, with the time limit H of the resolved run.
envs::EnvFactory WithHorizon(envs::EnvFactory make_env, int horizon) {
  return [make_env = std::move(make_env), horizon] {
    std::unique_ptr<envs::Env> env = make_env();
    Require(env != nullptr, "the env factory returned no env");
    env->set_horizon(horizon);
    return env;
  };
}

}  // namespace

class PolicySearchImpl {
 public:
  PolicySearchImpl(const PolicySearchConfig& c, envs::EnvFactory make_env, const RunOracle& o, Comm* comm,
                   int num_threads)
      : run_oracle(o), oracle(o.get()) {
    Require(make_env != nullptr, "PolicySearch needs an env factory");
    // the task and its copies
    const std::unique_ptr<envs::Env> probe = make_env();
    Require(probe != nullptr, "the env factory returned no env");
    config = Resolve(c, probe->horizon());
    obs_dim = probe->obs_dim();
    // the oracle: where the algo uses one, fitted for this task, discount and horizon
    if (config.algo == Algo::kTrpo && oracle != nullptr)
      throw Error(Str("config: algo 'trpo' takes no oracle (use algo 'thor' with k >= H for shaping alone), got ",
                      run_oracle.Describe()));
    Require(config.algo != Algo::kAggrevated || oracle != nullptr, "config: algo 'aggrevated' needs an oracle");
    run_oracle.RequireFits(config.env, config.discount, config.horizon);
    if (oracle != nullptr)
      Require(oracle->obs_dim() == obs_dim, Str("oracle expects observations of dimension ", oracle->obs_dim(),
                                                ", task '", config.env, "' has ", obs_dim));
    if (config.oracle_clip) {
      Require(oracle != nullptr, "config: oracle_clip is set but the run has no oracle");
      clipped_oracle =
          std::make_unique<ClippedOracle>(ClipToReturnRange(oracle, probe->spec(), config.horizon, config.discount));
      oracle = clipped_oracle.get();
    }
    if (comm == nullptr) comm = &SerialComm();
    // what the run will hold, against what this process may still allocate (the ranks on one
    // machine share it), before any of it is allocated
    const int ranks_here = LocalRanks(comm->size());
    const std::string shortfall =
        MemoryShortfall(config, EstimateRunMemory(config, obs_dim, probe->action_space(), comm->size()),
                        AvailableMemoryBytes() / ranks_here, ranks_here);
    Require(shortfall.empty(), Str("config: ", shortfall));
    // the copies of this rank, every phase of the iteration over the run's threads
    Require(num_threads >= 1, Str("PolicySearch: num_threads must be at least 1, got ", num_threads));
    sum = std::make_unique<CopySum>(comm, config.num_envs, num_threads);
    collector = std::make_unique<RolloutCollector>(WithHorizon(std::move(make_env), config.horizon), sum.get(),
                                                   DeriveSeed(config.seed, "rollout"));
    // policy, filter and critic, each initialised from its own stream
    const envs::Space& aspace = probe->action_space();
    policy = nn::Policy(aspace.is_discrete() ? nn::PolicyKind::kCategorical : nn::PolicyKind::kGaussian, obs_dim,
                        aspace.is_discrete() ? aspace.n : aspace.dim(), config.policy_hidden, config.activation,
                        config.init_log_std);
    Rng policy_rng(DeriveSeed(config.seed, "policy_init"));
    policy.Init(policy_rng, config.output_scale);
    policy.set_precision(config.precision);
    filter = nn::ObsFilter(obs_dim, config.obs_clip);
    critic = Critic(obs_dim, config.critic_hidden, config.activation, config.horizon,
                    CriticOptions{config.critic_mix, config.critic_l2, config.critic_lbfgs_iters, config.critic_output_scale,
                                  config.critic_standardize});
    Rng critic_rng(DeriveSeed(config.seed, "critic_init"));
    critic.Init(critic_rng);
    critic.set_precision(config.precision);
    trpo = std::make_unique<TrpoUpdater>(
        TrpoOptions{config.max_kl, config.cg_iters, config.cg_damping, config.max_backtracks, config.accept_ratio});
    adv_config.discount = config.discount;
    adv_config.gae_lambda = config.gae_lambda;
    adv_config.horizon_k = config.horizon_k;
    adv_config.tail = config.tail;
  }

  void Collect(int it, Rollout* out) {
    collector->Collect(policy, &filter, /*filter_update=*/true, config.timesteps_per_batch, uint64_t(it),
                       /*deterministic=*/false, out);
  }

  // V^e(s, t) of every step of the copy (empty without an oracle)
  void OracleValues(const Batch& batch, Vec* ve) const {
    ve->resize(oracle != nullptr ? batch.num_steps() : 0);
    if (oracle != nullptr) oracle->Values(batch.raw_obs, batch.time_steps, *ve);
  }

  // `ve` from OracleValues; `features` receives the critic's inputs of the copy (the refit reuses
  // them); `ws` is the copy's own, so that copies may run on several threads at once
  void ComputeAdvantages(const Batch& batch, const Vec& ve, AdvantageTerms* terms, Mat* features,
                         nn::MlpWorkspace* ws) const {
    const Index T = batch.num_steps();
    // eq. 1: shaped rewards r' = r + gamma Ve(s', t+1) - Ve(s, t), Ve = 0 after a path's end
    terms->shaped = batch.rewards;
    Vec path_values;
    if (oracle != nullptr) {
      for (int p = 0; p < batch.num_paths(); ++p) {
        const Index s = batch.path_start[p], L = batch.path_length[p];
        path_values.resize(L + 1);
        path_values.head(L) = ve.segment(s, L);
        path_values[L] = 0.0;
        ShapeRewards(batch.rewards.segment(s, L), path_values, config.discount, terms->shaped.segment(s, L));
      }
    }
    // old critic b(s, t/H), 0 after the end of a path; k-step truncated GAE per path (docs/method.md §4)
    critic.Features(batch.obs, batch.time_steps, features);
    terms->values.resize(T);
    critic.Predict(*features, terms->values, ws);
    terms->advantages.resize(T);
    terms->returns.resize(T);
    for (int p = 0; p < batch.num_paths(); ++p) {
      const Index s = batch.path_start[p], L = batch.path_length[p];
      path_values.resize(L + 1);
      path_values.head(L) = terms->values.segment(s, L);
      path_values[L] = 0.0;
      TruncatedAdvantage(terms->shaped.segment(s, L), path_values, adv_config, terms->advantages.segment(s, L),
                         terms->returns.segment(s, L));
    }
  }

  void Update(const Rollout& rollout, IterationStats* stats) {
    const Clock::time_point t0 = Clock::now();
    const size_t pieces = rollout.copies.size();
    const double n = double(rollout.num_steps);
    features_.resize(pieces);
    shaped_.resize(pieces);
    values_.resize(pieces);
    advantages_.resize(pieces);
    returns_.resize(pieces);
    pred_after_.resize(pieces);
    terms_.resize(pieces);
    ve_.resize(pieces);
    critic_ws_.resize(pieces);
    // the oracle's values copy by copy on this thread (an oracle need not be safe to call from several)
    for (size_t c = 0; c < pieces; ++c) OracleValues(rollout.copies[c], &ve_[c]);
    // per copy, over the threads: eq. 1 and the truncated GAE; then the batch's moments over all copies
    Vec shaped_sums = Vec::Zero(Index(pieces));
    Mat window_sums(4, Index(pieces));  // the shaped reward before / in the last k steps: sums, counts
    sum->ForEach([&](int c) {
      const size_t i = size_t(c);
      AdvantageTerms& terms = terms_[i];
      ComputeAdvantages(rollout.copies[i], ve_[i], &terms, &features_[i], &critic_ws_[i]);
      shaped_[i] = terms.shaped;
      values_[i] = terms.values;
      advantages_[i] = terms.advantages;
      returns_[i] = terms.returns;
      shaped_sums[c] = shaped_[i].sum();
      window_sums.col(c) =
          ShapedRewardWindowSums(rollout.copies[i].time_steps, shaped_[i], config.horizon - config.horizon_k);
    });
    stats->explained_variance_before = ExplainedVariance(values_, returns_, sum.get(), n);
    stats->shaped_reward_mean = sum->Sum(shaped_sums) / n;
    Vec window(4);
    sum->Sum(window_sums, window);
    ShapedRewardWindowMeans(window, &stats->shaped_reward_before_last_k_mean, &stats->shaped_reward_last_k_mean);
    Standardize(&advantages_, sum.get());
    const Clock::time_point t1 = Clock::now();

    // refit the critic on the truncated shaped return G
    const CriticFitSummary fit = critic.Fit(features_, returns_, values_, sum.get());
    const Clock::time_point t2 = Clock::now();

    // one TRPO step on the policy
    const TrpoStepSummary step = trpo->Step(rollout.copies, advantages_, sum.get(), &policy);
    const Clock::time_point t3 = Clock::now();

    // explained variance after the fit (a diagnostic outside the timed phases)
    sum->ForEach([&](int c) {
      pred_after_[size_t(c)].resize(features_[size_t(c)].cols());
      critic.Predict(features_[size_t(c)], pred_after_[size_t(c)], &critic_ws_[size_t(c)]);
    });
    stats->explained_variance_after = ExplainedVariance(pred_after_, returns_, sum.get(), n);
    stats->kl = step.kl;
    stats->entropy = step.entropy;
    stats->surrogate_improvement = step.improvement;
    stats->expected_improvement = step.expected_improvement;
    stats->line_search_fraction = step.step_fraction;
    stats->step_accepted = step.accepted;
    stats->cg_iterations = step.cg.iterations;
    stats->cg_residual = step.cg.final_residual;
    stats->line_search_evals = step.line_search_evals;
    stats->critic_loss_before = fit.loss_before;
    stats->critic_loss_after = fit.loss_after;
    stats->critic_evals = fit.evaluations;
    stats->critic_gradients = fit.gradients;
    stats->advantage_s = Seconds(t0, t1);
    stats->critic_s = Seconds(t1, t2);
    stats->policy_s = Seconds(t2, t3);
  }

  IterationStats Iterate(int it) {
    IterationStats stats;
    stats.iteration = it;
    const double comm_before = sum->comm_seconds();
    const int64_t reductions_before = sum->reductions(), sent_before = sum->doubles_sent();
    const double per_copy_before = sum->for_each_seconds();
    const Clock::time_point t0 = Clock::now();
    Collect(it, &rollout_);
    stats.rollout_s = Seconds(t0, Clock::now());
    stats.env_s = collector->last_env_seconds();
    env_steps += double(rollout_.num_steps);
    stats.env_steps = env_steps;
    stats.steps = rollout_.num_steps;
    stats.ep_count = rollout_.num_paths;
    stats.ep_reward_mean = rollout_.return_mean;
    stats.ep_reward_std = rollout_.return_std;
    stats.ep_reward_min = rollout_.return_min;
    stats.ep_reward_max = rollout_.return_max;
    stats.ep_len_mean = double(stats.steps) / stats.ep_count;
    stats.policy_columns = collector->last_forward_columns();
    Update(rollout_, &stats);
    stats.comm_s = sum->comm_seconds() - comm_before;
    stats.per_copy_s = sum->for_each_seconds() - per_copy_before;
    stats.reductions = sum->reductions() - reductions_before;
    stats.doubles_sent = sum->doubles_sent() - sent_before;
    return stats;
  }

  Json SaveState() const {
    auto list = [](const Vec& v) { return EncodeDoubles(v.data(), size_t(v.size())); };
    return Json{{"policy", list(policy.GetParams())},
                {"critic", list(critic.net().params())},
                {"filter", {{"count", filter.count()}, {"mean", list(filter.mean())}, {"m2", list(filter.m2())}}},
                {"env_steps", env_steps}};
  }

  void RestoreState(const Json& state) {
    const std::string where = "run state";
    auto vec = [&](const Json& j, const char* key, Index size) {
      std::string hex;
      ReadKey(j, key, &hex, where);
      const std::vector<double> v = DecodeDoubles(hex, size_t(size), Str(where, ": '", key, "'"));
      return Vec(Eigen::Map<const Vec>(v.data(), size));
    };
    Require(state.is_object() && state.contains("filter") && state["filter"].is_object() &&
                state.contains("env_steps"),
            where + ": missing keys");
    policy.SetParams(vec(state, "policy", policy.num_params()));
    critic.set_params(vec(state, "critic", critic.net().num_params()));
    int64_t count = 0;
    ReadKey(state["filter"], "count", &count, where + " filter");
    filter.SetState(count, vec(state["filter"], "mean", obs_dim), vec(state["filter"], "m2", obs_dim));
    ReadKey(state, "env_steps", &env_steps, where);
  }

  PolicySearchConfig config;
  RunOracle run_oracle;           // as given, holding a file's network
  const CostToGoOracle* oracle;  // V^e: run_oracle's, or clipped_oracle
  std::unique_ptr<ClippedOracle> clipped_oracle;  // what `oracle` points to with oracle_clip
  int obs_dim = 0;
  std::unique_ptr<CopySum> sum;  // the copies' split over the ranks and threads, and the sums over them
  std::unique_ptr<RolloutCollector> collector;
  nn::Policy policy;
  nn::ObsFilter filter;
  Critic critic;
  std::unique_ptr<TrpoUpdater> trpo;
  AdvantageConfig adv_config;
  Rollout rollout_;  // Iterate's batch
  // per copy of this rank: its terms, the oracle's values, the critic's workspace, critic inputs,
  // shaped rewards, old values, advantages, returns G, and the values after the refit
  std::vector<AdvantageTerms> terms_;
  std::vector<Vec> ve_;
  std::vector<nn::MlpWorkspace> critic_ws_;
  std::vector<Mat> features_;
  std::vector<Vec> shaped_, values_, advantages_, returns_, pred_after_;
  double env_steps = 0;
};

PolicySearch::PolicySearch(const PolicySearchConfig& config, envs::EnvFactory make_env,
                           const RunOracle& oracle, Comm* comm, int num_threads)
    : impl_(std::make_unique<PolicySearchImpl>(config, std::move(make_env), oracle, comm, num_threads)) {}
PolicySearch::~PolicySearch() = default;
void PolicySearch::Collect(int iteration, Rollout* rollout) { impl_->Collect(iteration, rollout); }
void PolicySearch::ComputeAdvantages(const Batch& copy, AdvantageTerms* terms) {
  Vec ve;
  Mat features;
  nn::MlpWorkspace ws;
  impl_->OracleValues(copy, &ve);
  impl_->ComputeAdvantages(copy, ve, terms, &features, &ws);
}
void PolicySearch::Update(const Rollout& rollout, IterationStats* stats) { impl_->Update(rollout, stats); }
IterationStats PolicySearch::Iterate(int iteration) { return impl_->Iterate(iteration); }
const PolicySearchConfig& PolicySearch::config() const { return impl_->config; }
const RunOracle& PolicySearch::oracle() const { return impl_->run_oracle; }
int PolicySearch::horizon() const { return impl_->config.horizon; }
int PolicySearch::horizon_k() const { return impl_->config.horizon_k; }
int PolicySearch::obs_dim() const { return impl_->obs_dim; }
bool PolicySearch::Finite() const {
  return impl_->policy.GetParams().allFinite() && impl_->critic.net().params().allFinite();
}
void PolicySearch::Save(const std::string& path, const Json& meta) const {
  SaveCheckpoint(path, impl_->policy, impl_->filter, meta);
}
Json PolicySearch::SaveState() const { return impl_->SaveState(); }
void PolicySearch::RestoreState(const Json& state) { impl_->RestoreState(state); }
void PolicySearch::StartFrom(const nn::Policy& policy, const nn::ObsFilter& filter, const std::string& where) {
  const nn::Policy& own = impl_->policy;
  const auto text = [](const nn::Policy& p) {
    return Str(p.kind() == nn::PolicyKind::kCategorical ? "categorical " : "Gaussian ", SizesText(p.net().sizes(), "-"));
  };
  Require(policy.kind() == own.kind() && policy.net().sizes() == own.net().sizes() &&
              policy.num_params() == own.num_params(),
          Str(where, ": its policy is ", text(policy), ", this run's is ", text(own),
              " (observations, hidden layers, actions): start from a policy of the same task and policy_hidden"));
  Require(filter.dim() == impl_->obs_dim,
          Str(where, ": its observation filter has ", filter.dim(), " dimensions, this run's env ", impl_->obs_dim));
  impl_->policy.SetParams(policy.GetParams());
  impl_->filter.SetState(filter.count(), filter.mean(), filter.m2());
}
const nn::Policy& PolicySearch::policy() const { return impl_->policy; }
const nn::ObsFilter& PolicySearch::filter() const { return impl_->filter; }
std::vector<int> PolicySearch::policy_sizes() const { return impl_->policy.net().sizes(); }
std::vector<int> PolicySearch::critic_sizes() const { return impl_->critic.net().sizes(); }

namespace {

constexpr const char* kStateFormat = "thor-run-state";
constexpr int kStateVersion = 2;  // 2: no action stream (every copy's streams derive from the iteration)

// A finished run's files, removed before a run overwrites it so that none of the old run's is read
// as the new one's (policy_iterNNNN.bin are matched by name).
constexpr const char* kRunFiles[] = {"summary.json", "state.json", "progress.csv", "progress.jsonl", "policy.bin", "eval.csv"};

// What names the run's oracle beside its config: the file's checksum (the same path may be refitted)
// and an object's label, each only when there is one (runs without an oracle record neither).
Json OracleRecord(const RunOracle& oracle) {
  Json j = Json::object();
  if (!oracle.checksum().empty()) j["oracle_checksum"] = oracle.checksum();
  if (oracle.is_object()) j["oracle_object"] = oracle.label();
  return j;
}

// The policy a fresh run starts from (RunOptions::init_policy): the file's bytes, read once by rank 0.
struct InitPolicy {
  std::string path, bytes, checksum;  // all empty: the config's initial policy
};

InitPolicy ReadInitPolicy(const std::string& path) {
  InitPolicy init;
  if (path.empty()) return init;
  init.path = path;
  init.bytes = ReadFile(path);
  init.checksum = Printf("%016" PRIx64, HashName(init.bytes));
  return init;
}

// Starts `search` from the checkpoint `bytes` (the file `path`'s): a warm start.
void WarmStart(PolicySearch* search, const std::string& bytes, const std::string& path) {
  const PolicyCheckpoint warm = DecodeCheckpoint(bytes, path);
  search->StartFrom(warm.policy, warm.filter, path);
}

// The provenance config.json records: the oracle's and the initial policy's.
Json RunRecord(const RunOracle& oracle, const InitPolicy& init) {
  Json j = OracleRecord(oracle);
  if (!init.path.empty()) {
    j["init_policy"] = init.path;
    j["init_policy_checksum"] = init.checksum;
  }
  return j;
}

// The difference between the initial policy a run directory's config.json (`record`) names and
// `init`, or empty.
std::string InitPolicyDifference(const Json& record, const InitPolicy& init) {
  const std::string was = record.value("init_policy_checksum", "");
  if (was == init.checksum) return "";
  return Str("key 'init_policy_checksum' is \"", was, "\" there, \"", init.checksum, "\" here (",
             init.path.empty() ? std::string("no initial policy") : init.path, ")");
}

// The state.json of an unfinished run in `dir` for `config`, or null when there is none to resume.
// Throws thor::Error for a state of another config or a damaged file.
Json ReadResumableState(const std::string& dir, const PolicySearchConfig& config, const RunOracle& oracle,
                        const InitPolicy& init) {
  const std::string path = dir + "/state.json";
  if (dir.empty() || !FileExists(path) || RunDir::IsFinished(dir)) return nullptr;
  Json state;
  try {
    state = Json::parse(ReadFile(path));
  } catch (const nlohmann::json::exception& e) {
    throw Error(Str(path, ": not valid JSON (damaged run state): ", e.what()));
  }
  Require(state.is_object() && state.value("format", "") == kStateFormat && state.value("format_version", 0) == kStateVersion,
          Str(path, ": not a run state of this version (format ", kStateFormat, " ", kStateVersion, ")"));
  std::string checksum = state.value("checksum", "");
  Json body = state;
  body.erase("checksum");
  Require(checksum == JsonChecksum(body), Str(path, ": checksum mismatch: the run state was modified or damaged"));
  const std::vector<std::string> diffs = LearnerDifferences(state["config"], RunConfigJson(config, oracle.file()));
  Require(diffs.empty(), Str(dir, " holds an unfinished run of another config (", Join(diffs, "; "),
                             "); remove the directory, overwrite it or choose another --out"));
  // the same path may hold another oracle by now (refitted); states before this field cannot tell
  if (state.contains("oracle_checksum")) {
    const std::string was = state["oracle_checksum"].get<std::string>();
    Require(was == oracle.checksum(),
            Str(dir, " holds an unfinished run shaped by another oracle (oracle_checksum: was '", was, "', now '",
                oracle.checksum(), "' in ", oracle.Describe(), "); remove the directory or choose another --out"));
  }
  const std::string object = oracle.is_object() ? oracle.label() : "";
  Require(state.value("oracle_object", "") == object,
          Str(dir, " holds an unfinished run shaped by another oracle (oracle_object: was '",
              state.value("oracle_object", ""), "', now '", object, "'); remove the directory or choose another --out"));
  const std::string record_path = dir + "/config.json";
  const std::string init_difference =
      InitPolicyDifference(FileExists(record_path) ? ReadJsonFile(record_path) : Json::object(), init);
  Require(init_difference.empty(), Str(dir, " holds an unfinished run from another initial policy (", init_difference,
                                       "); remove the directory or choose another --out"));
  return state;
}

// False when `dir` holds no finished run. A finished run of `config`'s learner settings and oracle
// goes into `result` as it is (true); one of others throws thor::Error naming what differs.
bool ReadFinishedRun(const std::string& dir, const PolicySearchConfig& config, const RunOracle& oracle,
                     const InitPolicy& init, RunResult* result) {
  if (dir.empty() || !RunDir::IsFinished(dir)) return false;
  const std::string keep = "; it is left as it is: overwrite it explicitly (thor train --overwrite, "
                           "thor.train(..., overwrite=True)) or choose another output directory";
  Json record;
  RunConfigFile recorded;
  try {
    record = ReadJsonFile(dir + "/config.json");
    Require(record.is_object() && record.contains("config"), "no \"config\" object");
    // read over today's defaults, so that a key added since the run is not a difference
    recorded = RunConfigFromJson(record["config"], dir + "/config.json");
  } catch (const Error& e) {
    throw Error(Str(dir, " holds a finished run whose config cannot be read (", e.what(), ")", keep));
  }
  std::vector<std::string> diffs = LearnerDifferences(RunConfigJson(recorded.config, recorded.oracle_file),
                                                      RunConfigJson(config, oracle.file()));
  // the same path may hold another oracle by now; runs recorded before the field cannot tell
  const Json now = OracleRecord(oracle);
  if (record.contains("oracle_checksum")) {
    const std::string was = record.value("oracle_checksum", ""), is = now.value("oracle_checksum", "");
    if (was != is) diffs.push_back(Str("key 'oracle_checksum' is \"", was, "\" there, \"", is, "\" here"));
  }
  if (record.value("oracle_object", "") != now.value("oracle_object", ""))
    diffs.push_back(Str("key 'oracle_object' is \"", record.value("oracle_object", ""), "\" there, \"",
                        now.value("oracle_object", ""), "\" here"));
  if (const std::string d = InitPolicyDifference(record, init); !d.empty()) diffs.push_back(d);
  Require(diffs.empty(), Str(dir, " holds a finished run of another config (", Join(diffs, "; "), ")", keep));
  const Json summary = ReadJsonFile(dir + "/summary.json");
  result->config = recorded.config;
  result->schedule = recorded.schedule;
  result->curve = ReadProgress(dir + "/progress.csv");
  result->resumed_at = summary.value("resumed_at", -1);
  result->diverged = summary.value("status", "") == "diverged";
  result->wall_s = summary.value("wall_s", 0.0);
  result->already_finished = true;
  return true;
}

// Clears the run `dir` holds (its files, not others the directory may hold) for a fresh run.
void RemoveRunFiles(const std::string& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return;
  for (const char* name : kRunFiles) std::filesystem::remove(dir + "/" + name, ec);
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("policy_iter", 0) == 0 && name.size() > 4 && name.compare(name.size() - 4, 4, ".bin") == 0)
      std::filesystem::remove(entry.path(), ec);
  }
}

}  // namespace

std::vector<std::string> LearnerDifferences(const Json& there, const Json& here) {
  std::vector<std::string> diffs;
  for (auto it = here.begin(); it != here.end(); ++it) {
    if (IsScheduleKey(it.key())) continue;
    if (!there.contains(it.key()) || there[it.key()] != it.value())
      diffs.push_back(Str("key '", it.key(), "' is ", there.contains(it.key()) ? there[it.key()].dump() : "missing",
                          " there, ", it.value().dump(), " here"));
  }
  for (auto it = there.begin(); it != there.end(); ++it)
    if (!here.contains(it.key()) && !IsScheduleKey(it.key()))
      diffs.push_back(Str("key '", it.key(), "' is there only"));
  return diffs;
}

std::string RunStateText(const PolicySearch& search, int next_iteration, double wall_s, const Logger::Offsets& progress) {
  const RunOracle& oracle = search.oracle();
  Json body = {{"format", kStateFormat},
               {"format_version", kStateVersion},
               {"config", RunConfigJson(search.config(), oracle.file())},
               {"oracle_checksum", oracle.checksum()},
               {"next_iteration", next_iteration},
               {"wall_s", wall_s},
               {"progress_bytes", {progress.csv, progress.jsonl}},
               {"search", search.SaveState()}};
  if (oracle.is_object()) body["oracle_object"] = oracle.label();
  body["checksum"] = JsonChecksum(body);
  return body.dump() + "\n";
}

void SaveRunState(const std::string& path, const PolicySearch& search, int next_iteration, double wall_s,
                  const Logger::Offsets& progress) {
  WriteFileAtomic(path, RunStateText(search, next_iteration, wall_s, progress));
}

namespace {

// The run's callbacks on rank 0, in the order they run: its own first, then the caller's, then the
// state (a run that stops or diverges leaves the state of the iteration before); `*state` is the last.
std::vector<std::shared_ptr<RunCallback>> RunCallbacks(const RunOptions& options,
                                                       std::shared_ptr<StateCallback>* state) {
  const RunSchedule& schedule = options.schedule;
  std::vector<std::shared_ptr<RunCallback>> callbacks;
  if (schedule.checkpoint_every > 0) callbacks.push_back(std::make_shared<CheckpointCallback>(schedule.checkpoint_every));
  callbacks.push_back(std::make_shared<DivergenceCallback>());
  if (schedule.stop_early) callbacks.push_back(std::make_shared<StopAtRewardCallback>(schedule.stop_reward));
  callbacks.insert(callbacks.end(), options.callbacks.begin(), options.callbacks.end());
  if (schedule.state_every > 0) {
    *state = std::make_shared<StateCallback>(schedule.state_every);
    callbacks.push_back(*state);
  }
  return callbacks;
}

// The run directory as rank 0 opened it: a fresh run, a finished one left as it is, or an interrupted
// one to resume.
struct OpenedRun {
  std::optional<DirLock> lock;     // rank 0's, on the run directory, for as long as the run writes there
  bool finished = false;           // returned as it is (result filled from its files)
  std::unique_ptr<RunDir> dir;     // rank 0's, for a run to make
  std::unique_ptr<Logger> logger;  // rank 0's
  int first = 0;                   // the iteration to start at
  double wall_before = 0;          // seconds the run had spent before it was interrupted
};

// Takes the lock of the run directory `dir` into `*lock`; throws RunDirInUse when another holds it.
void LockRunDir(const std::string& dir, std::optional<DirLock>* lock) {
  *lock = DirLock::TryLock(dir);
  if (!lock->has_value())
    throw RunDirInUse(Str(dir, " is in use: another process is running in it (it holds the directory's lock); "
                               "wait for that run to end, or choose another output directory"));
}

// Rank 0 opens `options.out_dir` and hands the outcome to the others ("N" fresh, "F" finished,
// "S<state>" resumed, "B<message>" the directory in use by another process, "E<message>" an error on
// every rank); every rank's `search` then starts where the run does (a resumed state, a warm start,
// or its initial policy).
OpenedRun OpenRun(PolicySearch* search, const RunOracle& oracle, const RunOptions& options, Comm& comm,
                  RunResult* result) {
  const bool lead = comm.rank() == 0;
  const PolicySearchConfig& c = search->config();
  OpenedRun run;
  Json state;
  std::string outcome = "N";
  InitPolicy init;
  if (lead) {
    try {
      // before anything is read or cleared there: a run going on in it is left alone
      std::error_code ec;
      if (!options.out_dir.empty() && std::filesystem::is_directory(options.out_dir, ec))
        LockRunDir(options.out_dir, &run.lock);
      init = ReadInitPolicy(options.init_policy);
      if (!options.overwrite && ReadFinishedRun(options.out_dir, c, oracle, init, result)) {
        outcome = "F";
      } else {
        if (options.overwrite) RemoveRunFiles(options.out_dir);
        // a write killed midway left its temporary behind: no state or summary is in it
        if (!options.out_dir.empty()) result->removed_temporaries = RemoveStaleTemporaries(options.out_dir);
        if (!options.overwrite) state = ReadResumableState(options.out_dir, c, oracle, init);
      }
      // checked before the run directory is made, so that a policy that does not fit leaves none
      if (outcome == "N" && state.is_null() && !init.path.empty()) WarmStart(search, init.bytes, init.path);
      if (outcome == "F") {
        // nothing to open: the finished run is returned as it is
      } else if (state.is_null()) {
        run.dir = std::make_unique<RunDir>(options.out_dir, RunConfigJson(c, oracle.file(), options.schedule), c.seed,
                                           options.command_line, RunRecord(oracle, init));
        if (!run.lock) LockRunDir(options.out_dir, &run.lock);  // made just now
        run.logger = std::make_unique<Logger>(run.dir->File("progress.csv"), run.dir->File("progress.jsonl"));
      } else {
        // an interrupted run of this config: its state, and its rows up to that state
        run.dir = std::make_unique<RunDir>(RunDir::Open(options.out_dir));
        run.logger = std::make_unique<Logger>(run.dir->File("progress.csv"), run.dir->File("progress.jsonl"),
                                              Logger::Offsets{state["progress_bytes"][0].get<int64_t>(),
                                                              state["progress_bytes"][1].get<int64_t>()});
        result->curve = ReadProgress(run.dir->File("progress.csv"));
        Require(int(result->curve.size()) == state["next_iteration"].get<int>(),
                Str(run.dir->File("progress.csv"), ": ", result->curve.size(), " rows, the run state is at iteration ",
                    state["next_iteration"].get<int>()));
        outcome = Str('S', state.dump());
      }
    } catch (const RunDirInUse& e) {
      outcome = Str('B', e.what());
    } catch (const Error& e) {
      outcome = Str('E', e.what());
    }
  }
  comm.Broadcast(&outcome);
  const std::string_view body = std::string_view(outcome).substr(1);
  if (outcome[0] == 'B') throw RunDirInUse(std::string(body));
  if (outcome[0] == 'E') throw Error(std::string(body));
  if (outcome[0] == 'F') {
    run.finished = true;
    return run;
  }
  if (!lead && outcome[0] == 'S') state = Json::parse(body);
  // the other ranks start from the bytes rank 0 read (the file need not be on their machines)
  if (outcome[0] == 'N' && !options.init_policy.empty() && comm.size() > 1) {
    comm.Broadcast(&init.bytes);
    if (!lead) WarmStart(search, init.bytes, options.init_policy);
  }
  if (!state.is_null()) {
    search->RestoreState(state["search"]);
    run.first = state["next_iteration"].get<int>();
    run.wall_before = state["wall_s"].get<double>();
  }
  return run;
}

// Rank 0 ends the run: every row on disk, then policy.bin, then the summary that says it is finished.
void FinishRun(const PolicySearch& search, const RunResult& result, RunDir& dir, Logger& logger) {
  const PolicySearchConfig& c = search.config();
  logger.Sync();
  search.Save(dir.File("policy.bin"), {{"env", c.env}, {"horizon", c.horizon}, {"iteration", int(result.curve.size())}});
  double last10 = 0;
  const size_t n = result.curve.size();
  const size_t from = n > 10 ? n - 10 : 0;
  for (size_t i = from; i < n; ++i) last10 += result.curve[i].ep_reward_mean / double(n - from);
  Json summary = {{"iterations", int(n)},
                  {"env_steps", n ? result.curve.back().env_steps : 0.0},
                  {"final_ep_reward_mean", n ? result.curve.back().ep_reward_mean : 0.0},
                  {"last10_ep_reward_mean", last10},
                  {"wall_s", result.wall_s}};
  if (result.resumed_at >= 0) summary["resumed_at"] = result.resumed_at;
  if (result.stopped_at >= 0) summary["stopped_at"] = result.stopped_at;
  dir.Finish(summary, result.diverged ? "diverged" : "complete");
  std::error_code ec;
  std::filesystem::remove(dir.File("state.json"), ec);  // a finished run has nothing to resume
}

RunResult RunLoop(const PolicySearchConfig& config, envs::EnvFactory make_env, const RunOracle& oracle,
                  const RunOptions& options) {
  const Clock::time_point start = Clock::now();
  for (const std::shared_ptr<RunCallback>& callback : options.callbacks)
    Require(callback != nullptr, "RunOptions: a callback is null");
  Comm& comm = options.comm != nullptr ? *options.comm : SerialComm();
  const bool lead = comm.rank() == 0;  // reads and writes the run directory
  PolicySearch search(config, std::move(make_env), oracle, &comm, options.schedule.num_threads);
  RunResult result;
  result.config = search.config();
  result.schedule = options.schedule;
  const PolicySearchConfig& c = result.config;
  OpenedRun run = OpenRun(&search, oracle, options, comm, &result);
  if (run.finished) {
    result.already_finished = true;
    return result;
  }
  // after the logger: done with its files before they close
  std::shared_ptr<StateCallback> state_callback;
  const std::vector<std::shared_ptr<RunCallback>> callbacks =
      lead ? RunCallbacks(options, &state_callback) : std::vector<std::shared_ptr<RunCallback>>();
  if (run.first > 0) {
    result.resumed_at = run.first;
    if (options.on_resume) options.on_resume(run.first);
  }
  for (const std::shared_ptr<RunCallback>& callback : callbacks) callback->AtStart(*run.dir, run.first);
  for (int it = run.first; it < c.iterations; ++it) {
    IterationStats stats = search.Iterate(it);
    stats.wall_s = run.wall_before + Seconds(start, Clock::now());
    if (lead) {
      RecordMetrics(stats, run.logger.get());
      run.logger->Dump();
    }
    result.curve.push_back(stats);
    if (options.on_iteration) options.on_iteration(stats);
    // rank 0's callbacks decide, in order, until one ends the run; the other ranks follow
    RunControl control = RunControl::kContinue;
    if (lead) {
      const RunProgress progress{search, result.curve, *run.dir, *run.logger, it, it + 1 == c.iterations};
      for (const std::shared_ptr<RunCallback>& callback : callbacks) {
        control = callback->AfterIteration(progress);
        if (control != RunControl::kContinue) break;
      }
    }
    if (comm.size() > 1) {
      std::string decided(1, char('0' + int(control)));
      comm.Broadcast(&decided);
      control = RunControl(decided[0] - '0');
    }
    if (control == RunControl::kDiverged) {
      result.diverged = true;
      break;
    }
    if (control == RunControl::kStop) {
      if (it + 1 < c.iterations) result.stopped_at = it + 1;
      break;
    }
  }
  if (state_callback) state_callback->Flush();
  result.wall_s = run.wall_before + Seconds(start, Clock::now());
  if (lead) FinishRun(search, result, *run.dir, *run.logger);
  return result;
}

}  // namespace

RunResult RunPolicySearch(const PolicySearchConfig& config, envs::EnvFactory make_env, const RunOracle& oracle,
                          const RunOptions& options) {
  try {
    return RunLoop(config, std::move(make_env), oracle, options);
  } catch (const std::bad_alloc&) {
    // past the check before the run (run_memory.h), which counts the buffers a run is sure to hold
    // and not every temporary: the same kind of message, not an abort
    throw Error(Str("out of memory (std::bad_alloc) in the run of ", config.env, " into '", options.out_dir,
                    "': its settings need more memory than this process can have (timesteps_per_batch ",
                    config.timesteps_per_batch, ", horizon ",
                    config.horizon > 0 ? Str(config.horizon) : std::string("the task's"), ", num_envs ", config.num_envs,
                    ", policy_hidden ", SizesText(config.policy_hidden), ", critic_hidden ",
                    SizesText(config.critic_hidden), "); lower the largest of them"));
  }
}

RunResult RunPolicySearch(const PolicySearchConfig& config, const RunOracle& oracle, const RunOptions& options) {
  const PolicySearchConfig resolved = ResolveBuiltin(config);
  return RunPolicySearch(resolved, BuiltinEnvFactory(resolved), oracle, options);
}

}  // namespace thor::algos
