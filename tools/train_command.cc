// `thor train`, `thor eval` and `thor check`: policy search (TRPO-GAE, THOR, AggreVaTeD) from the
// command line, evaluation of a trained policy, and the learning checks of the TRPO issue.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "thor/algos/checkpoint.h"
#include "thor/algos/oracle.h"
#include "thor/algos/policy_search.h"
#include "thor/algos/rollout.h"
#include "thor/core/error.h"
#include "thor/core/json_config.h"
#include "thor/envs/registry.h"
#include "thor/exp/curves.h"

namespace thor::cli {
namespace {

std::vector<int> ParseHidden(const std::string& text) {
  std::vector<int> sizes;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      size_t used = 0;
      const int v = std::stoi(item, &used);
      Require(used == item.size() && v > 0, "");
      sizes.push_back(v);
    } catch (const std::exception&) {
      throw Error(Str("--hidden must be a comma-separated list of positive sizes like 64,64, got '", text, "'"));
    }
  }
  Require(!sizes.empty(), Str("--hidden must list at least one size, got '", text, "'"));
  return sizes;
}

struct TrainArgs {
  std::string config_file, env, algo, tail, oracle, out, hidden;
  int iters = 0, batch = 0, k = -1, num_envs = 0, threads = 0, horizon = 0;
  long long seed = -1;
  std::vector<std::string> sets;
  bool quiet = false;
};

algos::PolicySearchConfig BuildConfig(const TrainArgs& a) {
  algos::PolicySearchConfig c;
  if (!a.config_file.empty()) c = algos::PolicySearchConfig::FromJson(ReadJsonFile(a.config_file), a.config_file);
  if (!a.env.empty()) c.env = a.env;
  if (!a.algo.empty()) c.algo = a.algo;
  if (!a.tail.empty()) c.tail = a.tail;
  if (!a.oracle.empty()) c.oracle = a.oracle;
  if (a.horizon > 0) c.horizon = a.horizon;
  if (a.iters > 0) c.iterations = a.iters;
  if (a.batch > 0) c.timesteps_per_batch = a.batch;
  if (a.k >= 0) c.horizon_k = a.k;
  if (a.num_envs > 0) c.num_envs = a.num_envs;
  if (a.threads > 0) c.num_threads = a.threads;
  if (a.seed >= 0) c.seed = uint64_t(a.seed);
  if (!a.hidden.empty()) c.policy_hidden = c.critic_hidden = ParseHidden(a.hidden);
  c.ApplyOverrides(a.sets);
  std::string error;
  if (!c.Validate(&error)) throw Error("config: " + error);
  if (c.algo == "thor" && c.horizon_k == 0 && a.k < 0 && c.oracle.empty())
    std::fprintf(stderr, "note: algo thor without --k and --oracle is TRPO-GAE\n");
  return c;
}

void RunTrain(const TrainArgs& a) {
  const algos::PolicySearchConfig c = BuildConfig(a);
  std::unique_ptr<algos::CostToGoOracle> oracle;
  if (!c.oracle.empty()) oracle = algos::LoadOracle(c.oracle);
  const std::string out = a.out.empty() ? "runs/" + algos::RunName(c) : a.out;
  const algos::PolicySearchResult r =
      algos::RunPolicySearch(c, oracle.get(), out, CommandLine(), !a.quiet && isatty(2));
  const double final_reward = r.curve.empty() ? std::nan("") : r.curve.back().ep_reward_mean;
  std::printf("%s: %zu iterations, %.0f env steps, final ep_reward_mean %.4g, %.1f s%s\n", out.c_str(),
              r.curve.size(), r.curve.empty() ? 0.0 : r.curve.back().env_steps, final_reward, r.wall_s,
              r.diverged ? " (diverged)" : "");
}

void RunEval(const std::string& run, int episodes, bool deterministic, long long seed) {
  Require(episodes >= 1, Str("--episodes must be >= 1, got ", episodes));
  const Json config = ReadJsonFile(run + "/config.json");
  std::string env = config.value("env", "");
  int horizon = config.value("horizon", 0);
  if (config.contains("config")) {  // RunDir may nest the config
    env = config["config"].value("env", env);
    horizon = config["config"].value("horizon", horizon);
  }
  Require(!env.empty(), Str(run, "/config.json: no 'env' key"));
  const algos::PolicyCheckpoint ck = algos::LoadCheckpoint(run + "/policy.bin");
  envs::EnvOptions options;
  options.horizon = horizon;
  // one copy, whole episodes, frozen filter
  algos::RolloutCollector collector([&] { return envs::MakeEnv(env, options); }, 1, 1,
                                    DeriveSeed(uint64_t(seed), "eval"));
  Require(collector.obs_dim() == ck.policy.obs_dim(),
          Str(run, "/policy.bin: policy expects observations of dimension ", ck.policy.obs_dim(), ", task '", env,
              "' has ", collector.obs_dim()));
  nn::ObsFilter filter = ck.filter;
  std::vector<double> returns;
  for (int e = 0; e < episodes; ++e) {
    algos::Batch batch;
    collector.Collect(ck.policy, &filter, /*filter_update=*/false, /*min_steps=*/1, uint64_t(e), deterministic, &batch);
    returns.push_back(batch.episode_returns[0]);
  }
  double mean = 0, std = 0;
  exp::MeanStd(returns, &mean, &std);
  std::printf("%s: %d episodes (%s), ep_reward_mean %.6g, ep_reward_std %.6g\n", env.c_str(), episodes,
              deterministic ? "deterministic" : "stochastic", mean, std);
}

struct CheckTask {
  std::string name, env;
  double threshold;
  int iterations;
};

int RunCheck(const std::string& which, int seeds, const std::string& out_root, int threads,
             const std::vector<std::string>& sets) {
  std::vector<CheckTask> tasks = {{"cartpole", "CartPole-v1", 475.0, 60},
                                  {"acrobot", "Acrobot-v1", -100.0, 60},
                                  {"pendulum", "InvertedPendulum-v4", 950.0, 100}};
  bool any = false, all_ok = true;
  for (const CheckTask& t : tasks) {
    if (which != "all" && which != t.name) continue;
    any = true;
    Require(envs::BuiltinRegistry().Contains(t.env), Str("task '", t.env, "' is not in this build"));
    int passed = 0;
    for (int s = 0; s < seeds; ++s) {
      algos::PolicySearchConfig c;
      c.env = t.env;
      c.algo = "trpo";
      c.seed = uint64_t(s);
      c.iterations = t.iterations;
      c.timesteps_per_batch = 5000;
      c.num_threads = threads;
      c.stop_early = true;  // stop at the threshold: the check asks when it is reached
      c.stop_reward = t.threshold;
      c.ApplyOverrides(sets);
      std::string error;
      if (!c.Validate(&error)) throw Error("config: " + error);
      const std::string dir = out_root + "/" + algos::RunName(c);
      const algos::PolicySearchResult r = algos::RunPolicySearch(c, nullptr, dir, CommandLine(), false);
      int first = -1;
      double best = -1e300, best_episode = -1e300, steps_at = 0;
      for (const algos::IterationStats& st : r.curve) {
        if (st.ep_reward_mean > best) best = st.ep_reward_mean;
        best_episode = std::max(best_episode, st.ep_reward_max);
        if (first < 0 && st.ep_reward_mean >= t.threshold) {
          first = st.iteration + 1;
          steps_at = st.env_steps;
        }
      }
      const bool ok = first > 0;
      passed += ok;
      std::printf("%s seed %d: %s", t.env.c_str(), s, ok ? "PASS" : "FAIL");
      if (ok) std::printf(" reached %.0f at iteration %d (%.0f env steps)", t.threshold, first, steps_at);
      std::printf(", best %.1f (best episode %.1f), final %.1f, reward at iters 10/20/40: %.1f/%.1f/%.1f, %.1f s\n",
                  best, best_episode,
                  r.curve.back().ep_reward_mean, r.curve[std::min<size_t>(9, r.curve.size() - 1)].ep_reward_mean,
                  r.curve[std::min<size_t>(19, r.curve.size() - 1)].ep_reward_mean,
                  r.curve[std::min<size_t>(39, r.curve.size() - 1)].ep_reward_mean, r.wall_s);
      std::fflush(stdout);
    }
    std::printf("%s: %d/%d seeds reached %.0f within %d iterations of 5000 steps\n", t.env.c_str(), passed, seeds,
                t.threshold, t.iterations);
    all_ok = all_ok && passed == seeds;
  }
  Require(any, Str("--task must be cartpole, acrobot, pendulum or all, got '", which, "'"));
  return all_ok ? 0 : 1;
}

}  // namespace

void AddTrainCommands(CLI::App& app) {
  auto args = std::make_shared<TrainArgs>();
  CLI::App* train = app.add_subcommand("train", "Policy search: TRPO-GAE, THOR or AggreVaTeD (one code path)");
  train->add_option("--config", args->config_file, "JSON config file (keys of PolicySearchConfig)");
  train->add_option("--env", args->env, "task id, e.g. CartPole-v1");
  train->add_option("--algo", args->algo, "trpo | thor | aggrevated");
  train->add_option("--k", args->k, "THOR's truncation k (0: k >= H)")->check(kNonNegative);
  train->add_option("--tail", args->tail, "none | critic");
  train->add_option("--oracle", args->oracle, "oracle file written by `thor oracle`");
  train->add_option("--horizon", args->horizon, "time limit H (default: the task's)")->check(kCount);
  train->add_option("--iters", args->iters, "iterations")->check(kCount);
  train->add_option("--batch", args->batch, "minimum steps per batch")->check(kCount);
  train->add_option("--hidden", args->hidden, "hidden sizes of policy and critic, e.g. 64,64");
  train->add_option("--seed", args->seed, "run seed")->check(kNonNegative);
  train->add_option("--num-envs", args->num_envs, "env copies stepped together")->check(kCount);
  train->add_option("--threads", args->threads, "threads stepping the copies (results do not depend on it)")->check(kCount);
  train->add_option("--out", args->out, "run directory (default runs/<env>__<algo>__k<k>__s<seed>)");
  train->add_option("--set", args->sets, "key=value config override (repeatable)");
  train->add_flag("--quiet", args->quiet, "no progress line");
  train->callback([args] { RunTrain(*args); });

  auto run = std::make_shared<std::string>();
  auto episodes = std::make_shared<int>(10);
  auto deterministic = std::make_shared<bool>(false);
  auto eval_seed = std::make_shared<long long>(0);
  CLI::App* eval = app.add_subcommand("eval", "Evaluate the final policy of a run directory");
  eval->add_option("--run", *run, "run directory")->required();
  eval->add_option("--episodes", *episodes, "episodes to run");
  eval->add_option("--seed", *eval_seed, "evaluation seed");
  eval->add_flag("--deterministic", *deterministic, "act with the mode instead of sampling");
  eval->callback([=] { RunEval(*run, *episodes, *deterministic, *eval_seed); });

  auto task = std::make_shared<std::string>("cartpole");
  auto seeds = std::make_shared<int>(5);
  auto out_root = std::make_shared<std::string>("runs/check");
  auto threads = std::make_shared<int>(1);
  auto sets = std::make_shared<std::vector<std::string>>();
  CLI::App* check = app.add_subcommand(
      "check", "Learning checks over seeds: CartPole-v1 475 / Acrobot-v1 -100 in 60 iterations, "
               "InvertedPendulum-v4 950 in 100 (5000 steps each)");
  check->add_option("--task", *task, "cartpole | acrobot | pendulum | all");
  check->add_option("--seeds", *seeds, "seeds 0..N-1");
  check->add_option("--out", *out_root, "directory for the run directories");
  check->add_option("--threads", *threads, "threads stepping env copies");
  check->add_option("--set", *sets, "key=value config override for every run, e.g. precision=float32 (repeatable)");
  check->callback([=] {
    Require(*seeds >= 1, Str("--seeds must be >= 1, got ", *seeds));
    const int rc = RunCheck(*task, *seeds, *out_root, *threads, *sets);
    if (rc != 0) {
      std::fflush(stdout);
      std::exit(rc);  // some seed missed its threshold
    }
  });
}

}  // namespace thor::cli
