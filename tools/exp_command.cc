// `thor sweep`, `thor reproduce` (alias `thor pipeline`): running an experiment's runs (the reports
// made from them: tools/report_command.cc).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "thor/core/comm.h"
#include "thor/core/data_files.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/json_config.h"
#include "thor/exp/experiment_config.h"
#include "thor/exp/oracle_pipeline.h"
#include "thor/exp/sweep.h"
#include "thor/report/curves.h"
#include "thor/report/plot.h"

namespace thor::cli {
namespace {

// Under mpirun or srun `--jobs` counts the runs at once on each rank, 1 unless given.
int JobsPerRank(int jobs, bool given, const Comm& comm) { return comm.size() > 1 && !given ? 1 : jobs; }

// Rank 0 speaks for a job over several ranks.
MessageSink SinkOf(const Comm& comm) { return comm.rank() == 0 ? PrintLines() : MessageSink(); }

struct SweepArgs {
  std::string config;
  int seeds = 0;
  int jobs = 2;
  bool jobs_given = false;
  std::string out;
  std::string oracle;
  bool quick = false;
};

void RunSweepCommand(const SweepArgs& args) {
  exp::ExperimentConfig config = exp::ExperimentConfig::Load(args.config);
  if (args.quick) config = config.Quick();
  const int seeds = args.seeds > 0 ? args.seeds : config.seeds;
  const std::string out = !args.out.empty() ? args.out
                                            : Str("sweeps/", config.figure.empty() ? "sweep" : config.figure,
                                                  args.quick ? "-quick" : "");
  Comm& comm = WorldComm();
  exp::SweepOptions options;
  options.jobs = JobsPerRank(args.jobs, args.jobs_given, comm);
  options.show_progress = comm.rank() == 0;
  options.comm = &comm;
  exp::ExecuteSweep(config, out, args.oracle, seeds, options, SinkOf(comm));
}

// `thor reproduce` and its older name `thor pipeline --task`: one figure's whole chain.
struct ReproduceArgs {
  std::string figure;  // a config name (configs/<figure>.json) or a file
  std::string task;    // `thor pipeline --task`: mountaincar | sr-cartpole | acrobot500 | acrobot200
  int seeds = 0;
  int jobs = 2;
  bool jobs_given = false;
  std::string out;
  bool quick = false;
  int iterations = 0;         // 0: the config's
  int batch = 0;              // 0: the config's
  int expert_iterations = 0;  // 0: the config's
  std::string method;         // "": the config's
  int seed_offset = 0;        // moves every seed (expert and runs)
  std::vector<std::string> set;
  bool oracle_only = false;   // expert, demonstrations and oracle; no sweep
};

// `thor pipeline --task` names the paper's figure config of the task.
const char* FigureOfTask(const std::string& task) {
  if (task == "mountaincar") return "fig1a";
  if (task == "sr-cartpole") return "fig1b";
  if (task == "acrobot500") return "fig1c";
  if (task == "acrobot200") return "fig1d";
  throw Error(Str("unknown task '", task, "' (expected mountaincar, sr-cartpole, acrobot500 or acrobot200)"));
}

// The whole chain of one figure: expert, demonstrations, oracle, sweep, plot, report.
void RunReproduce(const ReproduceArgs& args) {
  const std::string figure = args.task.empty() ? args.figure : FigureOfTask(args.task);
  const std::string path = ExperimentConfigPath(figure);
  exp::ExperimentConfig config = exp::ExperimentConfig::Load(path);
  if (args.quick) config = config.Quick();
  if (args.iterations > 0 || args.batch > 0 || args.expert_iterations > 0 || !args.method.empty() ||
      !args.set.empty()) {
    Json j = config.ToJson();
    if (args.iterations > 0) j["iterations"] = args.iterations;
    if (args.batch > 0) j["batch"] = args.batch;
    if (args.expert_iterations > 0) j["oracle"]["expert_iterations"] = args.expert_iterations;
    if (!args.method.empty()) j["oracle"]["method"] = args.method;
    for (const std::string& assignment : args.set) ApplyOverride(&j["train"], assignment);
    config = exp::ExperimentConfig::FromJson(j, path + " (with the command's overrides)");
  }
  config = config.WithSeedOffset(args.seed_offset);
  Comm& comm = WorldComm();
  exp::ExperimentRunOptions run;
  run.dir = !args.out.empty() ? args.out
                              : Str("results/", config.figure, args.quick ? "-quick" : "",
                                    args.seed_offset > 0 ? Str("-offset", args.seed_offset) : "");
  run.seeds = args.seeds > 0 ? args.seeds : config.seeds;
  run.jobs = JobsPerRank(args.jobs, args.jobs_given, comm);
  run.command_line = CommandLine();
  run.say = SinkOf(comm);
  run.show_progress = comm.rank() == 0;
  run.comm = &comm;
  if (args.oracle_only) {
    if (comm.rank() != 0) return;  // the oracle is made on one rank
    const std::string oracle = exp::PrepareOracle(config, run.dir + "/oracle", run.command_line, run.say);
    std::printf("\noracle: %s\n", oracle.c_str());
    return;
  }
  const std::string sweep_dir = exp::RunExperiment(config, run);
  if (comm.rank() != 0) return;  // the figure and the report are written once
  const report::FigurePaths paths = report::PlotSweep(sweep_dir);
  const std::string report_path = report::WriteReport(sweep_dir);
  std::printf("\n%s (%s, H = %d), %d seeds, %d iterations of >= %d steps\n", config.title.c_str(),
              config.env.c_str(), config.EffectiveHorizon(), run.seeds, config.iterations, config.batch);
  std::printf("%s", report::SummaryTableText(sweep_dir).c_str());
  std::printf("\nfigure: %s (and %s)\nreport: %s\n", paths.png.c_str(), paths.svg.c_str(), report_path.c_str());
}

// The options `thor reproduce` and `thor pipeline` share.
void AddReproduceOptions(CLI::App* app, ReproduceArgs* args) {
  app->add_option("--seeds", args->seeds, "seeds per configuration (default: the config's)")->check(kCount);
  app->add_option("--jobs", args->jobs, "runs at once (per rank under mpirun: default 1)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str()
      ->each([args](const std::string&) { args->jobs_given = true; });
  app->add_option("--iterations", args->iterations, "policy-search iterations (default: the config's)")->check(kCount);
  app->add_option("--batch", args->batch, "minimum steps per batch (default: the config's)")->check(kCount);
  app->add_option("--expert-iterations", args->expert_iterations, "expert TRPO iterations (default: the config's)")
      ->check(kCount);
  app->add_option("--method", args->method, "oracle fit: td-schedule | td0 | mc (default: the config's)");
  app->add_option("--set", args->set, "training setting of every run, key=value (repeatable)");
  app->add_option("--seed-offset", args->seed_offset, "add this to every seed: the expert's and the runs'")
      ->check(CLI::NonNegativeNumber);
  app->add_flag("--quick", args->quick, "the config's small version");
  app->add_flag("--oracle-only", args->oracle_only,
                "make the expert, its demonstrations and the oracle (resumably), then stop before the sweep");
}

}  // namespace

std::string ExperimentConfigPath(const std::string& figure) {
  const bool is_file = figure.find('/') != std::string::npos || figure.ends_with(".json");
  return is_file ? figure : FindDataFile("THOR_CONFIG_DIR", "configs", figure + ".json", "experiment config");
}

void AddExperimentCommands(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* sweep = app.add_subcommand("sweep", "Run every (configuration, seed) of an experiment config, resumably");
  sweep->add_option("config", args->config, "experiment config (configs/fig*.json)")->required()->check(CLI::ExistingFile);
  sweep->add_option("--seeds", args->seeds, "number of seeds (default: the config's)")->check(kCount);
  sweep->add_option("--jobs", args->jobs, "runs at once (per rank under mpirun: default 1)")
      ->check(CLI::Range(1, 256))
      ->each([args](const std::string&) { args->jobs_given = true; });
  sweep->add_option("--out", args->out, "sweep directory (default sweeps/<figure>)");
  sweep->add_option("--oracle", args->oracle, "oracle file for the THOR runs");
  sweep->add_flag("--quick", args->quick, "apply the config's `quick` overrides");
  sweep->callback([args] { RunSweepCommand(*args); });

  auto repro = std::make_shared<ReproduceArgs>();
  CLI::App* reproduce = app.add_subcommand(
      "reproduce", "Reproduce a figure of the paper: expert, demonstrations, oracle, sweep, plot, report");
  reproduce->add_option("figure", repro->figure, "fig1a..fig1d (their other oracle form: fig1a-time, fig1b-stationary, fig1c-time, fig1d-time), fig2a..fig2d (fig2a-stationary, fig2c-stationary), or a config file")->required();
  reproduce->add_option("--out", repro->out, "output directory (default results/<figure>[-quick])");
  AddReproduceOptions(reproduce, repro.get());
  reproduce->callback([repro] { RunReproduce(*repro); });

  // the older name of reproduce, by task: artifacts under <root>/<task>
  auto pipe = std::make_shared<ReproduceArgs>();
  auto root = std::make_shared<std::string>("runs/pipeline");
  pipe->seeds = 5;
  CLI::App* pipeline = app.add_subcommand("pipeline", "`thor reproduce` by task name (Figure 1's tasks)");
  pipeline->add_option("--task", pipe->task, "mountaincar | sr-cartpole | acrobot500 | acrobot200")->required();
  pipeline->add_option("--root", *root, "directory for every artifact")->capture_default_str();
  AddReproduceOptions(pipeline, pipe.get());
  pipeline->callback([pipe, root] {
    ReproduceArgs run = *pipe;
    run.out = *root + "/" + run.task;
    RunReproduce(run);
  });
}

}  // namespace thor::cli
