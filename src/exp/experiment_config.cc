#include "thor/exp/experiment_config.h"

#include "thor/algos/oracle_fit.h"
#include "thor/envs/registry.h"

namespace thor::exp {
namespace {

void RequirePositive(int value, const char* key, const std::string& where) {
  if (value < 1) throw Error(Str(where, ": key '", key, "' must be >= 1, got ", value));
}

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

}  // namespace

Json OracleRecipe::ToJson() const {
  return {{"expert_env", expert_env},         {"expert_horizon", expert_horizon},
          {"expert_seed", expert_seed},              {"expert_iterations", expert_iterations},
          {"expert_batch", expert_batch},     {"expert_discount", expert_discount},
          {"expert_lambda", expert_lambda},   {"demo_steps", demo_steps},
          {"method", method},                 {"time_input", time_input}};
}

OracleRecipe OracleRecipe::FromJson(const Json& j, const std::string& where) {
  RejectUnknownKeys(j,
                    {"expert_env", "expert_horizon", "expert_seed", "expert_iterations", "expert_batch", "expert_discount",
                     "expert_lambda", "demo_steps", "method", "time_input"},
                    where);
  OracleRecipe r;
  ReadKey(j, "expert_env", &r.expert_env, where);
  ReadKey(j, "expert_horizon", &r.expert_horizon, where);
  ReadKey(j, "expert_seed", &r.expert_seed, where);
  ReadKey(j, "expert_iterations", &r.expert_iterations, where);
  ReadKey(j, "expert_batch", &r.expert_batch, where);
  ReadKey(j, "expert_discount", &r.expert_discount, where);
  ReadKey(j, "expert_lambda", &r.expert_lambda, where);
  ReadKey(j, "demo_steps", &r.demo_steps, where);
  ReadKey(j, "method", &r.method, where);
  ReadKey(j, "time_input", &r.time_input, where);
  if (r.expert_horizon < 0)
    throw Error(Str(where, ": key 'expert_horizon' must be >= 0, got ", r.expert_horizon));
  RequirePositive(r.expert_iterations, "expert_iterations", where);
  RequirePositive(r.expert_batch, "expert_batch", where);
  RequirePositive(r.demo_steps, "demo_steps", where);
  if (!(r.expert_discount >= 0 && r.expert_discount <= 1))
    throw Error(Str(where, ": key 'expert_discount' must be in [0, 1], got ", r.expert_discount));
  if (!(r.expert_lambda >= 0 && r.expert_lambda <= 1))
    throw Error(Str(where, ": key 'expert_lambda' must be in [0, 1], got ", r.expert_lambda));
  try {
    algos::ParseOracleFitMethod(r.method);
  } catch (const Error& e) {
    throw Error(Str(where, ": key 'method': ", e.what()));
  }
  if (!r.expert_env.empty() && !envs::BuiltinRegistry().Contains(r.expert_env))
    throw Error(Str(where, ": key 'expert_env': unknown task '", r.expert_env, "'"));
  return r;
}

ExperimentConfig ExperimentConfig::FromJson(const Json& j, const std::string& where) {
  RejectUnknownKeys(j,
                    {"figure", "title", "env", "horizon", "k_values", "baselines", "batch",
                     "iterations", "seeds", "train", "oracle", "quick"},
                    where);
  ExperimentConfig c;
  ReadKey(j, "figure", &c.figure, where);
  ReadKey(j, "title", &c.title, where);
  ReadKey(j, "env", &c.env, where);
  ReadKey(j, "horizon", &c.horizon, where);
  ReadKey(j, "k_values", &c.k_values, where);
  ReadKey(j, "baselines", &c.baselines, where);
  ReadKey(j, "batch", &c.batch, where);
  ReadKey(j, "iterations", &c.iterations, where);
  ReadKey(j, "seeds", &c.seeds, where);
  if (j.contains("train")) {
    if (!j["train"].is_object()) throw Error(Str(where, ": key 'train' must be an object"));
    c.train = j["train"];
  }
  if (j.contains("oracle")) c.oracle = OracleRecipe::FromJson(j["oracle"], where + ": oracle");
  if (j.contains("quick")) {
    if (!j["quick"].is_object()) throw Error(Str(where, ": key 'quick' must be an object"));
    c.quick = j["quick"];
  }

  if (c.env.empty()) throw Error(Str(where, ": key 'env' is required"));
  if (!envs::BuiltinRegistry().Contains(c.env)) {
    std::string known;
    for (const std::string& id : envs::BuiltinRegistry().Ids()) known += (known.empty() ? "" : ", ") + id;
    throw Error(Str(where, ": key 'env': unknown task '", c.env, "' (known: ", known, ")"));
  }
  if (c.horizon < 0) throw Error(Str(where, ": key 'horizon' must be >= 0, got ", c.horizon));
  if (c.k_values.empty() && c.baselines.empty())
    throw Error(Str(where, ": nothing to run: 'k_values' and 'baselines' are both empty"));
  for (int k : c.k_values)
    if (k < 1) throw Error(Str(where, ": key 'k_values' holds ", k, "; every k must be >= 1"));
  for (const std::string& b : c.baselines)
    if (b != "trpo") throw Error(Str(where, ": key 'baselines' holds '", b, "'; known: trpo"));
  RequirePositive(c.batch, "batch", where);
  RequirePositive(c.iterations, "iterations", where);
  RequirePositive(c.seeds, "seeds", where);
  // the quick variant must be valid as well, so that `--quick` cannot fail late
  if (!c.quick.empty()) FromJson(ApplyQuick(c.ToJson(), c.quick, where), where + ": quick");
  return c;
}

ExperimentConfig ExperimentConfig::Load(const std::string& path) { return FromJson(ReadJsonFile(path), path); }

Json ExperimentConfig::ToJson() const {
  Json j = {{"figure", figure},       {"title", title},         {"env", env},
            {"horizon", horizon},     {"k_values", k_values},   {"baselines", baselines},
            {"batch", batch},         {"iterations", iterations}, {"seeds", seeds},
            {"train", train},         {"oracle", oracle.ToJson()}};
  if (!quick.empty()) j["quick"] = quick;
  return j;
}

ExperimentConfig ExperimentConfig::Quick() const {
  return FromJson(ApplyQuick(ToJson(), quick, figure), figure + " (quick)");
}

int ExperimentConfig::EffectiveHorizon() const {
  return horizon > 0 ? horizon : envs::FindSpec(env).max_episode_steps;
}

}  // namespace thor::exp
