// `thor sweep`, `thor plot`, `thor report`: running an experiment's runs and turning them into figures.
#include <cstdio>

#include "commands.h"
#include "thor/core/data_files.h"
#include "thor/exp/curves.h"
#include "thor/exp/experiment_config.h"
#include "thor/exp/oracle_pipeline.h"
#include "thor/exp/plot.h"
#include "thor/exp/sweep.h"

namespace thor::cli {
namespace {

struct SweepArgs {
  std::string config;
  int seeds = 0;
  int jobs = 2;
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
  exp::ExecuteSweep(config, out, args.oracle, seeds, args.jobs);
}

struct ReproduceArgs {
  std::string figure;
  int seeds = 0;
  int jobs = 2;
  std::string out;
  bool quick = false;
};

// The whole chain of one figure: expert, demonstrations, oracle, sweep, plot, report.
void RunReproduce(const ReproduceArgs& args) {
  const bool is_file = args.figure.find('/') != std::string::npos || args.figure.ends_with(".json");
  const std::string path = is_file ? args.figure
                                   : FindDataFile("THOR_CONFIG_DIR", "configs", args.figure + ".json",
                                                  "experiment config");
  exp::ExperimentConfig config = exp::ExperimentConfig::Load(path);
  if (args.quick) config = config.Quick();
  exp::ExperimentRunOptions run;
  run.dir = !args.out.empty() ? args.out : Str("results/", config.figure, args.quick ? "-quick" : "");
  run.seeds = args.seeds > 0 ? args.seeds : config.seeds;
  run.jobs = args.jobs;
  run.command_line = CommandLine();
  const std::string sweep_dir = exp::RunExperiment(config, run);
  const exp::FigurePaths figure = exp::PlotSweep(sweep_dir);
  const std::string report = exp::WriteReport(sweep_dir);
  std::printf("\n");
  PrintSummaryTable(sweep_dir);
  std::printf("\nfigure: %s (and %s)\nreport: %s\n", figure.png.c_str(), figure.svg.c_str(), report.c_str());
}

}  // namespace

void PrintSummaryTable(const std::string& sweep_dir) {
  int missing = 0;
  const std::vector<exp::GroupSummary> groups = exp::SummarizeSweep(sweep_dir, &missing);
  std::printf("%-34s %5s %24s %24s\n", "configuration", "seeds", "final reward (mean±std)", "AUC (mean±std)");
  for (const exp::GroupSummary& s : groups) {
    if (s.runs == 0) {
      std::printf("%-34s %5d %24s %24s\n", s.legend.c_str(), 0, "-", "-");
      continue;
    }
    std::printf("%-34s %5d %14.2f ± %-7.2f %14.2f ± %-7.2f\n", s.legend.c_str(), s.runs, s.final_mean,
                s.final_std, s.auc_mean, s.auc_std);
  }
  if (missing > 0) std::printf("(%d planned runs not finished)\n", missing);
}

void AddExperimentCommands(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* sweep = app.add_subcommand("sweep", "Run every (configuration, seed) of an experiment config, resumably");
  sweep->add_option("config", args->config, "experiment config (configs/fig*.json)")->required()->check(CLI::ExistingFile);
  sweep->add_option("--seeds", args->seeds, "number of seeds (default: the config's)")->check(kCount);
  sweep->add_option("--jobs", args->jobs, "runs at once")->check(CLI::Range(1, 256));
  sweep->add_option("--out", args->out, "sweep directory (default sweeps/<figure>)");
  sweep->add_option("--oracle", args->oracle, "oracle file for the THOR runs");
  sweep->add_flag("--quick", args->quick, "apply the config's `quick` overrides");
  sweep->callback([args] { RunSweepCommand(*args); });

  auto repro = std::make_shared<ReproduceArgs>();
  CLI::App* reproduce = app.add_subcommand(
      "reproduce", "Reproduce a figure of the paper: expert, demonstrations, oracle, sweep, plot, report");
  reproduce->add_option("figure", repro->figure, "fig1a..fig1d, fig1c-stationary, fig1d-stationary, fig2a..fig2d, or a config file")->required();
  reproduce->add_option("--seeds", repro->seeds, "seeds per configuration (default: the config's, 25)")->check(kCount);
  reproduce->add_option("--jobs", repro->jobs, "runs at once")->check(CLI::Range(1, 256))->capture_default_str();
  reproduce->add_option("--out", repro->out, "output directory (default results/<figure>[-quick])");
  reproduce->add_flag("--quick", repro->quick, "the config's small version (about ten minutes on two cores)");
  reproduce->callback([repro] { RunReproduce(*repro); });

  auto dir = std::make_shared<std::string>();
  CLI::App* plot = app.add_subcommand("plot", "Plot a sweep's learning curves (PNG and SVG)");
  plot->add_option("sweep_dir", *dir, "sweep directory")->required();
  plot->callback([dir] {
    const exp::FigurePaths paths = exp::PlotSweep(*dir);
    std::printf("wrote %s and %s\n", paths.png.c_str(), paths.svg.c_str());
  });

  auto report_dir = std::make_shared<std::string>();
  CLI::App* report = app.add_subcommand("report", "Write a sweep's Markdown report (figure and table)");
  report->add_option("sweep_dir", *report_dir, "sweep directory")->required();
  report->callback([report_dir] {
    exp::PlotSweep(*report_dir);
    const std::string path = exp::WriteReport(*report_dir);
    PrintSummaryTable(*report_dir);
    std::printf("wrote %s\n", path.c_str());
  });
}

}  // namespace thor::cli
