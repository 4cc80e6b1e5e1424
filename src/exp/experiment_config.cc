#include "thor/exp/experiment_config.h"

#include <algorithm>

#include "thor/algos/oracle_fit.h"
#include "thor/core/format.h"
#include "thor/envs/registry.h"
#include "thor/exp/oracle_discounts.h"

namespace thor::exp {
namespace {

// `base` with the keys of `quick` replaced (the `train` and `oracle` sections key by key).
Json ApplyQuick(Json base, const Json& quick, const std::string& where) {
  base.erase("quick");
  for (auto it = quick.begin(); it != quick.end(); ++it) {
    if (it.key() == "quick") throw Error(Str(where, ": 'quick' cannot hold 'quick'"));
    if ((it.key() == "oracle" || it.key() == "train") && it.value().is_object()) {
      for (auto inner = it.value().begin(); inner != it.value().end(); ++inner)
        base[it.key()][inner.key()] = inner.value();
    } else {
      base[it.key()] = it.value();
    }
  }
  return base;
}

void RequireTask(const std::string& id, const std::string& where, const char* key) {
  if (envs::BuiltinRegistry().Contains(id)) return;
  throw Error(Str(where, ": key '", key, "': unknown task '", id, "' (known: ", Join(envs::BuiltinRegistry().Ids()), ")"));
}

// Keys of a run that the experiment sets itself, so `train` must not.
constexpr const char* kExperimentKeys[] = {"env",  "horizon",    "algo",       "horizon_k",
                                           "seed", "iterations", "timesteps_per_batch", "oracle"};

}  // namespace

ExperimentConfig ExperimentConfig::FromJson(const Json& j, const std::string& where) {
  ExperimentConfig c = ConfigFromJson<ExperimentConfig>(j, where);
  c.where_ = where;
  if (!c.quick.is_object()) throw Error(Str(where, ": key 'quick' must be an object"));
  if (c.env.empty()) throw Error(Str(where, ": key 'env' is required"));
  RequireTask(c.env, where, "env");
  // an oracle form not stated is the one the measurements favour for the task (algos::DefaultTimeInput),
  // as `thor oracle` fits without the option
  if (!(j.contains("oracle") && j["oracle"].is_object() && j["oracle"].contains("time_input")))
    c.oracle.time_input = algos::DefaultTimeInput(c.env);
  if (!c.oracle.expert_env.empty()) RequireTask(c.oracle.expert_env, where + ": oracle", "expert_env");
  std::string error;
  if (!c.oracle.coverage.Validate(&error) || !ValidateDiscounts(c.oracle.discounts, &error))
    throw Error(Str(where, ": oracle: ", error));
  if (c.k_values.empty() && c.baselines.empty())
    throw Error(Str(where, ": nothing to run: 'k_values' and 'baselines' are both empty"));
  for (const std::string& b : c.baselines)
    if (b != "trpo") throw Error(Str(where, ": key 'baselines' holds '", b, "'; known: trpo"));
  for (const char* key : kExperimentKeys)
    if (c.train.Has(key))
      throw Error(Str(where, ": train: key '", key, "' is set by the experiment itself (use its own keys)"));
  if (!c.train_by_configuration.is_object())
    throw Error(Str(where, ": key 'train_by_configuration' must be an object of configuration labels"));
  std::vector<std::string> labels;
  for (int k : c.k_values) labels.push_back(ConfigurationLabel(algos::Algo::kThor, k));
  if (!c.baselines.empty()) labels.push_back(ConfigurationLabel(algos::Algo::kTrpo, 0));
  for (const auto& [label, settings] : c.train_by_configuration.items()) {
    if (std::find(labels.begin(), labels.end(), label) == labels.end()) {
      throw Error(Str(where, ": train_by_configuration: '", label, "' is not a configuration of this experiment (its: ",
                      Join(labels), ")"));
    }
    if (!settings.is_object())
      throw Error(Str(where, ": train_by_configuration: '", label, "' must be an object of training settings"));
    for (const char* key : kExperimentKeys)
      if (settings.contains(key))
        throw Error(Str(where, ": train_by_configuration: ", label, ": key '", key,
                        "' is set by the experiment itself (use its own keys)"));
  }
  // every run's config, so that a typo in `train` fails here and not in each run
  // the THOR runs take the oracle fitted at their own discount: with a list, it must hold each one;
  // without, every THOR run must be at the one discount the oracle is fitted at (train's)
  std::vector<DiscountOracle> listed;
  for (double g : c.oracle.discounts) listed.push_back({g, ""});
  for (int k : c.k_values) {
    const double discount = c.RunConfig(algos::Algo::kThor, k, /*seed=*/0).discount;
    if (!listed.empty()) {
      OracleForDiscount(listed, discount, where);
    } else if (discount != c.train.settings().discount) {
      throw Error(Str(where, ": train_by_configuration: ", ConfigurationLabel(algos::Algo::kThor, k), " runs at discount ",
                      discount, ", the oracle is fitted at train's ", c.train.settings().discount,
                      ": list both in oracle.discounts"));
    }
  }
  for (size_t i = 0; i < c.baselines.size(); ++i) c.RunConfig(algos::Algo::kTrpo, 0, /*seed=*/0);
  // the quick variant must be valid as well, so that `--quick` cannot fail late
  if (!c.quick.empty()) FromJson(ApplyQuick(c.ToJson(), c.quick, where), where + ": quick");
  return c;
}

ExperimentConfig ExperimentConfig::Load(const std::string& path) { return FromJson(ReadJsonFile(path), path); }

ExperimentConfig ExperimentConfig::Quick() const {
  return FromJson(ApplyQuick(ToJson(), quick, figure), where_ + " (quick)");
}

ExperimentConfig ExperimentConfig::WithSeedOffset(int offset) const {
  if (offset < 0) throw Error(Str(where_, ": the seed offset must be >= 0, got ", offset));
  ExperimentConfig shifted = *this;
  shifted.first_seed += offset;
  shifted.oracle.expert_seed += uint64_t(offset);
  return shifted;
}

int ExperimentConfig::EffectiveHorizon() const {
  return horizon > 0 ? horizon : envs::FindSpec(env).max_episode_steps;
}

std::string ExperimentConfig::ConfigurationLabel(algos::Algo algo, int k) {
  return algo == algos::Algo::kTrpo ? std::string("trpo") : Str("thor_k", k);
}

algos::PolicySearchConfig ExperimentConfig::RunConfig(algos::Algo algo, int k, int seed) const {
  algos::PolicySearchConfig c;
  train.ApplyTo(&c, where_ + ": train");
  const std::string label = ConfigurationLabel(algo, k);
  if (train_by_configuration.is_object() && train_by_configuration.contains(label))
    ConfigFromJsonInto(train_by_configuration[label], Str(where_, ": train_by_configuration: ", label), &c);
  c.env = env;
  c.horizon = EffectiveHorizon();
  c.algo = algo;
  c.horizon_k = k;
  c.seed = uint64_t(seed);
  c.iterations = iterations;
  c.timesteps_per_batch = batch;
  try {
    return algos::ResolveBuiltin(c);
  } catch (const Error& e) {
    throw Error(Str(where_, ": ", e.what()));
  }
}

}  // namespace thor::exp
