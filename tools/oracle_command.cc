// The oracle pipeline's commands (spec thor.md §5-6, §8), each writing a file the next one reads:
//   thor expert    train an expert with TRPO-GAE (gamma 0.99, lambda 1.0) on a task or its dense twin
//   thor demos     roll out the stochastic expert, save the demonstrations (HDF5, Minari's layout)
//   thor oracle    fit V^e to the demonstrations (TD schedule, td0 or mc), report held-out accuracy
// (`thor reproduce` and its alias `thor pipeline` chain them for a figure: tools/exp_command.cc.)
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "thor/core/data_files.h"
#include "thor/core/error.h"
#include "thor/exp/experiment_config.h"
#include "thor/exp/oracle_pipeline.h"

namespace thor::cli {

void AddOracleCommands(CLI::App& app) {
  // thor expert
  auto expert = std::make_shared<exp::ExpertOptions>();
  CLI::App* e = app.add_subcommand("expert", "Train an expert with TRPO-GAE (gamma 0.99, lambda 1.0; spec §5)");
  e->add_option("--env", expert->env, "Task id (for a sparse task, its dense twin)")->required();
  e->add_option("--horizon", expert->horizon, "Time limit H (0: the task's default)");
  e->add_option("--out", expert->out, "Run directory to write (policy.bin, progress.csv, ...)")->required();
  e->add_option("--iterations", expert->iterations, "TRPO iterations")->capture_default_str();
  e->add_option("--batch", expert->batch, "Minimum steps per batch")->capture_default_str();
  e->add_option("--seed", expert->seed, "Run seed")->capture_default_str();
  e->add_option("--set", expert->set, "Policy-search config override key=value (repeatable)");
  e->callback([expert] { exp::TrainExpert(*expert, CommandLine(), PrintLines()); });

  // thor demos
  auto demos = std::make_shared<exp::DemosOptions>();
  CLI::App* d = app.add_subcommand("demos", "Roll out the stochastic expert and save demonstrations (HDF5)");
  d->add_option("--expert", demos->expert, "Expert run directory (holding policy.bin)")->required();
  d->add_option("--steps", demos->steps, "At least this many steps, in whole episodes")->capture_default_str();
  d->add_option("--out", demos->out, "Demonstrations file to write (.h5); with --minari-dataset-id, the datasets root")
      ->required();
  d->add_option("--minari-dataset-id", demos->minari_dataset_id,
                "Write a Minari dataset ROOT/ID/data/ (load it with MINARI_DATASETS_PATH=ROOT), e.g. thor/acrobot/expert-v0");
  d->add_option("--seed", demos->seed, "Seed of the reset and action streams")->capture_default_str();
  d->add_option("--env", demos->env, "Task to record on (default: the expert's), e.g. SR-CartPole");
  d->add_option("--horizon", demos->horizon, "Time limit H (0: default)");
  d->add_flag("--deterministic", demos->deterministic, "Act with the policy's mode (not the paper's setting)");
  d->callback([demos] {
    Require(demos->steps >= 1, Str("--steps must be >= 1, got ", demos->steps));
    exp::RecordDemos(*demos, CommandLine(), PrintLines());
  });

  // thor oracle
  auto oracle = std::make_shared<exp::OracleOptions>();
  CLI::App* o = app.add_subcommand("oracle", "Fit the oracle V^e to demonstrations by TD learning (spec §6)");
  o->add_option("--demos", oracle->demos, "Demonstrations file (.h5) or Minari dataset directory")->required();
  o->add_option("--out", oracle->out, "Oracle file to write (.json)")->required();
  auto method = std::make_shared<std::string>(EnumName(oracle->method));
  o->add_option("--method", *method, "td-schedule | td0 | mc")->capture_default_str();
  o->add_option("--gamma", oracle->gamma, "Discount of V^e (use the policy search's)")->capture_default_str();
  o->add_option("--seed", oracle->seed, "Seed of the split, init and minibatches")->capture_default_str();
  o->add_option("--holdout", oracle->holdout, "Share of episodes held out for the report")->capture_default_str();
  o->add_option("--set", oracle->set, "Fit config override key=value (repeatable), e.g. hidden=32 or time_input=true (default: V^e(s, t) on the sparse-reward tasks, whose value depends on t, else the stationary V^e(s))");
  o->callback([oracle, method] {
    oracle->method = ParseEnum<algos::OracleFitMethod>(*method);
    exp::FitOracleFile(*oracle, CommandLine(), PrintLines());
  });
}

}  // namespace thor::cli
