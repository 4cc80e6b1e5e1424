#include "thor/exp/oracle_check.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numeric>
#include <utility>
#if defined(__GLIBC__)
#include <malloc.h>  // malloc_trim
#endif

#include "thor/algos/checkpoint.h"
#include "thor/algos/oracle.h"
#include "thor/algos/oracle_file.h"
#include "thor/algos/policy_search.h"
#include "thor/core/check.h"
#include "thor/core/error.h"
#include "thor/core/format.h"
#include "thor/core/memory.h"
#include "thor/core/rng.h"
#include "thor/envs/registry.h"
#include "thor/envs/vector_env.h"
#include "thor/exp/expert_rollout.h"
#include "thor/tabular/k_step.h"

namespace thor::exp {

namespace {

// Acts for the copies that are still running: a policy on its filtered observations (one batched
// forward pass over those copies, actions drawn in copy order), or uniformly random actions.
class Actor {
 public:
  Actor(const envs::Space& action_space, const StatePolicy& source)
      : space_(action_space), policy_(source.policy), filter_(source.filter), update_filter_(source.update_filter) {}

  // Column i of `actions` for every running copy i; the other columns keep what they hold.
  void Act(const Mat& obs, const std::vector<uint8_t>& running, Rng& rng, Mat* actions) {
    cols_.clear();
    for (int i = 0; i < int(running.size()); ++i)
      if (running[i]) cols_.push_back(i);
    const Index n = Index(cols_.size());
    if (policy_ == nullptr) {
      for (int i : cols_) {
        if (space_.is_discrete()) {
          (*actions)(0, i) = double(rng.UniformInt(uint64_t(space_.n)));
        } else {
          for (Index r = 0; r < actions->rows(); ++r) (*actions)(r, i) = rng.Uniform(space_.low[r], space_.high[r]);
        }
      }
      return;
    }
    if (update_filter_)
      for (int i : cols_) filter_.Update(obs.col(i));
    gathered_.resize(obs.rows(), n);
    for (Index j = 0; j < n; ++j) gathered_.col(j) = obs.col(cols_[j]);
    filtered_.resize(obs.rows(), n);
    filter_.Apply(gathered_, filtered_);
    policy_->Forward(filtered_, &ws_);
    sampled_.resize(policy_->action_rows(), n);
    policy_->Sample(ws_.dist, rng, sampled_);
    for (Index j = 0; j < n; ++j) actions->col(cols_[j]) = sampled_.col(j);
  }

 private:
  const envs::Space& space_;
  const nn::Policy* policy_;
  nn::ObsFilter filter_;
  bool update_filter_;
  std::vector<int> cols_;
  Mat gathered_, filtered_, sampled_;
  nn::PolicyWorkspace ws_;
};

// An action every copy may be stepped with (the copies that have ended are stepped too).
Mat RestingActions(const envs::Space& space, int copies) {
  Mat actions = Mat::Zero(space.dim(), copies);
  if (!space.is_discrete())
    for (Index r = 0; r < actions.rows(); ++r)
      actions.row(r).setConstant(std::clamp(0.0, space.low[r], space.high[r]));
  return actions;
}

// Steps the copies of `vec`, acting on `obs` first, until every copy marked in `running` has ended its
// episode once: before each step `before(i, obs.col(i))`, after it `after(i, reward)` for each running
// copy, then `ended(n)` with the number of copies that have ended so far.
template <class Before, class After, class Ended>
void RunUntilEnded(envs::VectorEnv& vec, Mat obs, std::vector<uint8_t> running, Actor& actor, Rng& rng,
                   Before&& before, After&& after, Ended&& ended) {
  Mat actions = RestingActions(vec.env(0).action_space(), vec.num_envs());
  const int num_started = int(std::count(running.begin(), running.end(), 1));
  int num_running = num_started;
  while (num_running > 0) {
    for (int i = 0; i < vec.num_envs(); ++i)
      if (running[i]) before(i, obs.col(i));
    actor.Act(obs, running, rng, &actions);
    vec.Step(actions);
    for (int i = 0; i < vec.num_envs(); ++i) {
      if (!running[i]) continue;
      after(i, vec.rewards()[i]);
      if (vec.terminated()[i] || vec.truncated()[i]) {
        running[i] = 0;
        --num_running;
      }
    }
    ended(num_started - num_running);
    obs = vec.observations();
  }
}

// glibc keeps the freed mjData of the expert's copies (gigabytes on the MuJoCo tasks) in its heap,
// split by the small blocks allocated among them, so each further check in one process grew the
// resident set: Figure 2a's report over 7 policies peaked at 15.4 GB (5.3 GB with those buffers
// mmap'd instead, 5.1 GB with this; 2026-12-22). Handing the free pages back keeps a sweep's check at
// one policy's peak.
void ReturnFreedMemory() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

}  // namespace

SampledStates SampleStates(const envs::EnvFactory& make_env, const StatePolicy& source, int episodes, int states,
                           uint64_t seed, int num_threads) {
  Require(episodes >= 1, Str("oracle check: episodes must be >= 1, got ", episodes));
  Require(states >= 1, Str("oracle check: states must be >= 1, got ", states));
  envs::VectorEnv vec(make_env, episodes, num_threads);
  const envs::Env& env = vec.env(0);
  const envs::Space& space = env.action_space();
  if (source.policy != nullptr) {
    RequirePolicyFits(env, *source.policy, source.filter, "the policy that samples the states");
  } else if (!space.is_discrete()) {
    Require(space.low.allFinite() && space.high.allFinite(),
            Str("oracle check: uniformly random actions need a bounded action space, ", env.id(), " has ",
                space.ToString()));
  }

  // whole episodes, every step's state, observation and step index
  vec.Reset(DeriveSeed(seed, "check/sample_reset"));
  Actor actor(space, source);
  Rng action_rng(DeriveSeed(seed, "check/sample_actions"));
  std::vector<Vec> pool_states;
  std::vector<Vec> pool_obs;
  std::vector<int> pool_t;
  SampledStates out;
  out.episodes = episodes;
  out.episode_returns = Vec::Zero(episodes);
  RunUntilEnded(
      vec, vec.observations(), std::vector<uint8_t>(size_t(episodes), 1), actor, action_rng,
      [&](int i, const auto& obs) {
        pool_states.push_back(vec.env(i).GetState());
        pool_obs.emplace_back(obs);
        pool_t.push_back(vec.time_steps()[i]);
      },
      [&](int i, double reward) { out.episode_returns[i] += reward; }, [](int) {});
  out.pool_steps = Index(pool_t.size());
  Require(out.pool_steps >= states,
          Str("oracle check: ", episodes, " episodes made ", out.pool_steps, " steps, fewer than the ", states,
              " states asked for (raise episodes or lower states)"));

  // `states` of the pool, uniformly without replacement (partial Fisher-Yates), in visiting order
  std::vector<Index> pick(size_t(out.pool_steps));
  std::iota(pick.begin(), pick.end(), Index(0));
  Rng pick_rng(DeriveSeed(seed, "check/sample_pick"));
  for (Index j = 0; j < states; ++j)
    std::swap(pick[size_t(j)], pick[size_t(j + Index(pick_rng.UniformInt(uint64_t(out.pool_steps - j))))]);
  pick.resize(size_t(states));
  std::sort(pick.begin(), pick.end());
  out.states.resize(env.state_dim(), states);
  out.obs.resize(env.obs_dim(), states);
  out.time_steps.resize(states);
  for (Index j = 0; j < states; ++j) {
    out.states.col(j) = pool_states[size_t(pick[size_t(j)])];
    out.obs.col(j) = pool_obs[size_t(pick[size_t(j)])];
    out.time_steps[j] = pool_t[size_t(pick[size_t(j)])];
  }
  return out;
}

ExpertValues EstimateExpertValues(const envs::EnvFactory& make_env, const nn::Policy& expert,
                                  const nn::ObsFilter& expert_filter, const SampledStates& at, double discount,
                                  int horizon, int rollouts, uint64_t seed, int num_threads,
                                  const RolloutProgress& progress) {
  const Index n = at.time_steps.size();
  Require(rollouts >= 2, Str("oracle check: rollouts must be >= 2 (for a standard error), got ", rollouts));
  Require(n >= 1 && at.states.cols() == n && at.obs.cols() == n, "oracle check: no states to estimate values at");
  Require(discount >= 0 && discount <= 1, Str("oracle check: discount must be in [0, 1], got ", discount));
  for (Index j = 0; j < n; ++j)
    Require(at.time_steps[j] >= 0 && at.time_steps[j] < horizon,
            Str("oracle check: state ", j, " has step index ", at.time_steps[j], ", outside [0, H = ", horizon, ")"));
  const Index states_per_chunk = std::min<Index>(n, std::max(1, kOracleCheckMaxCopies / rollouts));
  const int copies = int(states_per_chunk) * rollouts;
  envs::VectorEnv vec(make_env, copies, num_threads);
  RequirePolicyFits(vec.env(0), expert, expert_filter, "the expert policy");
  Require(vec.env(0).state_dim() == at.states.rows(),
          Str("oracle check: the states have ", at.states.rows(), " entries, ", vec.env(0).id(), "'s have ",
              vec.env(0).state_dim()));

  ExpertValues out;
  out.mean.resize(n);
  out.se.resize(n);
  Actor actor(vec.env(0).action_space(), StatePolicy{&expert, expert_filter, /*update_filter=*/false});
  Rng action_rng(DeriveSeed(seed, "check/expert_actions"));
  Vec returns(copies), power(copies);
  Mat obs(vec.obs_dim(), copies);
  for (Index first = 0, chunk = 0; first < n; first += states_per_chunk, ++chunk) {
    // copy j * rollouts + m restarts state first + j at its step index: the time limit is H - t from there
    const Index m_states = std::min(states_per_chunk, n - first);
    vec.Reset(DeriveSeed(DeriveSeed(seed, "check/expert_reset"), uint64_t(chunk)));
    std::vector<uint8_t> running(size_t(copies), 0);
    obs = vec.observations();
    for (Index j = 0; j < m_states; ++j) {
      for (int m = 0; m < rollouts; ++m) {
        const int c = int(j) * rollouts + m;
        envs::Env& env = vec.env(c);
        env.SetState(at.states.col(first + j));
        env.set_horizon(horizon - at.time_steps[first + j]);
        env.Observe(obs.col(c));
        running[size_t(c)] = 1;
      }
    }
    returns.setZero();
    power.setOnes();
    RunUntilEnded(
        vec, obs, running, actor, action_rng, [](int, const auto&) {},
        [&](int c, double reward) {
          returns[c] += power[c] * reward;
          power[c] *= discount;
          ++out.env_steps;
        },
        [&](int ended) {
          if (progress) progress(first * rollouts + ended, n * rollouts);
        });
    // mean and standard error over each state's rollouts
    for (Index j = 0; j < m_states; ++j) {
      const Vec g = returns.segment(j * rollouts, rollouts);
      const double mean = g.mean();
      const double var = (g.array() - mean).square().sum() / double(rollouts - 1);
      out.mean[first + j] = mean;
      out.se[first + j] = std::sqrt(var / double(rollouts));
    }
  }
  return out;
}

namespace {

// Error statistics of the states `which` (error = oracle - expert).
OracleErrorStats ErrorStats(const Eigen::Ref<const Vec>& oracle_values, const ExpertValues& expert,
                            const std::vector<Index>& which, int t_begin, int t_end) {
  OracleErrorStats s;
  s.t_begin = t_begin;
  s.t_end = t_end;
  s.states = int(which.size());
  if (which.empty()) return s;
  double sq = 0;
  for (Index j : which) {
    const double err = oracle_values[j] - expert.mean[j];
    s.mean_abs += std::abs(err);
    s.max_abs = std::max(s.max_abs, std::abs(err));
    s.bias += err;
    sq += err * err;
    s.mean_se += expert.se[j];
    s.oracle_mean += oracle_values[j];
    s.expert_mean += expert.mean[j];
  }
  const double count = double(which.size());
  s.mean_abs /= count;
  s.bias /= count;
  s.rmse = std::sqrt(sq / count);
  s.mean_se /= count;
  s.oracle_mean /= count;
  s.expert_mean /= count;

  // the Monte-Carlo noise: SE of the mean |error|, the max's bootstrap SE, and what is left of both
  // once each state's own SE is allowed for
  std::vector<double> abs_err;
  double sq_dev = 0, se_sq = 0;
  for (Index j : which) {
    const double a = std::abs(oracle_values[j] - expert.mean[j]);
    abs_err.push_back(a);
    sq_dev += (a - s.mean_abs) * (a - s.mean_abs);
    se_sq += expert.se[j] * expert.se[j];
    s.max_abs_beyond_noise = std::max(s.max_abs_beyond_noise, a - 2 * expert.se[j]);
  }
  s.mean_abs_se = abs_err.size() > 1 ? std::sqrt(sq_dev / (count - 1) / count) : 0.0;
  s.rmse_noise_corrected = std::sqrt(std::max(0.0, sq / count - se_sq / count));
  Rng rng(DeriveSeed(0, "check/bootstrap_max"));
  double sum = 0, sum_sq = 0;
  for (int b = 0; b < kBootstrapDraws; ++b) {
    double max_b = 0;
    for (size_t i = 0; i < abs_err.size(); ++i) max_b = std::max(max_b, abs_err[rng.UniformInt(abs_err.size())]);
    sum += max_b;
    sum_sq += max_b * max_b;
  }
  const double boot_mean = sum / kBootstrapDraws;
  s.max_abs_se = std::sqrt(std::max(0.0, (sum_sq - kBootstrapDraws * boot_mean * boot_mean) / (kBootstrapDraws - 1)));
  return s;
}

}  // namespace

OracleComparison CompareOracle(const Eigen::Ref<const Vec>& oracle_values, const ExpertValues& expert,
                               const Eigen::Ref<const IVec>& time_steps, int horizon, double discount, int bins,
                               const std::vector<int>& k_values) {
  const Index n = time_steps.size();
  THOR_CHECK_EQ(oracle_values.size(), n);
  THOR_CHECK_EQ(expert.mean.size(), n);
  THOR_CHECK_EQ(expert.se.size(), n);
  Require(horizon >= 1, Str("oracle check: horizon must be >= 1, got ", horizon));
  Require(bins >= 1 && bins <= horizon, Str("oracle check: bins must be in [1, H = ", horizon, "], got ", bins));
  OracleComparison out;
  std::vector<Index> all(static_cast<size_t>(n));
  std::iota(all.begin(), all.end(), Index(0));
  out.overall = ErrorStats(oracle_values, expert, all, 0, horizon);

  // equal bins of [0, H) by step index, edges round(b H / bins)
  std::vector<int> edges;
  for (int b = 0; b <= bins; ++b) edges.push_back(int(std::llround(double(b) * horizon / bins)));
  for (int b = 0; b < bins; ++b) {
    std::vector<Index> in;
    for (Index j = 0; j < n; ++j)
      if (time_steps[j] >= edges[size_t(b)] && time_steps[j] < edges[size_t(b) + 1]) in.push_back(j);
    out.bins.push_back(ErrorStats(oracle_values, expert, in, edges[size_t(b)], edges[size_t(b) + 1]));
  }

  // Theorem 2: 2 gamma^k eps / (1 - gamma^k)
  for (int k : k_values) {
    Require(k >= 1, Str("oracle check: k must be >= 1, got ", k));
    out.bounds.push_back({k, tabular::StationaryBound(discount, k, out.overall.mean_abs),
                          tabular::StationaryBound(discount, k, out.overall.max_abs)});
  }
  return out;
}

bool OracleCheckConfig::Validate(std::string* error) const {
  if (!CheckConfigRanges(*this, error)) return false;
  if (oracle.empty()) {
    *error = "oracle: an oracle file is required";
    return false;
  }
  if (expert.empty()) {
    *error = "expert: an expert policy file or run directory is required";
    return false;
  }
  if (policy.empty()) {
    *error = "policy must be random, initial or a policy file, got ''";
    return false;
  }
  if (policy != "initial" && (!run_config.empty() || !set.empty())) {
    *error = Str("run_config and set describe the initial policy; policy is '", policy, "'");
    return false;
  }
  return true;
}

namespace {

// A policy file, or the policy.bin of a run directory.
std::string PolicyFile(const std::string& path) {
  return std::filesystem::is_directory(path) ? path + "/policy.bin" : path;
}

std::string FormName(bool time_input) { return time_input ? "time-input V^e(s, t)" : "stationary V^e(s)"; }

Json StatsJson(const OracleErrorStats& s) {
  return Json{{"t_begin", s.t_begin},         {"t_end", s.t_end},         {"states", s.states},
              {"mean_abs_error", s.mean_abs}, {"max_abs_error", s.max_abs}, {"bias", s.bias},
              {"rmse", s.rmse},               {"mean_se", s.mean_se},     {"oracle_mean", s.oracle_mean},
              {"expert_mean", s.expert_mean}, {"mean_abs_error_se", s.mean_abs_se},
              {"max_abs_error_se", s.max_abs_se}, {"max_abs_error_beyond_noise", s.max_abs_beyond_noise},
              {"rmse_noise_corrected", s.rmse_noise_corrected}};
}

template <class V>
Json List(const V& v) {
  Json j = Json::array();
  for (Index i = 0; i < v.size(); ++i) j.push_back(v[i]);
  return j;
}

}  // namespace

OracleCheckReport CheckOracle(const OracleCheckConfig& config, const MessageSink& say,
                              const RolloutProgress& progress) {
  const auto start = std::chrono::steady_clock::now();
  const PeakResidentSampler memory;
  std::string error;
  if (!config.Validate(&error)) throw Error("oracle check: " + error);
  OracleCheckReport report;
  report.config = config;

  // the oracle, its form, task, discount and horizon
  const algos::OracleFile file = algos::ReadOracleFile(config.oracle);
  const int horizon = config.horizon > 0 ? config.horizon : file.oracle.horizon();
  report.env = config.env.empty() ? file.env_id : config.env;
  report.value_env = file.env_id;
  report.time_input = file.oracle.time_input();
  report.discount = file.discount;
  algos::RequireOracleFits(file.task(), Str("oracle '", config.oracle, "'"), report.env, file.discount, horizon);
  report.config.horizon = horizon;
  report.config.env = report.env;
  if (config.k_values.empty()) {
    for (int k : {1, 10, 50, 100})
      if (k < horizon) report.config.k_values.push_back(k);
    report.config.k_values.push_back(horizon);
  }
  for (int k : report.config.k_values)
    Require(k >= 1 && k <= horizon, Str("oracle check: k_values: k = ", k, " is outside [1, H = ", horizon, "]"));
  Require(config.bins <= horizon, Str("oracle check: bins must be in [1, H = ", horizon, "], got ", config.bins));

  // the expert and the policy that samples the states
  const std::string expert_path = PolicyFile(config.expert);
  const algos::PolicyCheckpoint expert = algos::LoadCheckpoint(expert_path);
  const envs::EnvOptions env_options{horizon};
  const std::string env_id = report.env;
  const envs::EnvFactory make_env = [env_id, env_options] { return envs::MakeEnv(env_id, env_options); };
  StatePolicy source;
  std::unique_ptr<algos::PolicySearch> learner;
  algos::PolicyCheckpoint saved;
  if (config.policy == "random") {
    report.policy_desc = "uniformly random actions";
  } else if (config.policy == "initial") {
    // the policy a run of this config starts from, its filter taking in observations as the run's does
    Json j = algos::PolicySearchConfig().ToJson();
    if (!config.run_config.empty()) {
      j = algos::ReadRunConfigFile(config.run_config).config.ToJson();
      Require(j["env"] == report.env, Str("oracle check: run config '", config.run_config, "' is for task ",
                                           j["env"].dump(), ", the states are sampled on '", report.env, "'"));
    }
    j["env"] = report.env;
    if (j["horizon"] == 0) j["horizon"] = horizon;
    const std::string what = config.run_config.empty() ? std::string("oracle check: initial policy") : config.run_config;
    algos::PolicySearchConfig run = algos::PolicySearchConfig::FromJson(j, what);
    config.set.ApplyTo(&run, what);
    Require(run.horizon == horizon, Str("oracle check: the run config has horizon ", run.horizon,
                                        ", the oracle H = ", horizon));
    learner = std::make_unique<algos::PolicySearch>(run, make_env, /*oracle=*/algos::RunOracle());
    source = StatePolicy{&learner->policy(), learner->filter(), /*update_filter=*/true};
    report.policy_desc = Str("the initial policy of ", algos::RunName(learner->config()));
  } else {
    const std::string path = PolicyFile(config.policy);
    saved = algos::LoadCheckpoint(path);
    source = StatePolicy{&saved.policy, saved.filter, /*update_filter=*/false};
    report.policy_desc = "policy " + path;
    if (saved.meta.contains("iteration")) report.policy_desc += Str(" (iteration ", saved.meta["iteration"].dump(), ")");
  }

  // 1. states from the policy's own rollouts
  Say(say, Printf("oracle check: %d states from %d episodes of %s on %s (H %d)", config.states, config.episodes,
                  report.policy_desc.c_str(), report.env.c_str(), horizon));
  try {
    report.sampled = SampleStates(make_env, source, config.episodes, config.states, config.seed, config.num_threads);
  } catch (const Error& e) {
    throw Error(Str(config.policy == "random" || config.policy == "initial" ? config.policy : PolicyFile(config.policy),
                    ": ", e.what()));
  }

  // 2. the expert's value there, in the rewards the oracle was fitted on
  Say(say, Printf("oracle check: %d rollouts of the expert %s per state, in %s's rewards, gamma %g", config.rollouts,
                  expert_path.c_str(), report.value_env.c_str(), report.discount));
  const std::string value_id = report.value_env;
  const envs::EnvFactory make_value_env = [value_id, env_options] { return envs::MakeEnv(value_id, env_options); };
  try {
    report.expert = EstimateExpertValues(make_value_env, expert.policy, expert.filter, report.sampled, report.discount,
                                         horizon, config.rollouts, config.seed, config.num_threads, progress);
  } catch (const Error& e) {
    throw Error(Str(expert_path, ": ", e.what()));
  }
  ReturnFreedMemory();

  // 3. the oracle's error against it
  report.oracle_values.resize(report.sampled.time_steps.size());
  if (config.oracle_clip) {
    const algos::ClippedOracle clipped =
        algos::ClipToReturnRange(&file.oracle, envs::FindSpec(report.value_env), horizon, report.discount);
    clipped.Values(report.sampled.obs, report.sampled.time_steps, report.oracle_values);
  } else {
    file.oracle.Values(report.sampled.obs, report.sampled.time_steps, report.oracle_values);
  }
  report.comparison = CompareOracle(report.oracle_values, report.expert, report.sampled.time_steps, horizon,
                                    report.discount, config.bins, report.config.k_values);
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report.peak_resident_bytes = memory.PeakBytes();
  return report;
}

Json OracleCheckReport::ToJson() const {
  Json bins_json = Json::array();
  for (const OracleErrorStats& b : comparison.bins) bins_json.push_back(StatsJson(b));
  Json bounds_json = Json::array();
  for (const BoundRow& b : comparison.bounds)
    bounds_json.push_back({{"k", b.horizon_k}, {"eps_mean_abs", b.with_mean_abs}, {"eps_max_abs", b.with_max_abs}});
  Json states_json = Json::array();
  for (Index j = 0; j < sampled.states.cols(); ++j) states_json.push_back(List(Vec(sampled.states.col(j))));
  return Json{{"config", config.ToJson()},
              {"env", env},
              {"value_env", value_env},
              {"policy", policy_desc},
              {"oracle_form", algos::OracleFormName(time_input)},
              {"time_input", time_input},
              {"horizon", config.horizon},
              {"discount", discount},
              {"episodes", sampled.episodes},
              {"pool_steps", sampled.pool_steps},
              {"episode_return_mean", sampled.episode_returns.size() ? sampled.episode_returns.mean() : 0.0},
              {"expert_env_steps", expert.env_steps},
              {"error", "oracle - expert (Monte-Carlo)"},
              {"overall", StatsJson(comparison.overall)},
              {"bins", bins_json},
              {"theorem2_bound", bounds_json},
              {"per_state",
               {{"t", List(sampled.time_steps)},
                {"oracle", List(oracle_values)},
                {"expert", List(expert.mean)},
                {"expert_se", List(expert.se)},
                {"state", states_json}}},
              {"wall_s", wall_s},
              {"peak_resident_bytes", std::isfinite(peak_resident_bytes) ? Json(peak_resident_bytes) : Json()}};
}

std::string FormatOracleCheck(const OracleCheckReport& r) {
  const OracleCheckConfig& c = r.config;
  std::string out = Printf("oracle check of %s: %s%s, fitted on %s, H = %d, gamma %g\n", c.oracle.c_str(),
                           FormName(r.time_input).c_str(), c.oracle_clip ? ", clipped to the task's return range" : "",
                           r.value_env.c_str(), c.horizon, r.discount);
  out += Printf("states: %d drawn from the %lld steps of %d episodes (return mean %.4g) of %s on %s\n",
                int(r.sampled.time_steps.size()), static_cast<long long>(r.sampled.pool_steps), r.sampled.episodes,
                r.sampled.episode_returns.size() ? r.sampled.episode_returns.mean() : 0.0, r.policy_desc.c_str(),
                r.env.c_str());
  out += Printf("V^e: mean of %d rollouts of the expert from each (s, t) to H in %s's rewards (%lld steps), seed %llu, "
                "%.1f s, peak resident %s\n",
                c.rollouts, r.value_env.c_str(), static_cast<long long>(r.expert.env_steps),
                static_cast<unsigned long long>(c.seed), r.wall_s,
                std::isfinite(r.peak_resident_bytes) ? FormatBytes(r.peak_resident_bytes).c_str() : "unknown");
  out += "error = V^e_hat - V^e; SE = standard error of the Monte-Carlo V^e\n";
  out += Printf("  %-11s %6s %10s %10s %10s %10s %9s %12s %10s\n", "steps t", "states", "mean|err|", "max|err|", "bias",
                "RMSE", "mean SE", "mean V^e_hat", "mean V^e");

  auto row = [&out](const std::string& name, const OracleErrorStats& s) {
    if (s.states == 0) {
      out += Printf("  %-11s %6d\n", name.c_str(), 0);
      return;
    }
    out += Printf("  %-11s %6d %10.4g %10.4g %+10.4g %10.4g %9.3g %12.4g %10.4g\n", name.c_str(), s.states, s.mean_abs,
                  s.max_abs, s.bias, s.rmse, s.mean_se, s.oracle_mean, s.expert_mean);
  };
  row("all", r.comparison.overall);
  for (const OracleErrorStats& b : r.comparison.bins) row(Printf("[%d, %d)", b.t_begin, b.t_end), b);
  out += "the Monte-Carlo noise: SE of mean|err| over the states, bootstrap SE of max|err|, the largest |err| beyond "
         "2 SE of its state's V^e, and the RMSE with the rollouts' variance taken out\n";
  out += Printf("  %-11s %12s %12s %16s %14s\n", "steps t", "mean|err| SE", "max|err| SE", "max beyond noise",
                "RMSE no noise");
  auto noise = [&out](const std::string& name, const OracleErrorStats& s) {
    if (s.states == 0) return;
    out += Printf("  %-11s %12.3g %12.3g %16.4g %14.4g\n", name.c_str(), s.mean_abs_se, s.max_abs_se,
                  s.max_abs_beyond_noise, s.rmse_noise_corrected);
  };
  noise("all", r.comparison.overall);
  for (const OracleErrorStats& b : r.comparison.bins) noise(Printf("[%d, %d)", b.t_begin, b.t_end), b);
  out += "Theorem 2's bound 2 gamma^k eps / (1 - gamma^k), eps taken as the error against the expert's V^e on these "
         "states (a proxy: the theorem's eps is a uniform bound against V*):\n";
  out += Printf("  %6s %18s %18s\n", "k", "eps = mean|err|", "eps = max|err|");
  for (const BoundRow& b : r.comparison.bounds)
    out += Printf("  %6d %18.4g %18.4g\n", b.horizon_k, b.with_mean_abs, b.with_max_abs);
  return out;
}

}  // namespace thor::exp
