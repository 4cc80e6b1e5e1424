// The oracle pipeline's commands (spec thor.md §5-6, §8), each writing a file the next one reads:
//   thor expert    train an expert with TRPO-GAE (gamma 0.99, lambda 1.0) on a task or its dense twin
//   thor demos     roll out the stochastic expert, save the demonstrations (HDF5, Minari's layout)
//   thor oracle    fit V^e to the demonstrations (TD schedule, td0 or mc), report held-out accuracy
//   thor pipeline  the whole chain for one of the paper's discrete tasks, then THOR for the task's k
//                  values and TRPO-GAE over seeds, with a table of final reward and area under curve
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
namespace {

// `thor pipeline --task` runs the paper's figure config of the task (configs/fig1*.json).
const char* FigureOfTask(const std::string& task) {
  if (task == "mountaincar") return "fig1a";
  if (task == "sr-cartpole") return "fig1b";
  if (task == "acrobot500") return "fig1c";
  if (task == "acrobot200") return "fig1d";
  throw Error(Str("unknown task '", task, "' (expected mountaincar, sr-cartpole, acrobot500 or acrobot200)"));
}

struct PipelineOptions {
  std::string task;
  int seeds = 5;
  std::string root = "runs/pipeline";
  int iterations = 0;         // 0: the config's
  int batch = 0;              // 0: the config's
  int expert_iterations = 0;  // 0: the config's
  int jobs = 2;
  std::string method;         // "": the config's
  std::vector<std::string> set;
};

void RunPipeline(const PipelineOptions& o) {
  Require(o.seeds >= 1, Str("--seeds must be >= 1, got ", o.seeds));
  const std::string figure = FigureOfTask(o.task);
  Json j = exp::ExperimentConfig::Load(FindDataFile("THOR_CONFIG_DIR", "configs", figure + ".json",
                                                    "experiment config")).ToJson();
  if (o.iterations > 0) j["iterations"] = o.iterations;
  if (o.batch > 0) j["batch"] = o.batch;
  if (o.expert_iterations > 0) j["oracle"]["expert_iterations"] = o.expert_iterations;
  if (!o.method.empty()) j["oracle"]["method"] = o.method;
  for (const std::string& assignment : o.set) ApplyOverride(&j["train"], assignment);
  const exp::ExperimentConfig config = exp::ExperimentConfig::FromJson(j, figure + " (pipeline)");
  exp::ExperimentRunOptions run;
  run.dir = o.root + "/" + o.task;
  run.seeds = o.seeds;
  run.jobs = o.jobs;
  run.command_line = CommandLine();
  const std::string sweep_dir = exp::RunExperiment(config, run);
  std::printf("\n%s (%s, H = %d), %d seeds, %d iterations of >= %d steps\n", config.title.c_str(),
              config.env.c_str(), config.EffectiveHorizon(), o.seeds, config.iterations, config.batch);
  PrintSummaryTable(sweep_dir);
}

}  // namespace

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
  e->callback([expert] { exp::TrainExpert(*expert, CommandLine()); });

  // thor demos
  auto demos = std::make_shared<exp::DemosOptions>();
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
    exp::RecordDemos(*demos, CommandLine());
  });

  // thor oracle
  auto oracle = std::make_shared<exp::OracleOptions>();
  CLI::App* o = app.add_subcommand("oracle", "Fit the oracle V^e to demonstrations by TD learning (spec §6)");
  o->add_option("--demos", oracle->demos, "Demonstrations file (.h5)")->required();
  o->add_option("--out", oracle->out, "Oracle file to write (.json)")->required();
  o->add_option("--method", oracle->method, "td-schedule | td0 | mc")->capture_default_str();
  o->add_option("--gamma", oracle->gamma, "Discount of V^e (use the policy search's)")->capture_default_str();
  o->add_option("--seed", oracle->seed, "Seed of the split, init and minibatches")->capture_default_str();
  o->add_option("--holdout", oracle->holdout, "Share of episodes held out for the report")->capture_default_str();
  o->add_option("--set", oracle->set, "Fit config override key=value (repeatable), e.g. hidden=32");
  o->callback([oracle] { exp::FitOracleFile(*oracle, CommandLine()); });

  // thor pipeline
  auto pipe = std::make_shared<PipelineOptions>();
  CLI::App* p = app.add_subcommand("pipeline", "Expert -> demonstrations -> oracle -> THOR (k of spec §8) and TRPO-GAE");
  p->add_option("--task", pipe->task, "mountaincar | sr-cartpole | acrobot500 | acrobot200")->required();
  p->add_option("--seeds", pipe->seeds, "Seeds per configuration")->capture_default_str();
  p->add_option("--root", pipe->root, "Directory for every artifact")->capture_default_str();
  p->add_option("--iterations", pipe->iterations, "Policy-search iterations (default: the config's)")->check(kCount);
  p->add_option("--batch", pipe->batch, "Minimum steps per batch (default: the config's)")->check(kCount);
  p->add_option("--expert-iterations", pipe->expert_iterations, "Expert TRPO iterations (default: the config's)")->check(kCount);
  p->add_option("--jobs", pipe->jobs, "runs at once")->check(CLI::Range(1, 256))->capture_default_str();
  p->add_option("--method", pipe->method, "Oracle fit: td-schedule | td0 | mc (default: the config's)");
  p->add_option("--set", pipe->set, "Override for every THOR/TRPO-GAE run, key=value (repeatable)");
  p->callback([pipe] { RunPipeline(*pipe); });
}

}  // namespace thor::cli
