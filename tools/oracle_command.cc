// The oracle pipeline's commands (docs/method.md §9-10, docs/cli.md §4), each writing a file the next one reads:
//   thor expert    train an expert with TRPO-GAE (gamma 0.99, lambda 1.0) on a task or its dense twin
//   thor demos     roll out the stochastic expert, save the demonstrations (HDF5, Minari's layout)
//   thor oracle    fit V^e to the demonstrations (TD schedule, td0 or mc), report held-out accuracy
//   thor oracle check   the oracle's error against the expert's Monte-Carlo value on the states a
//                  random policy, a learner's initial policy or a saved policy visits (Theorem 2's eps)
// (`thor reproduce` and its alias `thor pipeline` chain them for a figure: tools/exp_command.cc.)
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "thor/core/data_files.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/progress.h"
#include "thor/exp/experiment_config.h"
#include "thor/exp/oracle_check.h"
#include "thor/exp/oracle_pipeline.h"

namespace thor::cli {
namespace {

// thor oracle check
CLI::App* AddOracleCheckCommand(CLI::App& oracle) {
  auto c = std::make_shared<exp::OracleCheckConfig>();
  auto json_out = std::make_shared<std::string>();
  auto sets = std::make_shared<std::vector<std::string>>();
  CLI::App* k = oracle.add_subcommand(
      "check", "The oracle's error on the states a policy visits, against the expert's Monte-Carlo value there "
               "(Theorem 2's eps)");
  k->add_option("--oracle", c->oracle, "Oracle file (written by thor oracle)")->required();
  k->add_option("--expert", c->expert, "The expert's policy file, or its run directory (policy.bin)")->required();
  k->add_option("--env", c->env, "Task whose states are sampled (default: the oracle's)");
  k->add_option("--horizon", c->horizon, "Time limit H (default: the oracle's; another value is refused)");
  k->add_option("--policy", c->policy,
                "What samples the states: random (uniform actions), initial (a run's initial policy), or a policy "
                "file / run directory (policy.bin, policy_iterNNNN.bin of checkpoint_every)")
      ->capture_default_str();
  k->add_option("--config", c->run_config, "With --policy initial: the run's config file (default: the defaults)");
  k->add_option("--set", *sets, "With --policy initial: run config override key=value (repeatable), e.g. seed=3");
  k->add_option("--states", c->states, "N states drawn from the policy's steps")->capture_default_str()->check(kCount);
  k->add_option("--rollouts", c->rollouts, "M expert rollouts per state (>= 2)")
      ->capture_default_str()
      ->check(CLI::Range(2, std::numeric_limits<int>::max()));
  k->add_option("--episodes", c->episodes, "Episodes of the policy whose steps the states are drawn from")
      ->capture_default_str()
      ->check(kCount);
  k->add_option("--k", c->k_values, "Comma-separated k of Theorem 2's bound (default: 1,10,50,100,H up to H)")
      ->delimiter(',');
  k->add_option("--bins", c->bins, "Equal step-index bins of [0, H)")->capture_default_str()->check(kCount);
  k->add_option("--seed", c->seed, "Seed of the check")->capture_default_str();
  k->add_flag("--clip", c->oracle_clip, "Check V^e clipped to the task's return range (the runs' oracle_clip)");
  k->add_option("--threads", c->num_threads, "Threads stepping the env copies (the result does not change)")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  k->add_option("--json", *json_out, "Also write the report, per-state values included, to this JSON file");
  k->callback([c, json_out, sets] {
    c->set = ConfigOverrides<algos::PolicySearchConfig>::FromAssignments(*sets, "--set");
    ProgressLine line(long(c->states) * c->rollouts);
    const exp::OracleCheckReport report =
        exp::CheckOracle(*c, PrintLines(), [&line](Index done, Index /*total*/) {
          line.Update(long(done), "oracle check: the expert's rollouts ended");
        });
    line.Finish();
    std::printf("%s", exp::FormatOracleCheck(report).c_str());
    if (!json_out->empty()) {
      WriteFileAtomic(*json_out, report.ToJson().dump(1) + "\n");
      std::printf("wrote %s\n", json_out->c_str());
    }
  });
  return k;
}

}  // namespace

void AddOracleCommands(CLI::App& app) {
  // thor expert
  auto expert = std::make_shared<exp::ExpertOptions>();
  auto expert_sets = std::make_shared<std::vector<std::string>>();
  CLI::App* e = app.add_subcommand("expert",
                                   "Train an expert with TRPO-GAE (gamma 0.99, lambda 1.0; docs/method.md §10)");
  e->add_option("--env", expert->env, "Task id (for a sparse task, its dense twin)")->required();
  e->add_option("--horizon", expert->horizon, "Time limit H (0: the task's default)");
  e->add_option("--out", expert->out, "Run directory to write (policy.bin, progress.csv, ...)")->required();
  e->add_option("--iterations", expert->iterations, "TRPO iterations")->capture_default_str();
  e->add_option("--batch", expert->batch, "Minimum steps per batch")->capture_default_str();
  e->add_option("--seed", expert->seed, "Run seed")->capture_default_str();
  e->add_option("--set", *expert_sets, "Policy-search config override key=value (repeatable)");
  e->add_flag("--overwrite", expert->overwrite, "replace a finished run in --out (without it it is kept)");
  e->callback([expert, expert_sets] {
    expert->overrides = ConfigOverrides<algos::PolicySearchConfig>::FromAssignments(*expert_sets, "--set");
    exp::TrainExpert(*expert, CommandLine(), PrintLines());
  });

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
  d->add_option("--coverage-fraction", demos->coverage.fraction,
                "Share of the steps in expert episodes started where a perturbed expert goes (0: none)")
      ->capture_default_str();
  d->add_option("--coverage-noise", demos->coverage.action_noise,
                "Largest Gaussian noise std on the perturbed expert's actions, in half-ranges of the action space")
      ->capture_default_str();
  d->add_option("--coverage-epsilon", demos->coverage.epsilon,
                "Largest probability of a uniformly random action per step of the perturbed expert")
      ->capture_default_str();
  d->add_option("--coverage-max-steps", demos->coverage.max_steps,
                "Cut each coverage episode after this many steps (0: to its end)")
      ->capture_default_str();
  d->callback([demos] {
    Require(demos->steps >= 1, Str("--steps must be >= 1, got ", demos->steps));
    std::string error;
    Require(demos->coverage.Validate(&error), error);
    Require(!demos->coverage.enabled() || !demos->deterministic,
            "--coverage-fraction: the coverage episodes are the stochastic expert's; drop --deterministic");
    exp::RecordDemos(*demos, CommandLine(), PrintLines());
  });

  // thor oracle
  auto oracle = std::make_shared<exp::OracleOptions>();
  auto oracle_sets = std::make_shared<std::vector<std::string>>();
  CLI::App* o = app.add_subcommand("oracle",
                                   "Fit the oracle V^e to demonstrations by TD learning (docs/method.md §9)");
  // (not CLI11-required, so that `thor oracle check` needs neither)
  o->add_option("--demos", oracle->demos, "Demonstrations file (.h5) or Minari dataset directory (required)");
  o->add_option("--out", oracle->out, "Oracle file to write (.json) (required)");
  auto method = std::make_shared<std::string>(EnumName(oracle->method));
  o->add_option("--method", *method, "td-schedule | td0 | mc")->capture_default_str();
  o->add_option("--gamma", oracle->gamma, "Discount of V^e (use the policy search's)")->capture_default_str();
  o->add_option("--seed", oracle->seed, "Seed of the split, init and minibatches")->capture_default_str();
  o->add_option("--holdout", oracle->holdout, "Share of episodes held out for the report")->capture_default_str();
  o->add_option("--set", *oracle_sets, "Fit config override key=value (repeatable), e.g. hidden=32 or time_input=true (default: V^e(s, t) on the sparse-reward tasks, whose value depends on t, else the stationary V^e(s))");
  CLI::App* check = AddOracleCheckCommand(*o);
  o->require_subcommand(0, 1);
  o->callback([oracle, oracle_sets, method, check] {
    if (check->parsed()) return;
    Require(!oracle->demos.empty(), "thor oracle: --demos is required (or run `thor oracle check`)");
    Require(!oracle->out.empty(), "thor oracle: --out is required");
    oracle->method = ParseEnum<algos::OracleFitMethod>(*method);
    oracle->overrides = ConfigOverrides<algos::OracleFitConfig>::FromAssignments(*oracle_sets, "--set");
    exp::FitOracleFile(*oracle, CommandLine(), PrintLines());
  });
}

}  // namespace thor::cli
