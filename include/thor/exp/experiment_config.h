// An experiment of the paper (one figure; docs/tasks.md §11) as a human-editable JSON file under configs/:
// the task, horizon, k values, baselines, batch size, iterations, seeds, the training settings passed to
// every run, and how the oracle is obtained. Every key, those of `train` and of the quick variant
// included, is validated when the file is loaded, before any run starts.
#ifndef THOR_EXP_EXPERIMENT_CONFIG_H_
#define THOR_EXP_EXPERIMENT_CONFIG_H_

#include <string>
#include <vector>

#include "thor/algos/oracle_fit.h"
#include "thor/algos/policy_search.h"
#include "thor/core/config_fields.h"
#include "thor/core/json_config.h"
#include "thor/exp/coverage_demos.h"

namespace thor::exp {

// The expert's discount and GAE lambda unless a recipe says otherwise: the authors' expert settings
// (docs/method.md §10), the defaults of OracleRecipe and of exp::ExpertOptions alike.
constexpr double kExpertDiscount = 0.99;
constexpr double kExpertLambda = 1.0;

// How the oracle of an experiment is made (docs/method.md §9-10): expert on the dense twin, demos, TD fit.
struct OracleRecipe {
  std::string expert_env;      // task the expert trains on ("" = the task's dense twin, else the task)
  int expert_horizon = 0;      // horizon the expert trains with (0 = the experiment's)
  uint64_t expert_seed = 0;    // run seed of the expert (its demonstrations derive their own)
  int expert_attempts = 3;     // experts that never learned are set aside and the next seed is tried
  int expert_iterations = 50;  // TRPO-GAE iterations of the expert
  int expert_batch = 10000;    // steps per expert iteration
  double expert_discount = kExpertDiscount;
  double expert_lambda = kExpertLambda;
  bool expert_until_plateau = false;  // train until the curve plateaus (exp/plateau.h), the
                                      // iterations above the cap
  int expert_plateau_window = 50;     // the plateau rule's window of iterations
  int demo_steps = 25000;      // at least this many demonstration steps
  algos::OracleFitMethod method = algos::OracleFitMethod::kTdSchedule;  // td-schedule | td0 | mc
  bool time_input = true;      // V^e(s, t) or V^e(s) (docs/method.md §8.2); a config that does not state it gets the
                               // task's default form (algos::DefaultTimeInput), as `thor oracle` does
  CoverageConfig coverage;     // a share of the demonstrations started where a perturbed expert goes
                               // (exp/coverage_demos.h); off by default
  std::vector<double> discounts;  // fit the oracle at each of these from the same demonstrations, each into
                                  // oracle_gamma<discount>.json (exp/oracle_discounts.h); the THOR runs' discount
                                  // must be one of them. Empty: one oracle at the runs' discount, oracle.json

  template <class Self, class Field>
  static void Fields(Self& r, Field&& field) {
    field("expert_env", r.expert_env);
    field("expert_horizon", r.expert_horizon, AtLeast(0));
    field("expert_seed", r.expert_seed);
    field("expert_attempts", r.expert_attempts, InRange(1, 100));
    field("expert_iterations", r.expert_iterations, AtLeast(1));
    field("expert_batch", r.expert_batch, AtLeast(1));
    field("expert_discount", r.expert_discount, InRange(0, 1));
    field("expert_lambda", r.expert_lambda, InRange(0, 1));
    field("expert_until_plateau", r.expert_until_plateau);
    field("expert_plateau_window", r.expert_plateau_window, AtLeast(2));
    field("demo_steps", r.demo_steps, AtLeast(1));
    field("method", r.method);
    field("time_input", r.time_input);
    field("coverage", r.coverage);
    field("discounts", r.discounts);
  }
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
  int first_seed = 0;                  // runs use seeds first_seed .. first_seed + seeds - 1
  // policy-search settings of every run, over the defaults (the experiment's own keys excluded)
  ConfigOverrides<algos::PolicySearchConfig> train;
  // Settings of one configuration over `train`, by its label ("thor_k<k>", "trpo": ConfigurationLabel),
  // so that each method can run at its own best settings (report/setting_grid.h). A THOR configuration
  // at another discount than `train`'s is shaped with the oracle fitted at its discount, which
  // `oracle.discounts` must then list.
  Json train_by_configuration = Json::object();
  OracleRecipe oracle;
  Json quick = Json::object();         // keys overridden by `--quick`

  template <class Self, class Field>
  static void Fields(Self& c, Field&& field) {
    field("figure", c.figure);
    field("title", c.title);
    field("env", c.env);
    field("horizon", c.horizon, AtLeast(0));
    field("k_values", c.k_values, AtLeast(1));
    field("baselines", c.baselines);
    field("batch", c.batch, AtLeast(1));
    field("iterations", c.iterations, AtLeast(1));
    field("seeds", c.seeds, AtLeast(1));
    field("first_seed", c.first_seed, AtLeast(0));
    field("train", c.train);
    field("train_by_configuration", c.train_by_configuration);
    field("oracle", c.oracle);
    field("quick", c.quick);
  }

  // Parses and validates; errors name `where` (the file) and the key. Unknown tasks are rejected.
  static ExperimentConfig FromJson(const Json& j, const std::string& where);
  static ExperimentConfig Load(const std::string& path);
  Json ToJson() const { return ConfigToJson(*this); }
  // The config with the `quick` overrides applied.
  ExperimentConfig Quick() const;
  // The same experiment with every seed moved by `offset`: the expert's (so its demonstrations and
  // the oracle change too) and the runs'. Repeating a figure at several offsets shows how much of its
  // ordering is luck of the seeds.
  ExperimentConfig WithSeedOffset(int offset) const;
  int EffectiveHorizon() const;
  // The label of a configuration of the sweep: "thor_k<k>" for THOR (AggreVaTeD at k = 1), "trpo".
  static std::string ConfigurationLabel(algos::Algo algo, int k);
  // The resolved config of one run: the experiment's task, H, batch, iterations and `train` settings,
  // then algo, k and seed (its oracle goes beside it: RunSpec::oracle_file). Throws thor::Error naming
  // the experiment and the key.
  algos::PolicySearchConfig RunConfig(algos::Algo algo, int k, int seed) const;

 private:
  std::string where_;  // the file, for errors of RunConfig
};

}  // namespace thor::exp

#endif  // THOR_EXP_EXPERIMENT_CONFIG_H_
