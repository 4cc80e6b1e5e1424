// The oracle pipeline's commands (spec thor.md §5-6, §8), each writing a file the next one reads:
//   thor expert    train an expert with TRPO-GAE (gamma 0.99, lambda 1.0) on a task or its dense twin
//   thor demos     roll out the stochastic expert, save the demonstrations (HDF5, Minari's layout)
//   thor oracle    fit V^e to the demonstrations (TD schedule, td0 or mc), report held-out accuracy
//   thor pipeline  the whole chain for one of the paper's discrete tasks, then THOR for the task's k
//                  values and TRPO-GAE over seeds, with a table of final reward and area under curve
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "thor/algos/checkpoint.h"
#include "thor/algos/oracle_fit.h"
#include "thor/algos/policy_search.h"
#include "thor/core/build_info.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/json_config.h"
#include "thor/core/progress.h"
#include "thor/core/run_dir.h"
#include "thor/envs/registry.h"
#include "thor/exp/demonstrations.h"
#include "thor/exp/expert_rollout.h"

namespace thor::cli {
namespace {

// ------------------------------------------------------------------------------------------------
// expert

struct ExpertOptions {
  std::string env;
  int horizon = 0;
  std::string out;
  int iterations = 100;
  int batch = 5000;
  uint64_t seed = 0;
  std::vector<std::string> set;
};

algos::PolicySearchConfig ExpertConfig(const ExpertOptions& o) {
  algos::PolicySearchConfig c;
  c.env = o.env;
  c.horizon = o.horizon;
  c.algo = "trpo";
  c.discount = 0.99;   // the authors' expert settings (spec §5)
  c.gae_lambda = 1.0;
  c.iterations = o.iterations;
  c.timesteps_per_batch = o.batch;
  c.seed = o.seed;
  c.ApplyOverrides(o.set);
  return c;
}

algos::PolicySearchResult TrainExpert(const ExpertOptions& o) {
  const algos::PolicySearchConfig c = ExpertConfig(o);
  std::printf("expert: TRPO-GAE on %s (H %s), gamma %g, lambda %g, %d iterations of %d steps -> %s\n",
              c.env.c_str(), c.horizon ? std::to_string(c.horizon).c_str() : "default", c.discount,
              c.gae_lambda, c.iterations, c.timesteps_per_batch, o.out.c_str());
  algos::PolicySearchResult r = algos::RunPolicySearch(c, nullptr, o.out, CommandLine(), true);
  if (!r.curve.empty())
    std::printf("expert: final ep_reward_mean %.4g after %zu iterations (%.1f s)%s\n",
                r.curve.back().ep_reward_mean, r.curve.size(), r.wall_s, r.diverged ? " DIVERGED" : "");
  return r;
}

// ------------------------------------------------------------------------------------------------
// demos

struct DemosOptions {
  std::string expert;  // run dir with policy.bin
  int64_t steps = 25000;
  std::string out;
  uint64_t seed = 0;
  std::string env;     // task to record on; default the expert's
  int horizon = 0;     // 0: the task's default (or the expert's, when recording on its own task)
  bool deterministic = false;
};

Json DemosStamp(const DemosOptions& o) {
  return Json{{"expert", o.expert}, {"steps", o.steps},   {"seed", o.seed},
              {"env", o.env},       {"horizon", o.horizon}, {"deterministic", o.deterministic}};
}

void RecordDemos(const DemosOptions& o) {
  const std::string policy_path = o.expert + "/policy.bin";
  const algos::PolicyCheckpoint ckpt = algos::LoadCheckpoint(policy_path);
  std::string expert_env;
  int expert_horizon = 0;
  if (ckpt.meta.contains("env")) ReadKey(ckpt.meta, "env", &expert_env, policy_path);
  if (ckpt.meta.contains("horizon")) ReadKey(ckpt.meta, "horizon", &expert_horizon, policy_path);
  const std::string env_id = o.env.empty() ? expert_env : o.env;
  Require(!env_id.empty(), Str(policy_path, ": the checkpoint names no env; pass --env"));
  envs::EnvOptions env_options;
  env_options.horizon = o.horizon > 0 ? o.horizon : (o.env.empty() ? expert_horizon : 0);
  const std::unique_ptr<envs::Env> env = envs::MakeEnv(env_id, env_options);

  exp::ExpertRolloutConfig rc;
  rc.min_steps = o.steps;
  rc.seed = o.seed;
  rc.deterministic = o.deterministic;
  ProgressLine progress(static_cast<long>(o.steps));
  exp::Demonstrations demos = exp::RollOutExpert(
      *env, ckpt.policy, ckpt.filter, rc,
      [&](int64_t steps) { progress.Update(static_cast<long>(steps), "steps"); });
  progress.Finish();
  Json producer = DemosStamp(o);
  producer["command"] = CommandLine();
  producer["expert_env"] = expert_env;
  demos.info.producer = producer.dump();
  exp::SaveDemonstrations(o.out, demos);

  // undiscounted returns and how the episodes ended
  double sum = 0, sq = 0;
  int terminated = 0;
  for (const exp::Episode& ep : demos.episodes) {
    const double g = ep.rewards.sum();
    sum += g;
    sq += g * g;
    terminated += ep.terminations.back() != 0;
  }
  const double n = double(demos.episodes.size());
  const double mean = sum / n;
  std::printf("demos: %s H=%d: %zu episodes, %lld steps, return %.4g +- %.3g, %d terminated, %d truncated -> %s\n",
              env_id.c_str(), demos.info.horizon, demos.episodes.size(),
              static_cast<long long>(demos.total_steps()), mean,
              std::sqrt(std::max(0.0, sq / n - mean * mean)), terminated,
              static_cast<int>(n) - terminated, o.out.c_str());
}

// ------------------------------------------------------------------------------------------------
// oracle

struct OracleOptions {
  std::string demos;
  std::string out;
  std::string method = "td-schedule";
  double gamma = 0.995;
  uint64_t seed = 0;
  double holdout = 0.2;
  std::vector<std::string> set;
};

algos::OracleFitConfig OracleConfig(const OracleOptions& o) {
  algos::OracleFitConfig c;
  c.method = algos::ParseOracleFitMethod(o.method);
  c.discount = o.gamma;
  c.seed = o.seed;
  c.holdout_fraction = o.holdout;
  Json j = c.ToJson();
  for (const std::string& a : o.set) ApplyOverride(&j, a);
  return algos::OracleFitConfig::FromJson(j, "--set");
}

void PrintAccuracy(const char* name, const algos::OracleAccuracy& a) {
  std::printf("  %-8s %4d episodes %7lld states  RMSE %9.4g  MAE %9.4g  R^2 %7.4f  (MC return %.4g +- %.4g)\n",
              name, a.episodes, static_cast<long long>(a.states), a.rmse, a.mae, a.r2, a.return_mean,
              a.return_std);
}

algos::OracleFitResult FitOracleFile(const OracleOptions& o) {
  const algos::OracleFitConfig config = OracleConfig(o);
  const exp::Demonstrations demos = exp::LoadDemonstrations(o.demos);
  std::printf("oracle: %s on %s (H %d, %zu episodes, %lld steps), gamma %g\n",
              algos::OracleFitMethodName(config.method), demos.info.env_id.c_str(), demos.info.horizon,
              demos.episodes.size(), static_cast<long long>(demos.total_steps()), config.discount);
  const algos::OracleFitResult r = algos::FitOracle(demos, config, [](const algos::OracleStageLog& s) {
    std::printf("  stage %-5s %2d epochs  train MSE %.4g  held-out RMSE %.4g\n", s.name.c_str(), s.epochs,
                s.train_loss, s.holdout_rmse);
    std::fflush(stdout);
  });
  std::printf("accuracy against discounted Monte-Carlo returns:\n");
  PrintAccuracy("train", r.train_accuracy);
  if (r.holdout_accuracy.episodes > 0) {
    PrintAccuracy("held-out", r.holdout_accuracy);
    std::printf("  held-out RMSE by step index:");
    for (size_t b = 0; b < r.holdout_accuracy.bin_rmse.size(); ++b)
      if (r.holdout_accuracy.bin_states[b] > 0)
        std::printf(" [%d,%d) %.3g", r.holdout_accuracy.bin_edges[b], r.holdout_accuracy.bin_edges[b + 1],
                    r.holdout_accuracy.bin_rmse[b]);
    std::printf("\n");
  }
  Json meta{{"demonstrations", o.demos},
            {"fit_config", config.ToJson()},
            {"fit", r.ToJson()},
            {"command", CommandLine()},
            {"commit", GitCommit()}};
  algos::SaveOracle(o.out, r.oracle, demos.info.env_id, config.discount, meta);
  std::printf("oracle: wrote %s\n", o.out.c_str());
  return r;
}

// ------------------------------------------------------------------------------------------------
// pipeline

struct TaskPlan {
  std::string name;
  std::string env;         // the task THOR learns
  int horizon = 0;
  std::string expert_env;  // the dense twin for sparse-reward tasks
  int64_t demo_steps = 0;
  std::vector<int> ks;     // spec §8
  int expert_horizon = 0;  // horizon the expert trains with (0: the task's)
};

TaskPlan FindTask(const std::string& name) {
  if (name == "mountaincar") return {name, "MountainCar-v0", 200, "MountainCar-v0", 25000, {1, 2, 3, 10}};
  if (name == "sr-cartpole") return {name, "SR-CartPole", 200, "CartPole-v1", 25000, {1, 10, 50, 100, 200}};
  if (name == "acrobot500") return {name, "Acrobot-v1", 500, "Acrobot-v1", 10000, {1, 10, 50, 100, 500}};
  // the expert trains on Acrobot-v1's own horizon, where random exploration reaches the goal
  if (name == "acrobot200") return {name, "Acrobot-v1", 200, "Acrobot-v1", 10000, {1, 10, 50, 100, 200}, 500};
  throw Error(Str("unknown task '", name, "' (expected mountaincar, sr-cartpole, acrobot500 or acrobot200)"));
}

// A stamp file records the config an artifact was made with; the artifact is reused only when the
// stamp matches.
bool StampMatches(const std::string& artifact, const std::string& stamp_path, const Json& stamp) {
  if (!FileExists(artifact) || !FileExists(stamp_path)) return false;
  try {
    return ReadJsonFile(stamp_path) == stamp;
  } catch (const Error&) {
    return false;
  }
}

void WriteStamp(const std::string& stamp_path, const Json& stamp) { WriteFileAtomic(stamp_path, stamp.dump(1) + "\n"); }

// ep_reward_mean per iteration from a run's progress.csv.
std::vector<double> ReadCurve(const std::string& csv_path) {
  std::istringstream in(ReadFile(csv_path));
  std::string line;
  Require(static_cast<bool>(std::getline(in, line)), csv_path + ": empty");
  std::vector<std::string> header;
  {
    std::istringstream h(line);
    std::string cell;
    while (std::getline(h, cell, ',')) header.push_back(cell);
  }
  const auto it = std::find(header.begin(), header.end(), "ep_reward_mean");
  Require(it != header.end(), csv_path + ": no ep_reward_mean column");
  const size_t col = static_cast<size_t>(it - header.begin());
  std::vector<double> curve;
  while (std::getline(in, line)) {
    std::istringstream r(line);
    std::string cell;
    for (size_t c = 0; std::getline(r, cell, ','); ++c)
      if (c == col) curve.push_back(std::strtod(cell.c_str(), nullptr));
  }
  return curve;
}

struct PipelineOptions {
  std::string task;
  int seeds = 5;
  std::string root = "runs/pipeline";
  int iterations = 200;
  int batch = 5000;
  int expert_iterations = 100;
  int expert_batch = 5000;
  uint64_t expert_seed = 0;
  std::string method = "td-schedule";
  std::vector<std::string> set;  // applied to every THOR and TRPO-GAE run
};

void RunPipeline(const PipelineOptions& o) {
  const TaskPlan plan = FindTask(o.task);
  Require(o.seeds >= 1, Str("--seeds must be >= 1, got ", o.seeds));
  const std::string dir = o.root + "/" + plan.name;
  MakeDirs(dir);

  // 1. the expert (TRPO-GAE on the dense twin)
  ExpertOptions eo;
  eo.env = plan.expert_env;
  eo.horizon = plan.expert_horizon > 0 ? plan.expert_horizon : plan.horizon;
  eo.out = dir + "/expert";
  eo.iterations = o.expert_iterations;
  eo.batch = o.expert_batch;
  eo.seed = o.expert_seed;
  const Json expert_stamp = ExpertConfig(eo).ToJson();
  if (StampMatches(eo.out + "/policy.bin", dir + "/expert.stamp.json", expert_stamp) &&
      RunDir::IsFinished(eo.out)) {
    std::printf("pipeline: reusing expert %s\n", eo.out.c_str());
  } else {
    TrainExpert(eo);
    WriteStamp(dir + "/expert.stamp.json", expert_stamp);
  }

  // 2. demonstrations on the task itself, with its own rewards
  DemosOptions d;
  d.expert = eo.out;
  d.steps = plan.demo_steps;
  d.out = dir + "/demos.h5";
  d.env = plan.env;
  d.horizon = plan.horizon;
  d.seed = DeriveSeed(o.expert_seed, "pipeline/demos");
  const Json demos_stamp{{"expert", expert_stamp}, {"demos", DemosStamp(d)}};
  if (StampMatches(d.out, dir + "/demos.stamp.json", demos_stamp)) {
    std::printf("pipeline: reusing demonstrations %s\n", d.out.c_str());
  } else {
    RecordDemos(d);
    WriteStamp(dir + "/demos.stamp.json", demos_stamp);
  }

  // 3. the oracle
  algos::PolicySearchConfig base;
  base.env = plan.env;
  base.horizon = plan.horizon;
  base.iterations = o.iterations;
  base.timesteps_per_batch = o.batch;
  base.ApplyOverrides(o.set);
  OracleOptions oo;
  oo.demos = d.out;
  oo.out = dir + "/oracle.json";
  oo.method = o.method;
  oo.gamma = base.discount;  // V^e shapes with the policy search's gamma
  const Json oracle_stamp{{"demos", demos_stamp}, {"fit", OracleConfig(oo).ToJson()}};
  if (StampMatches(oo.out, dir + "/oracle.stamp.json", oracle_stamp)) {
    const algos::OracleFile f = algos::ReadOracleFile(oo.out);
    std::printf("pipeline: reusing oracle %s (held-out RMSE %s, R^2 %s)\n", oo.out.c_str(),
                f.meta["fit"]["holdout_accuracy"]["rmse"].dump().c_str(),
                f.meta["fit"]["holdout_accuracy"]["r2"].dump().c_str());
  } else {
    FitOracleFile(oo);
    WriteStamp(dir + "/oracle.stamp.json", oracle_stamp);
  }
  const std::unique_ptr<algos::CostToGoOracle> oracle = algos::LoadOracle(oo.out);

  // 4. THOR for each k, then TRPO-GAE, over seeds
  struct Row {
    std::string name;
    std::vector<double> final_reward, auc;
  };
  std::vector<Row> rows;
  std::vector<std::pair<std::string, int>> configs;  // (algo, k)
  for (int k : plan.ks) configs.emplace_back("thor", k);
  configs.emplace_back("trpo", plan.horizon);
  for (const auto& [algo, k] : configs) {
    Row row;
    row.name = algo == "trpo" ? std::string("TRPO-GAE") : Str("THOR k=", k >= plan.horizon ? "H" : std::to_string(k));
    for (int s = 0; s < o.seeds; ++s) {
      algos::PolicySearchConfig c = base;
      c.algo = algo;
      c.horizon_k = algo == "trpo" ? 0 : k;
      c.oracle = algo == "trpo" ? "" : oo.out;
      c.seed = static_cast<uint64_t>(s);
      const std::string run = dir + "/" + algos::RunName(c);
      const Json run_stamp{{"config", c.ToJson()}, {"oracle", algo == "trpo" ? Json() : oracle_stamp}};
      std::vector<double> curve;
      if (StampMatches(run + "/progress.csv", run + "/pipeline.stamp.json", run_stamp) &&
          RunDir::IsFinished(run)) {
        curve = ReadCurve(run + "/progress.csv");
      } else {
        std::printf("pipeline: %s seed %d -> %s\n", row.name.c_str(), s, run.c_str());
        std::fflush(stdout);
        const algos::PolicySearchResult r =
            algos::RunPolicySearch(c, algo == "trpo" ? nullptr : oracle.get(), run, CommandLine(), true);
        for (const algos::IterationStats& it : r.curve) curve.push_back(it.ep_reward_mean);
        WriteStamp(run + "/pipeline.stamp.json", run_stamp);
      }
      Require(!curve.empty(), run + ": empty learning curve");
      // final reward: mean of the last 10 iterations; AUC: mean reward over all iterations
      const size_t from = curve.size() > 10 ? curve.size() - 10 : 0;
      double last = 0, area = 0;
      for (size_t i = from; i < curve.size(); ++i) last += curve[i] / double(curve.size() - from);
      for (double x : curve) area += x / double(curve.size());
      row.final_reward.push_back(last);
      row.auc.push_back(area);
    }
    rows.push_back(row);
  }

  const auto mean_std = [](const std::vector<double>& x) {
    double m = 0, v = 0;
    for (double a : x) m += a / double(x.size());
    for (double a : x) v += (a - m) * (a - m) / double(x.size());
    return std::pair<double, double>(m, std::sqrt(v));
  };
  std::printf("\n%s (%s, H = %d), %d seeds, %d iterations of >= %d steps\n", plan.name.c_str(),
              plan.env.c_str(), plan.horizon, o.seeds, o.iterations, o.batch);
  std::printf("final reward = mean ep_reward_mean of the last 10 iterations; AUC = mean over all iterations\n");
  if (plan.env.rfind("SR-", 0) == 0)
    std::printf("%s: this project's sparse-reward definition (spec thor.md §7), the paper's is unpublished\n",
                plan.env.c_str());
  std::printf("%-12s %22s %22s\n", "config", "final reward (mean+-std)", "AUC (mean+-std)");
  for (const Row& r : rows) {
    const auto [fm, fs] = mean_std(r.final_reward);
    const auto [am, as] = mean_std(r.auc);
    std::printf("%-12s %12.4g +- %-8.3g %12.4g +- %-8.3g\n", r.name.c_str(), fm, fs, am, as);
  }
}

}  // namespace

void AddOracleCommands(CLI::App& app) {
  // thor expert
  auto expert = std::make_shared<ExpertOptions>();
  CLI::App* e = app.add_subcommand("expert", "Train an expert with TRPO-GAE (gamma 0.99, lambda 1.0; spec §5)");
  e->add_option("--env", expert->env, "Task id (for a sparse task, its dense twin)")->required();
  e->add_option("--horizon", expert->horizon, "Time limit H (0: the task's default)");
  e->add_option("--out", expert->out, "Run directory to write (policy.bin, progress.csv, ...)")->required();
  e->add_option("--iterations", expert->iterations, "TRPO iterations")->capture_default_str();
  e->add_option("--batch", expert->batch, "Minimum steps per batch")->capture_default_str();
  e->add_option("--seed", expert->seed, "Run seed")->capture_default_str();
  e->add_option("--set", expert->set, "Policy-search config override key=value (repeatable)");
  e->callback([expert] { TrainExpert(*expert); });

  // thor demos
  auto demos = std::make_shared<DemosOptions>();
  CLI::App* d = app.add_subcommand("demos", "Roll out the stochastic expert and save demonstrations (HDF5)");
  d->add_option("--expert", demos->expert, "Expert run directory (holding policy.bin)")->required();
  d->add_option("--steps", demos->steps, "At least this many steps, in whole episodes")->capture_default_str();
  d->add_option("--out", demos->out, "Demonstrations file to write (.h5)")->required();
  d->add_option("--seed", demos->seed, "Seed of the reset and action streams")->capture_default_str();
  d->add_option("--env", demos->env, "Task to record on (default: the expert's), e.g. SR-CartPole");
  d->add_option("--horizon", demos->horizon, "Time limit H (0: default)");
  d->add_flag("--deterministic", demos->deterministic, "Act with the policy's mode (not the paper's setting)");
  d->callback([demos] {
    Require(demos->steps >= 1, Str("--steps must be >= 1, got ", demos->steps));
    RecordDemos(*demos);
  });

  // thor oracle
  auto oracle = std::make_shared<OracleOptions>();
  CLI::App* o = app.add_subcommand("oracle", "Fit the oracle V^e to demonstrations by TD learning (spec §6)");
  o->add_option("--demos", oracle->demos, "Demonstrations file (.h5)")->required();
  o->add_option("--out", oracle->out, "Oracle file to write (.json)")->required();
  o->add_option("--method", oracle->method, "td-schedule | td0 | mc")->capture_default_str();
  o->add_option("--gamma", oracle->gamma, "Discount of V^e (use the policy search's)")->capture_default_str();
  o->add_option("--seed", oracle->seed, "Seed of the split, init and minibatches")->capture_default_str();
  o->add_option("--holdout", oracle->holdout, "Share of episodes held out for the report")->capture_default_str();
  o->add_option("--set", oracle->set, "Fit config override key=value (repeatable), e.g. hidden=32");
  o->callback([oracle] { FitOracleFile(*oracle); });

  // thor pipeline
  auto pipe = std::make_shared<PipelineOptions>();
  CLI::App* p = app.add_subcommand("pipeline", "Expert -> demonstrations -> oracle -> THOR (k of spec §8) and TRPO-GAE");
  p->add_option("--task", pipe->task, "mountaincar | sr-cartpole | acrobot500 | acrobot200")->required();
  p->add_option("--seeds", pipe->seeds, "Seeds per configuration")->capture_default_str();
  p->add_option("--root", pipe->root, "Directory for every artifact")->capture_default_str();
  p->add_option("--iterations", pipe->iterations, "Policy-search iterations")->capture_default_str();
  p->add_option("--batch", pipe->batch, "Minimum steps per batch")->capture_default_str();
  p->add_option("--expert-iterations", pipe->expert_iterations, "Expert TRPO iterations")->capture_default_str();
  p->add_option("--expert-batch", pipe->expert_batch, "Expert steps per batch")->capture_default_str();
  p->add_option("--expert-seed", pipe->expert_seed, "Seed of the expert and its demonstrations")->capture_default_str();
  p->add_option("--method", pipe->method, "Oracle fit: td-schedule | td0 | mc")->capture_default_str();
  p->add_option("--set", pipe->set, "Override for every THOR/TRPO-GAE run, key=value (repeatable)");
  p->callback([pipe] { RunPipeline(*pipe); });
}

}  // namespace thor::cli
