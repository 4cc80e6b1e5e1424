#include "thor/algos/policy_search.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "thor/algos/advantage.h"
#include "thor/algos/checkpoint.h"
#include "thor/algos/critic.h"
#include "thor/algos/rollout.h"
#include "thor/algos/trpo.h"
#include "thor/core/check.h"
#include "thor/core/error.h"
#include "thor/core/logger.h"
#include "thor/core/progress.h"
#include "thor/core/rng.h"
#include "thor/core/run_dir.h"
#include "thor/envs/registry.h"

namespace thor::algos {

bool PolicySearchConfig::Validate(std::string* error) const {
  auto fail = [&](const std::string& msg) {
    *error = msg;
    return false;
  };
  if (env.empty()) return fail("env must name a task");
  if (!envs::BuiltinRegistry().Contains(env)) {
    std::string ids;
    for (const std::string& id : envs::BuiltinRegistry().Ids()) ids += (ids.empty() ? "" : ", ") + id;
    return fail(Str("env '", env, "' is not a known task (known: ", ids, ")"));
  }
  if (horizon < 0) return fail(Str("horizon must be >= 0 (0: the task's default), got ", horizon));
  if (algo != "trpo" && algo != "thor" && algo != "aggrevated")
    return fail(Str("algo must be 'trpo', 'thor' or 'aggrevated', got '", algo, "'"));
  if (horizon_k < 0) return fail(Str("horizon_k must be >= 0 (0: k >= H), got ", horizon_k));
  if (tail != "none" && tail != "critic") return fail(Str("tail must be 'none' or 'critic', got '", tail, "'"));
  if (algo == "trpo" && !oracle.empty()) return fail("algo 'trpo' takes no oracle (use algo 'thor' with k >= H)");
  if (algo == "aggrevated" && oracle.empty()) return fail("algo 'aggrevated' needs an oracle file");
  if (iterations < 1) return fail(Str("iterations must be >= 1, got ", iterations));
  if (timesteps_per_batch < 1) return fail(Str("timesteps_per_batch must be >= 1, got ", timesteps_per_batch));
  if (num_envs < 1 || num_envs > 4096) return fail(Str("num_envs must be in [1, 4096], got ", num_envs));
  if (num_threads < 1 || num_threads > 256) return fail(Str("num_threads must be in [1, 256], got ", num_threads));
  if (!(discount >= 0 && discount <= 1)) return fail(Str("discount must be in [0, 1], got ", discount));
  if (!(gae_lambda >= 0 && gae_lambda <= 1)) return fail(Str("gae_lambda must be in [0, 1], got ", gae_lambda));
  for (int h : policy_hidden)
    if (h < 1) return fail(Str("policy_hidden sizes must be >= 1, got ", h));
  for (int h : critic_hidden)
    if (h < 1) return fail(Str("critic_hidden sizes must be >= 1, got ", h));
  if (activation != "tanh" && activation != "relu")
    return fail(Str("activation must be 'tanh' or 'relu', got '", activation, "'"));
  if (precision != "float64" && precision != "float32")
    return fail(Str("precision must be 'float64' or 'float32', got '", precision, "'"));
  if (!(output_scale > 0)) return fail(Str("output_scale must be > 0, got ", output_scale));
  if (!std::isfinite(init_log_std)) return fail("init_log_std must be finite");
  if (!(obs_clip > 0)) return fail(Str("obs_clip must be > 0, got ", obs_clip));
  if (!(max_kl > 0)) return fail(Str("max_kl must be > 0, got ", max_kl));
  if (cg_iters < 1) return fail(Str("cg_iters must be >= 1, got ", cg_iters));
  if (!(cg_damping >= 0)) return fail(Str("cg_damping must be >= 0, got ", cg_damping));
  if (max_backtracks < 1) return fail(Str("max_backtracks must be >= 1, got ", max_backtracks));
  if (!(accept_ratio >= 0)) return fail(Str("accept_ratio must be >= 0, got ", accept_ratio));
  if (!(critic_mix > 0 && critic_mix <= 1)) return fail(Str("critic_mix must be in (0, 1], got ", critic_mix));
  if (!(critic_l2 >= 0)) return fail(Str("critic_l2 must be >= 0, got ", critic_l2));
  if (critic_lbfgs_iters < 0) return fail(Str("critic_lbfgs_iters must be >= 0, got ", critic_lbfgs_iters));
  if (checkpoint_every < 0) return fail(Str("checkpoint_every must be >= 0, got ", checkpoint_every));
  return true;
}

#define THOR_CONFIG_KEYS(X)                                                                              \
  X(env) X(horizon) X(algo) X(horizon_k) X(tail) X(oracle) X(seed) X(iterations) X(timesteps_per_batch) \
  X(num_envs) X(num_threads) X(discount) X(gae_lambda) X(policy_hidden) X(critic_hidden) X(activation)   \
  X(precision) X(output_scale) X(init_log_std) X(obs_clip) X(max_kl) X(cg_iters) X(cg_damping) X(max_backtracks)    \
  X(accept_ratio) X(critic_mix) X(critic_l2) X(critic_lbfgs_iters) X(checkpoint_every) X(stop_reward)  \
  X(stop_early)

Json PolicySearchConfig::ToJson() const {
  Json j;
#define THOR_WRITE_KEY(k) j[#k] = k;
  THOR_CONFIG_KEYS(THOR_WRITE_KEY)
#undef THOR_WRITE_KEY
  return j;
}

PolicySearchConfig PolicySearchConfig::FromJson(const Json& j, const std::string& where) {
  std::vector<std::string> keys;
#define THOR_KEY_NAME(k) keys.push_back(#k);
  THOR_CONFIG_KEYS(THOR_KEY_NAME)
#undef THOR_KEY_NAME
  RejectUnknownKeys(j, keys, where);
  PolicySearchConfig c;
#define THOR_READ_KEY(k) ReadKey(j, #k, &c.k, where);
  THOR_CONFIG_KEYS(THOR_READ_KEY)
#undef THOR_READ_KEY
  return c;
}

void PolicySearchConfig::ApplyOverrides(const std::vector<std::string>& assignments) {
  Json j = ToJson();
  for (const std::string& a : assignments) ApplyOverride(&j, a);
  *this = FromJson(j, "--set");
}

int EffectiveHorizonK(const PolicySearchConfig& config, int horizon) {
  if (config.algo == "trpo") return horizon;
  if (config.algo == "aggrevated") return 1;
  return (config.horizon_k == 0 || config.horizon_k >= horizon) ? horizon : config.horizon_k;
}

std::string RunName(const PolicySearchConfig& config) {
  const int H = config.horizon > 0 ? config.horizon : envs::FindSpec(config.env).max_episode_steps;
  const int k = EffectiveHorizonK(config, H);
  return Str(config.env, "__", config.algo, "__k", (k >= H ? std::string("H") : std::to_string(k)), "__s",
             config.seed);
}

namespace {

std::string FormatFixed(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.1f", v);
  return buf;
}

double ExplainedVariance(const Vec& pred, const Vec& target) {
  const double var = (target.array() - target.mean()).square().mean();
  const Vec diff = target - pred;
  const double var_res = (diff.array() - diff.mean()).square().mean();
  return var > 0 ? 1.0 - var_res / var : std::nan("");
}

}  // namespace

class PolicySearchImpl {
 public:
  PolicySearchImpl(const PolicySearchConfig& c, const CostToGoOracle* o) : config(c), oracle(o) {
    std::string error;
    if (!config.Validate(&error)) throw Error("config: " + error);
    // the task and its copies
    envs::EnvOptions env_options;
    env_options.horizon = config.horizon;
    const std::string env_id = config.env;
    envs::VectorEnv::Factory factory = [env_id, env_options] { return envs::MakeEnv(env_id, env_options); };
    const std::unique_ptr<envs::Env> probe = factory();
    obs_dim = probe->obs_dim();
    H = probe->horizon();
    k = EffectiveHorizonK(config, H);
    if (oracle != nullptr)
      Require(oracle->obs_dim() == obs_dim, Str("oracle expects observations of dimension ", oracle->obs_dim(),
                                                ", task '", env_id, "' has ", obs_dim));
    collector = std::make_unique<RolloutCollector>(factory, config.num_envs, config.num_threads,
                                                   DeriveSeed(config.seed, "rollout"));
    // policy, filter and critic, each initialised from its own stream
    const nn::Activation act = nn::ParseActivation(config.activation);
    const envs::Space& aspace = probe->action_space();
    policy = nn::Policy(aspace.is_discrete() ? nn::PolicyKind::kCategorical : nn::PolicyKind::kGaussian, obs_dim,
                        aspace.is_discrete() ? aspace.n : aspace.dim(), config.policy_hidden, act,
                        config.init_log_std);
    Rng policy_rng(DeriveSeed(config.seed, "policy_init"));
    policy.Init(policy_rng, config.output_scale);
    policy.set_precision(nn::ParsePrecision(config.precision));
    filter = nn::ObsFilter(obs_dim, config.obs_clip);
    critic = Critic(obs_dim, config.critic_hidden, act, H,
                    CriticOptions{config.critic_mix, config.critic_l2, config.critic_lbfgs_iters});
    Rng critic_rng(DeriveSeed(config.seed, "critic_init"));
    critic.Init(critic_rng);
    critic.set_precision(nn::ParsePrecision(config.precision));
    trpo = std::make_unique<TrpoUpdater>(
        TrpoOptions{config.max_kl, config.cg_iters, config.cg_damping, config.max_backtracks, config.accept_ratio});
    adv_config.discount = config.discount;
    adv_config.gae_lambda = config.gae_lambda;
    adv_config.horizon_k = k;
    adv_config.tail = ParseTail(config.tail);
  }

  IterationReport Iterate(int it, Logger* logger) {
    using Clock = std::chrono::steady_clock;
    auto seconds = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); };
    IterationReport rep;
    const Clock::time_point t0 = Clock::now();
    // Alg. 1 line 4: roll out the current policy (whole episodes)
    collector->Collect(policy, &filter, /*filter_update=*/true, config.timesteps_per_batch, uint64_t(it),
                       /*deterministic=*/false, &batch);
    const Index T = batch.num_steps();
    env_steps += double(batch.env_steps);
    const Clock::time_point t1 = Clock::now();

    // eq. 1: shaped rewards r' = r + gamma Ve(s', t+1) - Ve(s, t), Ve = 0 after a path's end
    shaped = batch.rewards;
    if (oracle != nullptr) {
      ve.resize(T);
      oracle->Values(batch.raw_obs, batch.time_steps, ve);
      for (int p = 0; p < batch.num_paths(); ++p) {
        const Index s = batch.path_start[p], L = batch.path_length[p];
        path_values.resize(L + 1);
        path_values.head(L) = ve.segment(s, L);
        path_values[L] = 0.0;
        ShapeRewards(batch.rewards.segment(s, L), path_values, config.discount, shaped.segment(s, L));
      }
    }
    // old critic b(s, t/H), 0 after the end of a path; k-step truncated GAE per path (spec §3)
    critic.Features(batch.obs, batch.time_steps, &features);
    values.resize(T);
    critic.Predict(features, values);
    advantages.resize(T);
    returns.resize(T);
    for (int p = 0; p < batch.num_paths(); ++p) {
      const Index s = batch.path_start[p], L = batch.path_length[p];
      path_values.resize(L + 1);
      path_values.head(L) = values.segment(s, L);
      path_values[L] = 0.0;
      TruncatedAdvantage(shaped.segment(s, L), path_values, adv_config, advantages.segment(s, L),
                         returns.segment(s, L));
    }
    const double ev_before = ExplainedVariance(values, returns);
    Standardize(advantages);
    const Clock::time_point t2 = Clock::now();

    // refit the critic on the truncated shaped return G
    const CriticFitSummary fit = critic.Fit(features, returns, values);
    const Clock::time_point t3 = Clock::now();

    // one TRPO step on the policy
    const TrpoStepSummary step = trpo->Step(batch.obs, batch.actions, batch.dist, advantages, &policy);
    const Clock::time_point t4 = Clock::now();

    const Vec& ep = batch.episode_returns;
    rep.ep_reward_mean = ep.mean();
    rep.ep_reward_std = std::sqrt((ep.array() - rep.ep_reward_mean).square().mean());
    rep.ep_reward_min = ep.minCoeff();
    rep.ep_reward_max = ep.maxCoeff();
    rep.ep_count = batch.num_paths();
    rep.steps = T;
    rep.policy_columns = collector->last_forward_columns();
    rep.critic_evals = fit.evaluations;
    rep.cg_iterations = step.cg.iterations;
    rep.line_search_evals = step.line_search_evals;
    rep.rollout_s = seconds(t0, t1);
    rep.advantage_s = seconds(t1, t2);
    rep.critic_s = seconds(t2, t3);
    rep.policy_s = seconds(t3, t4);
    if (logger != nullptr) {
      // explained variance after the fit (diagnostic, outside the timed phases)
      pred_after.resize(T);
      critic.Predict(features, pred_after);
      logger->Record("iteration", it);
      logger->Record("env_steps", env_steps);
      logger->Record("ep_reward_mean", rep.ep_reward_mean);
      logger->Record("ep_reward_std", rep.ep_reward_std);
      logger->Record("ep_count", rep.ep_count);
      logger->Record("ep_len_mean", double(T) / rep.ep_count);
      logger->Record("ep_reward_min", rep.ep_reward_min);
      logger->Record("ep_reward_max", rep.ep_reward_max);
      logger->Record("kl", step.kl);
      logger->Record("entropy", step.entropy);
      logger->Record("surrogate_improvement", step.improvement);
      logger->Record("expected_improvement", step.expected_improvement);
      logger->Record("line_search_fraction", step.step_fraction);
      logger->Record("step_accepted", step.accepted ? 1 : 0);
      logger->Record("cg_iterations", step.cg.iterations);
      logger->Record("cg_residual", step.cg.final_residual);
      logger->Record("critic_loss_before", fit.loss_before);
      logger->Record("critic_loss_after", fit.loss_after);
      logger->Record("critic_evals", fit.evaluations);
      logger->Record("explained_variance_before", ev_before);
      logger->Record("explained_variance_after", ExplainedVariance(pred_after, returns));
      logger->Record("shaped_reward_mean", shaped.mean());
    }
    return rep;
  }

  PolicySearchConfig config;
  const CostToGoOracle* oracle;
  int obs_dim = 0, H = 0, k = 0;
  std::unique_ptr<RolloutCollector> collector;
  nn::Policy policy;
  nn::ObsFilter filter;
  Critic critic;
  std::unique_ptr<TrpoUpdater> trpo;
  AdvantageConfig adv_config;
  Batch batch;
  Vec ve, shaped, values, advantages, returns, pred_after, path_values;
  Mat features;
  double env_steps = 0;
};

PolicySearch::PolicySearch(const PolicySearchConfig& config, const CostToGoOracle* oracle)
    : impl_(std::make_unique<PolicySearchImpl>(config, oracle)) {}
PolicySearch::~PolicySearch() = default;
IterationReport PolicySearch::Iterate(int it, Logger* logger) { return impl_->Iterate(it, logger); }
int PolicySearch::horizon() const { return impl_->H; }
int PolicySearch::horizon_k() const { return impl_->k; }
int PolicySearch::obs_dim() const { return impl_->obs_dim; }
bool PolicySearch::Finite() const {
  return impl_->policy.GetParams().allFinite() && impl_->critic.net().params().allFinite();
}
void PolicySearch::Save(const std::string& path, const Json& meta) const {
  SaveCheckpoint(path, impl_->policy, impl_->filter, meta);
}
std::vector<int> PolicySearch::policy_sizes() const { return impl_->policy.net().sizes(); }
std::vector<int> PolicySearch::critic_sizes() const { return impl_->critic.net().sizes(); }

PolicySearchResult RunPolicySearch(const PolicySearchConfig& config, const CostToGoOracle* oracle,
                                   const std::string& out_dir, const std::string& command_line,
                                   bool show_progress) {
  const auto t_start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  };
  PolicySearch search(config, oracle);
  Json full = config.ToJson();
  full["resolved"] = {{"horizon", search.horizon()}, {"horizon_k", search.horizon_k()},
                      {"obs_dim", search.obs_dim()}, {"oracle", oracle != nullptr}};
  RunDir run_dir(out_dir, full, config.seed, command_line);
  Logger logger(run_dir.File("progress.csv"), run_dir.File("progress.jsonl"));
  ProgressLine progress(config.iterations, show_progress);
  PolicySearchResult result;
  double env_steps = 0;
  for (int it = 0; it < config.iterations; ++it) {
    const IterationReport rep = search.Iterate(it, &logger);
    env_steps += double(rep.steps);
    logger.Record("wall_s", elapsed());
    logger.Dump();
    result.curve.push_back({it, rep.ep_reward_mean, env_steps, rep.ep_reward_max});
    progress.Update(it + 1, Str("reward ", FormatFixed(rep.ep_reward_mean), "  ",
                                long(env_steps / std::max(elapsed(), 1e-9)), " steps/s"));
    if (config.checkpoint_every > 0 && (it + 1) % config.checkpoint_every == 0) {
      char name[64];
      std::snprintf(name, sizeof(name), "policy_iter%04d.bin", it + 1);
      search.Save(run_dir.File(name), {{"env", config.env}, {"iteration", it + 1}});
    }
    // numerical trouble: stop and mark the run diverged
    if (!search.Finite() || !std::isfinite(rep.ep_reward_mean)) {
      result.diverged = true;
      break;
    }
    if (config.stop_early && rep.ep_reward_mean >= config.stop_reward) break;
  }
  progress.Finish();
  result.wall_s = elapsed();
  search.Save(run_dir.File("policy.bin"),
              {{"env", config.env}, {"horizon", search.horizon()}, {"iteration", int(result.curve.size())}});
  double last10 = 0;
  const size_t n = result.curve.size();
  const size_t from = n > 10 ? n - 10 : 0;
  for (size_t i = from; i < n; ++i) last10 += result.curve[i].ep_reward_mean / double(n - from);
  Json summary = {{"iterations", int(n)},
                  {"env_steps", env_steps},
                  {"final_ep_reward_mean", n ? result.curve.back().ep_reward_mean : 0.0},
                  {"last10_ep_reward_mean", last10},
                  {"wall_s", result.wall_s}};
  run_dir.Finish(summary, result.diverged ? "diverged" : "complete");
  return result;
}

}  // namespace thor::algos
