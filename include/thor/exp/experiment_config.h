// An experiment of the paper (one figure; spec thor.md §8) as a human-editable JSON file under configs/:
// the task, horizon, k values, baselines, batch size, iterations, seeds, the training settings passed to
// every run, and how the oracle is obtained. Every key is validated before any run starts.
#ifndef THOR_EXP_EXPERIMENT_CONFIG_H_
#define THOR_EXP_EXPERIMENT_CONFIG_H_

#include <string>
#include <vector>

#include "thor/core/json_config.h"

namespace thor::exp {

// How the oracle of an experiment is made (spec §5-6): expert on the dense twin, demos, TD fit.
struct OracleRecipe {
  std::string expert_env;     // task the expert trains on ("" = the task's dense twin, else the task)
  int expert_horizon = 0;     // horizon the expert trains with (0 = the experiment's)
  uint64_t expert_seed = 0;    // run seed of the expert (its demonstrations derive their own)
  int expert_iterations = 50;  // TRPO-GAE iterations of the expert
  int expert_batch = 10000;    // steps per expert iteration
  double expert_discount = 0.99;
  double expert_lambda = 1.0;
  int demo_steps = 25000;      // at least this many demonstration steps
  std::string method = "td-schedule";  // td-schedule | td0 | mc
  bool time_input = true;              // V^e(s, t) (spec §1) or V^e(s) (OracleFitConfig::time_input)

  Json ToJson() const;
  static OracleRecipe FromJson(const Json& j, const std::string& where);
};

struct ExperimentConfig {
  std::string figure;                  // "fig1d"
  std::string title;                   // plot title
  std::string env;                     // registered task id
  int horizon = 0;                     // time limit H (0 = the task's default)
  std::vector<int> k_values;           // THOR truncation lengths; k >= H means no truncation
  std::vector<std::string> baselines;  // "trpo" (TRPO-GAE without oracle)
  int batch = 5000;                    // timesteps_per_batch
  int iterations = 200;
  int seeds = 25;
  Json train = Json::object();         // extra training settings, passed as --set key=value
  OracleRecipe oracle;
  Json quick = Json::object();         // keys overridden by `--quick`

  // Parses and validates; errors name `where` (the file) and the key. Unknown tasks are rejected.
  static ExperimentConfig FromJson(const Json& j, const std::string& where);
  static ExperimentConfig Load(const std::string& path);
  Json ToJson() const;
  // The config with the `quick` overrides applied.
  ExperimentConfig Quick() const;
  int EffectiveHorizon() const;
};

}  // namespace thor::exp

#endif  // THOR_EXP_EXPERIMENT_CONFIG_H_
