#include "thor/exp/oracle_pipeline.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

#include "thor/algos/checkpoint.h"
#include "thor/algos/oracle_file.h"
#include "thor/algos/run_callback.h"
#include "thor/core/build_info.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/format.h"
#include "thor/core/logger.h"
#include "thor/core/run_dir.h"
#include "thor/envs/registry.h"
#include "thor/envs/return_range.h"
#include "thor/data/demonstrations.h"
#include "thor/exp/expert_rollout.h"
#include "thor/exp/sweep_oracle_check.h"

namespace thor::exp {

// ------------------------------------------------------------------------------------------------
// expert


algos::PolicySearchConfig ExpertConfig(const ExpertOptions& o) {
  algos::PolicySearchConfig c;
  c.env = o.env;
  c.horizon = o.horizon;
  c.algo = algos::Algo::kTrpo;
  c.discount = o.discount;
  c.gae_lambda = o.gae_lambda;
  // stated, so that an expert (and the oracle fitted from it) stays what it is whatever the learners'
  // default precision becomes
  c.precision = nn::Precision::kFloat64;
  c.iterations = o.iterations;
  c.timesteps_per_batch = o.batch;
  c.seed = o.seed;
  o.overrides.ApplyTo(&c, "expert");
  return c;
}

int ExpertMinIterations(const PlateauRule& rule) { return 4 * rule.window; }

namespace {

std::vector<double> Rewards(const std::vector<algos::IterationStats>& curve) {
  std::vector<double> rewards;
  for (const algos::IterationStats& s : curve) rewards.push_back(s.ep_reward_mean);
  return rewards;
}

// Ends an expert's run once its curve (a resumed run's earlier iterations included) has plateaued.
class StopAtPlateauCallback : public algos::RunCallback {
 public:
  explicit StopAtPlateauCallback(PlateauRule rule) : rule_(std::move(rule)) {}
  algos::RunControl AfterIteration(const algos::RunProgress& run) override {
    const bool plateaued =
        int(run.curve.size()) >= ExpertMinIterations(rule_) && CheckPlateau(Rewards(run.curve), rule_).plateaued;
    return plateaued ? algos::RunControl::kStop : algos::RunControl::kContinue;
  }

 private:
  PlateauRule rule_;
};

}  // namespace

PlateauRule ExpertPlateauRule(const ExpertOptions& o) {
  PlateauRule rule = o.plateau;
  const algos::PolicySearchConfig c = algos::ResolveBuiltin(ExpertConfig(o));
  const envs::ReturnRange range = envs::TaskReturnRange(envs::FindSpec(c.env), c.horizon, /*discount=*/1.0);
  if (std::isfinite(range.hi[0])) rule.ceiling = range.hi[0];
  return rule;
}

algos::RunResult TrainExpert(const ExpertOptions& o, const std::string& command_line, const MessageSink& say) {
  const algos::PolicySearchConfig c = ExpertConfig(o);
  PlateauRule rule;
  if (o.until_plateau) {
    rule = ExpertPlateauRule(o);
    std::string error;
    if (!rule.Validate(&error)) throw Error("expert: " + error);
  }
  Say(say, Printf("expert: TRPO-GAE on %s (H %s), gamma %g, lambda %g, %d iterations of %d steps -> %s",
              c.env.c_str(), c.horizon ? std::to_string(c.horizon).c_str() : "default", c.discount,
              c.gae_lambda, c.iterations, c.timesteps_per_batch, o.out.c_str()));
  algos::RunOptions run;
  run.out_dir = o.out;
  run.command_line = command_line;
  run.overwrite = o.overwrite;
  if (o.until_plateau) run.callbacks.push_back(std::make_shared<StopAtPlateauCallback>(rule));
  algos::RunResult r = algos::RunPolicySearch(c, /*oracle=*/{}, run);
  if (!r.curve.empty())
    Say(say, Printf("expert: final ep_reward_mean %.4g after %zu iterations (%.1f s)%s",
                r.curve.back().ep_reward_mean, r.curve.size(), r.wall_s, r.diverged ? " DIVERGED" : ""));
  if (o.until_plateau && !r.curve.empty()) {
    const PlateauCheck p = CheckPlateau(Rewards(r.curve), rule);
    Say(say, Str("expert: ", p.plateaued ? "plateaued" : "NOT plateaued at its cap of iterations", " (", p.why, ")"));
  }
  return r;
}

// ------------------------------------------------------------------------------------------------
// demos


Json DemosStamp(const DemosOptions& o) {
  Json stamp{{"expert", o.expert}, {"steps", o.steps},   {"seed", o.seed},
             {"env", o.env},       {"horizon", o.horizon}, {"deterministic", o.deterministic}};
  // absent when off, so that the demonstrations of every recipe without it keep their stamps
  if (o.coverage.enabled()) stamp["coverage"] = o.coverage.ToJson();
  return stamp;
}

void RecordDemos(const DemosOptions& o, const std::string& command_line, const MessageSink& say) {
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
  // with coverage, its share of the steps comes after the expert's own episodes, which are then the
  // first episodes of the same recipe without it
  const int64_t coverage_steps =
      o.coverage.enabled() ? std::min<int64_t>(o.steps - 1, std::llround(o.coverage.fraction * double(o.steps))) : 0;
  rc.min_steps = o.steps - coverage_steps;
  data::Demonstrations demos = exp::RollOutExpert(*env, ckpt.policy, ckpt.filter, rc);
  if (coverage_steps > 0) {
    CoverageSummary cs;
    std::vector<data::Episode> more = RollOutCoverage(*env, ckpt.policy, ckpt.filter, o.coverage, coverage_steps,
                                                      o.seed, int64_t(demos.episodes.size()), &cs);
    for (data::Episode& ep : more) demos.episodes.push_back(std::move(ep));
    Say(say, Printf("demos: coverage: %d episodes, %lld steps of the expert from states of the perturbed expert "
                    "(action noise up to %g half-ranges, epsilon up to %g; %lld source steps), starting at t = %.1f "
                    "on average, %d terminated, %d cut at %d steps",
                    cs.episodes, static_cast<long long>(cs.steps), o.coverage.action_noise, o.coverage.epsilon,
                    static_cast<long long>(cs.source_steps), cs.start_t_mean, cs.terminated, cs.cut,
                    o.coverage.max_steps));
  }
  Json producer = DemosStamp(o);
  producer["command"] = command_line;
  producer["expert_env"] = expert_env;
  demos.info.producer = producer.dump();
  std::string written = o.out;
  if (o.minari_dataset_id.empty()) {
    data::SaveDemonstrations(o.out, demos);
  } else {
    data::SaveMinariDataset(o.out, demos, MinariSpecForEnv(*env, o.minari_dataset_id));
    written = data::MinariDataPath(o.out, o.minari_dataset_id);
  }

  // undiscounted returns and how the episodes ended
  double sum = 0, sq = 0;
  int terminated = 0, cut = 0;
  for (const data::Episode& ep : demos.episodes) {
    const double g = ep.rewards.sum();
    sum += g;
    sq += g * g;
    terminated += ep.terminations.back() != 0;
    cut += !ep.Finished(demos.info.horizon);  // coverage episodes cut at max_steps
  }
  const double n = double(demos.episodes.size());
  const double mean = sum / n;
  Say(say, Printf("demos: %s H=%d: %zu episodes, %lld steps, return %.4g +- %.3g, %d terminated, %d truncated%s -> %s",
              env_id.c_str(), demos.info.horizon, demos.episodes.size(),
              static_cast<long long>(demos.total_steps()), mean,
              std::sqrt(std::max(0.0, sq / n - mean * mean)), terminated,
              static_cast<int>(n) - terminated - cut, cut > 0 ? Str(", ", cut, " cut").c_str() : "",
              written.c_str()));
}

data::MinariDatasetSpec MinariSpecForEnv(const envs::Env& env, const std::string& dataset_id) {
  data::MinariDatasetSpec spec;
  spec.dataset_id = dataset_id;
  spec.observation_space.dtype = env.spec().float32_observations ? "float32" : "float64";
  spec.observation_space.low = env.observation_space().low;
  spec.observation_space.high = env.observation_space().high;
  if (!env.action_space().is_discrete()) {
    spec.action_space.dtype = "float32";
    spec.action_space.low = env.action_space().low;
    spec.action_space.high = env.action_space().high;
  }
  spec.reward_threshold = env.spec().reward_threshold;
  spec.algorithm_name = "THOR-cpp expert (TRPO-GAE)";
  return spec;
}

// ------------------------------------------------------------------------------------------------
// oracle


algos::OracleFitConfig OracleConfig(const OracleOptions& o, const std::string& env_id) {
  algos::OracleFitConfig c;
  c.time_input = o.time_input.value_or(algos::DefaultTimeInput(env_id));
  c.method = o.method;
  c.discount = o.gamma;
  c.seed = o.seed;
  c.holdout_fraction = o.holdout;
  o.overrides.ApplyTo(&c, "oracle fit");
  return c;
}

namespace {

void SayAccuracy(const MessageSink& say, const char* name, const algos::OracleAccuracy& a) {
  Say(say, Printf("  %-8s %4d episodes %7lld states  RMSE %9.4g  MAE %9.4g  R^2 %7.4f  (MC return %.4g +- %.4g)%s",
              name, a.episodes, static_cast<long long>(a.states), a.rmse, a.mae, a.r2, a.return_mean,
              a.return_std,
              a.cut_episodes > 0 ? Str("; ", a.cut_episodes, " episodes cut before their end left out").c_str()
                                 : ""));
}

}  // namespace

algos::OracleFitResult FitOracleFile(const OracleOptions& o, const std::string& command_line, const MessageSink& say) {
  const data::Demonstrations demos = data::ReadDemonstrations(o.demos);
  const algos::OracleFitConfig config = OracleConfig(o, demos.info.env_id);
  Say(say, Printf("oracle: %s on %s (H %d, %zu episodes, %lld steps), gamma %g, %s", EnumName(config.method),
                  demos.info.env_id.c_str(), demos.info.horizon, demos.episodes.size(),
                  static_cast<long long>(demos.total_steps()), config.discount,
                  config.time_input ? "time-input V^e(s, t)" : "stationary V^e(s)"));
  const algos::OracleFitResult r = algos::FitOracle(demos, config, [&say](const algos::OracleStageLog& s) {
    Say(say, Printf("  stage %-5s %2d epochs  train MSE %.4g  held-out RMSE %.4g", s.name.c_str(), s.epochs,
                s.train_loss, s.holdout_rmse));
      });
  Say(say, "accuracy against discounted Monte-Carlo returns:");
  SayAccuracy(say, "train", r.train_accuracy);
  if (r.holdout_accuracy.episodes > 0) {
    SayAccuracy(say, "held-out", r.holdout_accuracy);
    std::string bins = "  held-out RMSE by step index:";
    for (size_t b = 0; b < r.holdout_accuracy.bin_rmse.size(); ++b)
      if (r.holdout_accuracy.bin_states[b] > 0)
        bins += Printf(" [%d,%d) %.3g", r.holdout_accuracy.bin_edges[b], r.holdout_accuracy.bin_edges[b + 1],
                       r.holdout_accuracy.bin_rmse[b]);
    Say(say, bins);
  }
  Json meta{{"demonstrations", o.demos},
            {"fit_config", config.ToJson()},
            {"fit", r.ToJson()},
            {"command", command_line},
            {"commit", GitCommit()}};
  algos::SaveOracle(o.out, r.oracle, demos.info.env_id, config.discount, meta);
  Say(say, Printf("oracle: wrote %s", o.out.c_str()));
  return r;
}

// ------------------------------------------------------------------------------------------------
// the whole chain

bool StampMatches(const std::string& stamp_path, const Json& stamp, const StampReader& today) {
  if (!FileExists(stamp_path)) return false;
  try {
    const Json recorded = ReadJsonFile(stamp_path);
    return recorded == stamp || (today && today(recorded, stamp_path) == stamp);
  } catch (const std::exception&) {  // unreadable, or a form today's configs refuse: not this recipe's
    return false;
  }
}

void WriteStamp(const std::string& stamp_path, const Json& stamp) {
  WriteFileAtomic(stamp_path, stamp.dump(1) + "\n");
}

namespace {

// A stamp recorded by an older binary, read with today's defaults for the config keys it predates (as
// a sweep reads its runs' configs), so that a key added since, at its default, does not make a
// committed figure's expert and oracle stale: without it, adding oracle_clip made `thor reproduce fig2a`
// train Figure 2a's expert and oracle again on a fresh clone. The stamp file itself is left as recorded.
Json ExpertStampToday(const Json& recorded, const std::string& where) {
  const algos::RunConfigFile run = algos::RunConfigFromJson(recorded, where);
  return algos::RunConfigJson(run.config, run.oracle_file);
}
Json DemosStampToday(const Json& recorded, const std::string& where) {
  return Json{{"expert", ExpertStampToday(recorded.at("expert"), where)}, {"demos", recorded.at("demos")}};
}
Json OracleStampToday(const Json& recorded, const std::string& where) {
  return Json{{"demos", DemosStampToday(recorded.at("demos"), where)},
              {"fit", algos::OracleFitConfig::FromJson(recorded.at("fit"), where).ToJson()}};
}

// Runs `make` unless the artifact is there and was made with exactly `stamp`; then records the stamp.
void MakeUnlessStamped(const MessageSink& say, bool artifact_exists, const std::string& stamp_path, const Json& stamp,
                       const StampReader& today, const std::string& what, const std::function<void()>& make) {
  if (artifact_exists && StampMatches(stamp_path, stamp, today)) {
    Say(say, Printf("oracle pipeline: reusing %s", what.c_str()));
    return;
  }
  make();
  WriteStamp(stamp_path, stamp);
}

// An expert whose mean episode reward never moved learned nothing (Figure 1a's first decision sweeps
// had one: -200 on all 100 iterations of MountainCar), and the oracle fitted to its demonstrations is
// a function of t alone: every figure made with it would be void. Returns why, or "" for an expert that
// learned (or one from elsewhere, without its record).
std::string WhyExpertUnlearned(const std::string& expert_dir) {
  const std::string progress = expert_dir + "/progress.csv";
  if (!FileExists(progress)) return "";
  const CsvTable table = ReadCsvTable(progress);
  // the namespaced key, or the plain one of runs written before it
  const std::vector<double>* rewards = table.Find("rollout/ep_reward_mean");
  if (rewards == nullptr) rewards = table.Find("ep_reward_mean");
  if (rewards == nullptr) throw Error(Str(progress, ": no 'rollout/ep_reward_mean' (or 'ep_reward_mean') column"));
  if (rewards->size() < 2) return "";
  for (double r : *rewards)
    if (r != rewards->front()) return "";
  return Str("its ep_reward_mean is ", FormatShort(rewards->front(), 6), " on all ", rewards->size(),
             " iterations (", progress, ")");
}

// The experts a recipe tries, in order: its seed, then the next ones, up to expert_attempts of them.
struct ExpertAttempt {
  ExpertOptions expert;
  DemosOptions demos;
  OracleOptions oracle;  // the THOR runs' oracle
  Json expert_stamp, demos_stamp, oracle_stamp;
  // every oracle the recipe fits from the demonstrations: the runs' alone, or one per oracle.discounts
  struct Fit {
    OracleOptions options;
    Json stamp;
    std::string stamp_path;
  };
  std::vector<Fit> fits;
};

ExpertAttempt PlanAttempt(const ExperimentConfig& config, const std::string& dir, int attempt) {
  const OracleRecipe& recipe = config.oracle;
  const int horizon = config.EffectiveHorizon();
  ExpertAttempt a;
  // 1. the expert: TRPO-GAE on the dense twin of a sparse task, else on the task itself
  ExpertOptions& eo = a.expert;
  const std::string twin = envs::FindSpec(config.env).dense_twin;
  eo.env = !recipe.expert_env.empty() ? recipe.expert_env : (!twin.empty() ? twin : config.env);
  eo.horizon = recipe.expert_horizon > 0 ? recipe.expert_horizon : horizon;
  eo.out = dir + "/expert";
  eo.iterations = recipe.expert_iterations;
  eo.batch = recipe.expert_batch;
  eo.seed = recipe.expert_seed + uint64_t(attempt);
  eo.discount = recipe.expert_discount;
  eo.gae_lambda = recipe.expert_lambda;
  // the expert's stamp decides when it is trained again (MakeUnlessStamped): a finished expert of
  // another recipe in its directory is replaced, as the stamp says
  eo.overwrite = true;
  eo.until_plateau = recipe.expert_until_plateau;
  eo.plateau.window = recipe.expert_plateau_window;
  // the expert's run in its file's form (its "oracle" key empty), the form every stamp has had
  a.expert_stamp = algos::RunConfigJson(ExpertConfig(eo), /*oracle_file=*/"");
  // an expert that trains until it plateaus is another expert than one of a fixed length (the key is
  // absent otherwise, so that the stamps of fixed-length experts stay as they were)
  if (eo.until_plateau) {
    const PlateauRule rule = ExpertPlateauRule(eo);
    a.expert_stamp["until_plateau"] = rule.ToJson();
    a.expert_stamp["until_plateau"]["min_iterations"] = ExpertMinIterations(rule);
  }

  // 2. demonstrations of the stochastic expert on the task itself, with its own rewards
  DemosOptions& d = a.demos;
  d.expert = eo.out;
  d.steps = recipe.demo_steps;
  d.out = dir + "/demos.h5";
  d.env = config.env;
  d.horizon = horizon;
  d.seed = DeriveSeed(eo.seed, "demos");
  d.coverage = recipe.coverage;
  a.demos_stamp = Json{{"expert", a.expert_stamp}, {"demos", DemosStamp(d)}};

  // 3. the oracle, with the discount of the policy search it will shape
  OracleOptions& oo = a.oracle;
  oo.demos = d.out;
  oo.out = dir + "/oracle.json";
  oo.method = recipe.method;
  oo.time_input = recipe.time_input;
  oo.gamma = config.train.settings().discount;
  a.oracle_stamp = Json{{"demos", a.demos_stamp}, {"fit", OracleConfig(oo, config.env).ToJson()}};
  if (recipe.discounts.empty()) {
    a.fits.push_back({oo, a.oracle_stamp, dir + "/oracle.stamp.json"});
    return a;
  }
  // 4. with oracle.discounts, the same fit at each discount, from the same demonstrations
  for (double discount : recipe.discounts) {
    ExpertAttempt::Fit fit{oo, Json(), DiscountOracleStamp(dir, discount)};
    fit.options.gamma = discount;
    fit.options.out = DiscountOracleFile(dir, discount);
    fit.stamp = Json{{"demos", a.demos_stamp}, {"fit", OracleConfig(fit.options, config.env).ToJson()}};
    if (discount == oo.gamma) {
      a.oracle = fit.options;
      a.oracle_stamp = fit.stamp;
    }
    a.fits.push_back(std::move(fit));
  }
  return a;
}

// The record of the experts set aside, so that a resumed pipeline goes on from the next seed.
constexpr const char* kUnlearnedFile = "unlearned_experts.json";

Json ReadUnlearned(const std::string& dir) {
  const std::string path = dir + "/" + kUnlearnedFile;
  return FileExists(path) ? ReadJsonFile(path) : Json::array();
}

bool IsSetAside(const Json& unlearned, const Json& expert_stamp, const std::string& where) {
  for (const Json& e : unlearned) {
    const Json recorded = e.value("expert", Json());
    if (recorded == expert_stamp) return true;
    try {
      if (ExpertStampToday(recorded, where) == expert_stamp) return true;
    } catch (const std::exception&) {  // another recipe's expert
    }
  }
  return false;
}

// Moves an expert that never learned out of the way (to expert-seed<N>-unlearned, its record kept)
// and notes it, with why, in unlearned_experts.json.
void SetAside(const std::string& dir, const ExpertAttempt& a, const std::string& why, const MessageSink& say) {
  const std::string aside = Str(dir, "/expert-seed", a.expert.seed, "-unlearned");
  std::filesystem::remove_all(aside);
  std::filesystem::rename(a.expert.out, aside);
  for (const char* stale : {"/expert.stamp.json", "/demos.h5", "/demos.stamp.json", "/oracle.json", "/oracle.stamp.json"})
    std::filesystem::remove(dir + stale);
  for (const ExpertAttempt::Fit& fit : a.fits) {
    std::filesystem::remove(fit.options.out);
    std::filesystem::remove(fit.stamp_path);
  }
  Json unlearned = ReadUnlearned(dir);
  unlearned.push_back({{"seed", a.expert.seed}, {"why", why}, {"record", aside}, {"expert", a.expert_stamp}});
  WriteFileAtomic(dir + "/" + kUnlearnedFile, unlearned.dump(2) + "\n");
  Say(say, Printf("oracle pipeline: the expert of seed %llu never learned (%s); set aside in %s, trying seed %llu",
                  static_cast<unsigned long long>(a.expert.seed), why.c_str(), aside.c_str(),
                  static_cast<unsigned long long>(a.expert.seed + 1)));
}

bool IsSetAside(const std::string& dir, const ExpertAttempt& a) {
  return IsSetAside(ReadUnlearned(dir), a.expert_stamp, dir + "/" + kUnlearnedFile);
}

bool FitMade(const ExpertAttempt::Fit& fit) {
  return FileExists(fit.options.out) && StampMatches(fit.stamp_path, fit.stamp, OracleStampToday);
}

// Whether the oracles in `dir` were made by attempt `a`'s recipe, every one it fits.
bool OracleMadeBy(const std::string& /*dir*/, const ExpertAttempt& a) {
  return std::all_of(a.fits.begin(), a.fits.end(), FitMade);
}

std::vector<DiscountOracle> FittedOracles(const ExpertAttempt& a) {
  std::vector<DiscountOracle> oracles;
  for (const ExpertAttempt::Fit& fit : a.fits) oracles.push_back({fit.options.gamma, fit.options.out});
  return oracles;
}

// Whether PrepareOracle would reuse the oracle in `dir`: that of the first expert not set aside.
bool OracleIsCurrent(const ExperimentConfig& config, const std::string& dir) {
  for (int attempt = 0; attempt < config.oracle.expert_attempts; ++attempt) {
    const ExpertAttempt a = PlanAttempt(config, dir, attempt);
    if (!IsSetAside(dir, a)) return OracleMadeBy(dir, a);
  }
  return false;
}

// The finished runs under `sweep_dir` that were shaped with `oracle_file` (as their config.json names it).
std::vector<std::string> RunsShapedWith(const std::string& sweep_dir, const std::string& oracle_file) {
  namespace fs = std::filesystem;
  std::vector<std::string> runs;
  std::error_code ec;
  const fs::path oracle = fs::weakly_canonical(oracle_file, ec);
  if (!fs::is_directory(sweep_dir + "/runs")) return runs;
  for (const fs::directory_entry& e : fs::directory_iterator(sweep_dir + "/runs")) {
    const std::string run = e.path().string();
    if (!RunDir::IsFinished(run) || !FileExists(run + "/config.json")) continue;
    const std::string used = ReadJsonFile(run + "/config.json").value("config", Json::object()).value("oracle", "");
    if (!used.empty() && fs::weakly_canonical(used, ec) == oracle) runs.push_back(run);
  }
  std::sort(runs.begin(), runs.end());
  return runs;
}

}  // namespace

std::string PrepareOracle(const ExperimentConfig& config, const std::string& dir,
                          const std::string& command_line, const MessageSink& say) {
  const std::vector<DiscountOracle> oracles = PrepareOracles(config, dir, command_line, say);
  if (config.oracle.discounts.empty()) return oracles.front().file;
  const double runs_discount = config.train.settings().discount;
  return OracleForDiscount(oracles, runs_discount, Str("experiment '", config.figure, "'")).file;
}

std::vector<DiscountOracle> PrepareOracles(const ExperimentConfig& config, const std::string& dir,
                                           const std::string& command_line, const MessageSink& say) {
  MakeDirs(dir);
  const int attempts = config.oracle.expert_attempts;
  const std::string expert_stamp_path = dir + "/expert.stamp.json";
  for (int attempt = 0; attempt < attempts; ++attempt) {
    const ExpertAttempt a = PlanAttempt(config, dir, attempt);
    if (IsSetAside(dir, a)) continue;
    // an oracle made by this very recipe needs neither its expert nor its demonstrations again (a results
    // directory from the repository holds the oracle and its stamps, not the expert's checkpoint)
    const bool oracle_current = OracleMadeBy(dir, a);
    if (!oracle_current)
      MakeUnlessStamped(say, RunDir::IsFinished(a.expert.out) && FileExists(a.expert.out + "/policy.bin"),
                        expert_stamp_path, a.expert_stamp, ExpertStampToday, "expert " + a.expert.out,
                        [&] { TrainExpert(a.expert, command_line, say); });
    const std::string why = WhyExpertUnlearned(a.expert.out);
    if (!why.empty()) {
      if (attempt + 1 < attempts) {
        SetAside(dir, a, why, say);
        continue;
      }
      throw Error(Str("the expert in ", a.expert.out, " never learned: ", why,
                      ", so an oracle fitted to its demonstrations would say nothing about the actions",
                      attempts > 1 ? Str(" (the seeds before it did not either: ", dir, "/", kUnlearnedFile, ")") : "",
                      ". Give experiment '", config.figure, "' an expert that learns: change oracle.expert_seed, "
                      "oracle.expert_attempts, oracle.expert_iterations or oracle.expert_batch in its config, and delete ",
                      a.expert.out));
    }
    if (oracle_current) {
      for (const ExpertAttempt::Fit& fit : a.fits)
        Say(say, Printf("oracle pipeline: reusing oracle %s", fit.options.out.c_str()));
      return FittedOracles(a);
    }
    MakeUnlessStamped(say, FileExists(a.demos.out), dir + "/demos.stamp.json", a.demos_stamp, DemosStampToday,
                      "demonstrations " + a.demos.out, [&] { RecordDemos(a.demos, command_line, say); });
    for (const ExpertAttempt::Fit& fit : a.fits) {
      if (FitMade(fit)) {
        Say(say, Printf("oracle pipeline: reusing oracle %s", fit.options.out.c_str()));
        continue;
      }
      FitOracleFile(fit.options, command_line, say);
      WriteStamp(fit.stamp_path, fit.stamp);
    }
    return FittedOracles(a);
  }
  throw Error(Str("no expert of experiment '", config.figure, "' learned: the ", attempts, " seeds from oracle.expert_seed ",
                  config.oracle.expert_seed, " are set aside in ", dir, "/", kUnlearnedFile,
                  "; change oracle.expert_seed, oracle.expert_iterations or oracle.expert_batch in its config"));
}

Json OracleAccuracySummary(const std::string& oracle_path) {
  const algos::OracleFile file = algos::ReadOracleFile(oracle_path);
  Json summary = Json::object();
  const Json& fit = file.meta.value("fit", Json::object());
  for (const char* part : {"holdout_accuracy", "train_accuracy"}) {
    if (!fit.contains(part)) continue;
    for (const char* key : {"episodes", "states", "rmse", "mae", "r2", "return_mean", "return_std"})
      if (fit[part].contains(key)) summary[Str(part == std::string("holdout_accuracy") ? "held-out " : "train ", key)] = fit[part][key];
  }
  summary["method"] = file.meta.value("fit_config", Json::object()).value("method", Json());
  summary["time input"] = file.oracle.time_input();
  return summary;
}

std::string RunExperiment(const ExperimentConfig& config, const ExperimentRunOptions& options) {
  const std::string sweep_dir = options.dir + "/sweep";
  Comm& comm = options.comm != nullptr ? *options.comm : SerialComm();
  const std::string oracle = OnRankZero(comm, [&] {
    if (config.k_values.empty()) return std::string();
    const std::string oracle_dir = options.dir + "/oracle";
    // the file the THOR runs are shaped with: oracle.json, or the one at their discount
    const std::string oracle_file =
        config.oracle.discounts.empty()
            ? oracle_dir + "/oracle.json"
            : DiscountOracleFile(oracle_dir, config.train.settings().discount);
    // a new oracle over the one that finished runs were shaped with would leave them in the sweep,
    // reported beside runs and an oracle check of another oracle
    if (FileExists(oracle_file) && !OracleIsCurrent(config, oracle_dir)) {
      const std::vector<std::string> shaped = RunsShapedWith(sweep_dir, oracle_file);
      if (!shaped.empty())
        throw Error(Str(oracle_file, " was made by another recipe than experiment '", config.figure, "''s (its stamp in ",
                        oracle_dir, " differs), and ", shaped.size(), " finished runs in ", sweep_dir,
                        "/runs were shaped with it (", shaped.front(), shaped.size() > 1 ? ", ..." : "",
                        "): a new oracle would mix them with runs shaped by another. Move ", sweep_dir,
                        "/runs aside to sweep again with the new oracle, or restore the recipe it was made with"));
    }
    const std::string path = PrepareOracle(config, oracle_dir, options.command_line, options.say);
    // the report reads the oracle's accuracy from the sweep directory
    MakeDirs(sweep_dir);
    WriteFileAtomic(sweep_dir + "/oracle_accuracy.json", OracleAccuracySummary(path).dump(2) + "\n");
    return path;
  });
  SweepOptions sweep;
  sweep.jobs = options.jobs;
  sweep.show_progress = options.show_progress;
  sweep.comm = &comm;
  ExecuteSweep(config, sweep_dir, oracle, options.seeds, sweep, options.say);
  if (!oracle.empty())  // once, on rank 0, while the others wait for the report
    OnRankZero(comm, [&] {
      SweepOracleCheckOptions check;
      check.oracle_clip = config.train.settings().oracle_clip;
      check.show_progress = options.show_progress;
      CheckOracleOnSweep(sweep_dir, oracle, options.dir + "/oracle/expert", check, options.say);
      return std::string();
    });
  return sweep_dir;
}

}  // namespace thor::exp
