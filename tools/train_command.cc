// `thor train`, `thor eval` and `thor check`: policy search (TRPO-GAE, THOR, AggreVaTeD) from the
// command line, evaluation of a trained policy, and the learning checks of the TRPO issue. The flags
// of `thor train` are shorthands for config keys: they are written over the config file's keys and
// the result is read once, by the same code that reads a sweep's run configs.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "commands.h"
#include "thor/algos/evaluate.h"
#include "thor/algos/policy_search.h"
#include "thor/algos/run_callback.h"
#include "thor/core/comm.h"
#include "thor/core/format.h"
#include "thor/core/error.h"
#include "thor/core/json_config.h"
#include "thor/core/progress.h"
#include "thor/core/rng.h"
#include "thor/exp/learning_check.h"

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
  std::string config_file, env, algo, tail, oracle, out, hidden, init_policy;
  int iters = 0, batch = 0, k = 0, num_envs = 0, threads = 0, horizon = 0, eval_every = 0, eval_episodes = 10;
  long long seed = -1;
  std::vector<std::string> sets;
  bool quiet = false;
  bool profile = false;
  bool overwrite = false;
};

// The run: the config file's keys, the flags given over them, then the --set assignments, read once;
// and the oracle's file, the --oracle flag over the config file's "oracle".
struct TrainRun {
  algos::PolicySearchConfig config;  // resolved
  algos::RunSchedule schedule;
  std::string oracle_file;           // "" for none
};

TrainRun BuildRun(const TrainArgs& a) {
  algos::RunConfigFile file;
  if (!a.config_file.empty()) file = algos::ReadRunConfigFile(a.config_file);
  if (!a.oracle.empty()) file.oracle_file = a.oracle;
  // an oracle object is not on disk: its run repeats only with its file given
  Require(file.oracle_object.empty() || !a.oracle.empty(),
          Str(a.config_file, ": the run was shaped by the oracle object '", file.oracle_object,
              "', which no file holds; pass its file with --oracle"));
  // the file's settings as it holds them, the learner's and the schedule's, for the flags to go over
  Json j = algos::RunSettingsJson(file.config, file.schedule);
  if (!a.env.empty()) j["env"] = a.env;
  if (!a.algo.empty()) j["algo"] = a.algo;
  if (!a.tail.empty()) j["tail"] = a.tail;
  if (a.horizon > 0) j["horizon"] = a.horizon;
  if (a.iters > 0) j["iterations"] = a.iters;
  if (a.batch > 0) j["timesteps_per_batch"] = a.batch;
  if (a.k > 0) j["horizon_k"] = a.k;
  if (a.num_envs > 0) j["num_envs"] = a.num_envs;
  if (a.threads > 0) j["num_threads"] = a.threads;
  if (a.seed >= 0) j["seed"] = uint64_t(a.seed);
  if (!a.hidden.empty()) j["policy_hidden"] = j["critic_hidden"] = ParseHidden(a.hidden);
  for (const std::string& s : a.sets) ApplyOverride(&j, s);
  const algos::RunSettings settings = algos::RunSettingsFromJson(std::move(j), "thor train");
  const algos::PolicySearchConfig& c = settings.config;
  if (c.algo == algos::Algo::kThor && c.horizon_k == 0 && file.oracle_file.empty())
    std::fprintf(stderr, "note: algo thor without --k and --oracle is TRPO-GAE\n");
  return {algos::ResolveBuiltin(c), settings.schedule, file.oracle_file};
}

void RunTrain(const TrainArgs& a) {
  // under mpirun or srun the run is split over the ranks; rank 0 writes and prints
  Comm& comm = WorldComm();
  const bool lead = comm.rank() == 0;
  const TrainRun run = BuildRun(a);
  const algos::PolicySearchConfig& c = run.config;
  // read and verified once; the search checks it against the run's task, discount and H
  const algos::RunOracle oracle = run.oracle_file.empty() ? algos::RunOracle() : algos::RunOracle::File(run.oracle_file);
  algos::RunOptions options;
  options.out_dir = a.out.empty() ? "runs/" + algos::RunName(c) : a.out;
  options.command_line = CommandLine();
  options.comm = &comm;
  options.overwrite = a.overwrite;
  options.init_policy = a.init_policy;
  options.schedule = run.schedule;
  if (a.eval_every > 0)
    options.callbacks.push_back(std::make_shared<algos::EvalCallback>(algos::BuiltinEnvFactory(c), a.eval_every,
                                                                      a.eval_episodes, /*deterministic=*/true,
                                                                      DeriveSeed(c.seed, "eval_callback")));
  ProgressLine progress(c.iterations, lead && !a.quiet && !a.profile && isatty(2));
  options.on_iteration = [&](const algos::IterationStats& s) {
    progress.Update(s.iteration + 1, Str("reward ", FormatFixed(s.ep_reward_mean, 1), "  ",
                                         long(s.env_steps / std::max(s.wall_s, 1e-9)), " steps/s"));
    if (a.profile && lead)
      std::fprintf(stderr,
                   "profile: iteration %d, %d rank(s), %lld steps: rollout %.4f s (env stepping %.4f s), advantages "
                   "%.4f s, critic %.4f s, policy %.4f s, of which per-copy work over the threads %.4f s, exchanges and "
                   "reductions %.4f s (%lld reductions, %lld doubles sent)\n",
                   s.iteration, comm.size(), static_cast<long long>(s.steps), s.rollout_s, s.env_s, s.advantage_s,
                   s.critic_s, s.policy_s, s.per_copy_s, s.comm_s, static_cast<long long>(s.reductions),
                   static_cast<long long>(s.doubles_sent));
  };
  options.on_resume = [&](int iteration) {
    if (lead)
      std::fprintf(stderr, "resuming the unfinished run in %s at iteration %d (from its state.json)\n",
                   options.out_dir.c_str(), iteration);
  };
  const algos::RunResult r = algos::RunPolicySearch(c, oracle, options);
  progress.Finish();
  if (!lead) return;
  if (!r.removed_temporaries.empty()) {
    const std::string names = Join(r.removed_temporaries);
    std::fprintf(stderr, "removed %zu temporary file(s) of a write killed midway from %s: %s\n",
                 r.removed_temporaries.size(), options.out_dir.c_str(), names.c_str());
  }
  const double final_reward = r.curve.empty() ? std::nan("") : r.curve.back().ep_reward_mean;
  if (r.already_finished) {
    std::printf("%s holds a finished run of this config (%zu iterations, final ep_reward_mean %.4g%s); left as it "
                "is (--overwrite to run it again)\n",
                options.out_dir.c_str(), r.curve.size(), final_reward, r.diverged ? ", diverged" : "");
    return;
  }
  std::printf("%s: %zu iterations, %.0f env steps, final ep_reward_mean %.4g, %.1f s%s\n", options.out_dir.c_str(),
              r.curve.size(), r.curve.empty() ? 0.0 : r.curve.back().env_steps, final_reward, r.wall_s,
              r.diverged ? " (diverged)" : "");
}

void PrintCheckSeed(const exp::CheckTask& t, const exp::CheckSeedResult& r) {
  auto at = [&](size_t i) { return r.rewards[std::min(i, r.rewards.size() - 1)]; };
  std::printf("%s seed %d: %s", t.env.c_str(), r.seed, r.passed ? "PASS" : "FAIL");
  if (r.passed)
    std::printf(" reached %.0f at iteration %d (%.0f env steps)", t.threshold, r.first_iteration, r.env_steps_at);
  std::printf(", best %.1f (best episode %.1f), final %.1f, reward at iters 10/20/40: %.1f/%.1f/%.1f, %.1f s\n",
              r.best, r.best_episode, r.final_reward, at(9), at(19), at(39), r.wall_s);
  std::fflush(stdout);
}

int RunCheck(const std::string& which, const exp::CheckOptions& options) {
  bool any = false, all_ok = true;
  for (const exp::CheckTask& t : exp::LearningCheckTasks()) {
    if (which != "all" && which != t.name) continue;
    any = true;
    const exp::CheckTaskResult r = exp::RunLearningCheck(t, options);
    std::string failed;
    for (int s : r.failed_seeds) failed += Str(failed.empty() ? "" : ", ", s);
    std::printf("%s: %d/%zu seeds reached %.0f within %d iterations of 5000 steps (%.0f%%; needs %d): %s%s\n",
                t.env.c_str(), r.passed, r.seeds.size(), t.threshold, t.iterations,
                100.0 * r.passed / double(r.seeds.size()), r.required, r.ok ? "PASS" : "FAIL",
                failed.empty() ? "" : Str(" (failed seeds: ", failed, ")").c_str());
    all_ok = all_ok && r.ok;
  }
  Require(any, Str("--task must be cartpole, acrobot, pendulum or all, got '", which, "'"));
  return all_ok ? 0 : 1;
}

}  // namespace

void AddTrainCommands(CLI::App& app) {
  auto args = std::make_shared<TrainArgs>();
  CLI::App* train = app.add_subcommand("train", "Policy search: TRPO-GAE, THOR or AggreVaTeD (one code path)");
  train->add_option("--config", args->config_file,
                    "JSON config file: a config's keys, or the config.json of a run directory");
  train->add_option("--env", args->env, "task id, e.g. CartPole-v1");
  train->add_option("--algo", args->algo, "trpo | thor | aggrevated");
  train->add_option("--k", args->k, "THOR's truncation k >= 1 (k >= H: no truncation; default H)")->check(kCount);
  train->add_option("--tail", args->tail, "none | critic");
  train->add_option("--oracle", args->oracle, "oracle file written by `thor oracle`");
  train->add_option("--horizon", args->horizon, "time limit H (default: the task's)")->check(kCount);
  train->add_option("--iters", args->iters, "iterations")->check(kCount);
  train->add_option("--batch", args->batch, "minimum steps per batch")->check(kCount);
  train->add_option("--hidden", args->hidden, "hidden sizes of policy and critic, e.g. 64,64");
  train->add_option("--seed", args->seed, "run seed")->check(kNonNegative);
  train->add_option("--num-envs", args->num_envs, "env copies stepped together")->check(kCount);
  train->add_option("--threads", args->threads, "threads running the copies' work (results do not depend on it)")->check(kCount);
  train->add_option("--out", args->out, "run directory (default runs/<env>__<algo>__k<k>__s<seed>)");
  train->add_option("--set", args->sets, "key=value config override (repeatable)");
  train->add_option("--init-policy", args->init_policy,
                    "start from this policy.bin's policy and observation filter (a run's or an expert's; read by rank 0)");
  train->add_option("--eval-every", args->eval_every,
                    "every N iterations (and after the last) the deterministic policy's return on fresh episodes, in "
                    "eval.csv")
      ->check(kCount);
  train->add_option("--eval-episodes", args->eval_episodes, "episodes of each --eval-every evaluation")->check(kCount);
  train->add_flag("--quiet", args->quiet, "no progress line");
  train->add_flag("--overwrite", args->overwrite,
                  "replace the run the --out directory holds, finished or not (without it a finished run is kept)");
  train->add_flag("--profile", args->profile, "seconds per phase of every iteration on stderr (rank 0's)");
  train->callback([args] { RunTrain(*args); });

  auto run = std::make_shared<std::string>();
  auto episodes = std::make_shared<int>(10);
  auto deterministic = std::make_shared<bool>(false);
  auto eval_seed = std::make_shared<long long>(0);
  CLI::App* eval = app.add_subcommand("eval", "Evaluate the final policy of a run directory");
  eval->add_option("--run", *run, "run directory")->required();
  eval->add_option("--episodes", *episodes, "episodes to run")->check(kCount);
  eval->add_option("--seed", *eval_seed, "evaluation seed")->check(kNonNegative);
  eval->add_flag("--deterministic", *deterministic, "act with the mode instead of sampling");
  eval->callback([=] {
    const algos::EvalResult r = algos::EvaluateRun(*run, *episodes, *deterministic, uint64_t(*eval_seed));
    std::printf("%s: %d episodes (%s), ep_reward_mean %.6g, ep_reward_std %.6g\n", r.env.c_str(), *episodes,
                *deterministic ? "deterministic" : "stochastic", r.mean, r.std);
  });

  auto task = std::make_shared<std::string>("cartpole");
  auto check_options = std::make_shared<exp::CheckOptions>();
  auto check_sets = std::make_shared<std::vector<std::string>>();
  CLI::App* check = app.add_subcommand(
      "check", "Learning checks over seeds: CartPole-v1 475 / Acrobot-v1 -100 in 60 iterations, "
               "InvertedPendulum-v4 950 in 100 (5000 steps each); Acrobot passes at >= 80% of the seeds");
  check->add_option("--task", *task, "cartpole | acrobot | pendulum | all");
  check->add_option("--seeds", check_options->seeds, "seeds 0..N-1")->check(kCount);
  check->add_option("--out", check_options->out_root, "directory for the run directories");
  check->add_option("--threads", check_options->threads, "threads stepping env copies")->check(kCount);
  check->add_option("--set", *check_sets,
                    "key=value config override for every run, e.g. precision=float32 (repeatable)");
  check->add_flag("--overwrite", check_options->overwrite, "run again over finished runs in --out");
  check->callback([=] {
    // the user's text, typed once here
    check_options->overrides = ConfigOverrides<algos::PolicySearchConfig>::FromAssignments(*check_sets, "--set");
    check_options->on_seed = PrintCheckSeed;
    const int rc = RunCheck(*task, *check_options);
    if (rc != 0) {
      std::fflush(stdout);
      std::exit(rc);  // some task missed its pass rate
    }
  });
}

}  // namespace thor::cli
