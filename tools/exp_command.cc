// `thor sweep`, `thor reproduce` (alias `thor pipeline`), `thor plot`, `thor report`: running an
// experiment's runs and turning them into figures.
#include <cstdio>
#include <cstdlib>

#include "commands.h"
#include "thor/core/comm.h"
#include "thor/core/data_files.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/json_config.h"
#include "thor/report/claims.h"
#include "thor/report/curves.h"
#include "thor/exp/experiment_config.h"
#include "thor/report/expert_check.h"
#include "thor/report/form_decision.h"
#include "thor/exp/oracle_pipeline.h"
#include "thor/report/plot.h"
#include "thor/exp/sweep.h"
#include "thor/report/sweep_comparison.h"
#include "thor/report/sweep_status.h"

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
  const std::string report = report::WriteReport(sweep_dir);
  std::printf("\n%s (%s, H = %d), %d seeds, %d iterations of >= %d steps\n", config.title.c_str(),
              config.env.c_str(), config.EffectiveHorizon(), run.seeds, config.iterations, config.batch);
  PrintSummaryTable(sweep_dir);
  std::printf("\nfigure: %s (and %s)\nreport: %s\n", paths.png.c_str(), paths.svg.c_str(), report.c_str());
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

// `thor claims DIR...`: the paper's claims decided on each sweep, and how many sweeps each holds on.
void RunClaims(const std::vector<std::string>& dirs) {
  std::vector<int> holds, fails, undecided;
  std::vector<std::string> ids;
  for (const std::string& dir : dirs) {
    const std::vector<report::Claim> claims = report::EvaluateClaims(report::SummarizeSweep(exp::SweepDirOf(dir)));
    std::printf("%s\n", dir.c_str());
    if (holds.empty()) {
      holds.assign(claims.size(), 0);
      fails.assign(claims.size(), 0);
      undecided.assign(claims.size(), 0);
      for (const report::Claim& c : claims) ids.push_back(c.statement);
    }
    for (size_t i = 0; i < claims.size(); ++i) {
      const report::Claim& c = claims[i];
      if (!c.applicable) continue;
      ++(!c.decided ? undecided[i] : c.holds ? holds[i] : fails[i]);
      std::printf("  %-34s %s\n", report::Verdict(c).c_str(), c.statement.c_str());
      if (!c.decided) std::printf("      because %s\n", c.undecided_why.c_str());
      std::printf("      %s\n", c.evidence.c_str());
    }
  }
  std::printf("\nover %zu sweeps:\n", dirs.size());
  for (size_t i = 0; i < holds.size(); ++i)
    std::printf("  holds in %d, does not hold in %d, cannot be decided in %d: %s\n", holds[i], fails[i], undecided[i],
                ids[i].c_str());
}

// `thor experts DIR...`: the expert rule on each figure's expert, as a table; exit 1 when one fails.
void RunExperts(const std::vector<std::string>& dirs, const std::string& baselines, const std::string& out) {
  std::vector<report::ExpertCheck> checks;
  for (const std::string& dir : dirs) checks.push_back(report::CheckExpert(dir, baselines));
  const std::string md = report::ExpertTableMarkdown(checks);
  std::printf("%s", md.c_str());
  if (!out.empty()) {
    WriteFileAtomic(out, md);
    std::printf("\nwrote %s\n", out.c_str());
  }
  int failing = 0;
  for (const report::ExpertCheck& c : checks) failing += c.passes ? 0 : 1;
  if (failing > 0) {
    std::printf("%d of %zu experts do not pass the expert rule\n", failing, checks.size());
    std::exit(1);
  }
}

// `thor compare-forms A B`: which oracle form the task's figure uses, from its sweeps with both.
void RunCompareForms(const std::vector<std::string>& dirs, const std::string& json_path) {
  const report::FormDecision d = report::DecideOracleForm(report::LoadFormSweep(dirs[0]), report::LoadFormSweep(dirs[1]));
  const std::string md = report::FormDecisionMarkdown(d);
  const std::string json = report::FormDecisionToJson(d).dump(2) + "\n";
  // both sweeps' reports show the table that decided between them
  for (const std::string& dir : {d.time_dir, d.stationary_dir}) {
    WriteFileAtomic(dir + "/sweep/oracle_form.md", md);
    WriteFileAtomic(dir + "/sweep/oracle_form.json", json);
    report::WriteReport(dir + "/sweep");
  }
  if (!json_path.empty()) WriteFileAtomic(json_path, json);
  std::printf("%s\nwrote oracle_form.md and oracle_form.json into %s/sweep and %s/sweep, and their reports\n",
              md.c_str(), d.time_dir.c_str(), d.stationary_dir.c_str());
}

// `thor compare-sweeps A B`: whether two sweeps of one experiment that differ in some settings learn alike.
void RunCompareSweeps(const std::vector<std::string>& dirs, double alpha, const std::string& out) {
  const report::SweepComparison c = report::CompareSweeps(report::LoadSweepSide(dirs[0]), report::LoadSweepSide(dirs[1]), alpha);
  const std::string md = report::SweepComparisonMarkdown(c);
  std::printf("%s", md.c_str());
  if (out.empty()) return;
  const std::string stem = out.ends_with(".md") ? out.substr(0, out.size() - 3) : out;
  WriteFileAtomic(stem + ".md", md);
  WriteFileAtomic(stem + ".json", report::SweepComparisonToJson(c).dump(2) + "\n");
  std::printf("\nwrote %s.md and %s.json\n", stem.c_str(), stem.c_str());
}

}  // namespace

std::string ExperimentConfigPath(const std::string& figure) {
  const bool is_file = figure.find('/') != std::string::npos || figure.ends_with(".json");
  return is_file ? figure : FindDataFile("THOR_CONFIG_DIR", "configs", figure + ".json", "experiment config");
}

void PrintSummaryTable(const std::string& sweep_dir) {
  int missing = 0;
  const std::vector<report::GroupSummary> groups = report::SummarizeSweep(sweep_dir, &missing);
  std::printf("%-34s %5s %24s %24s\n", "configuration", "seeds", "final reward (mean±std)", "AUC (mean±std)");
  for (const report::GroupSummary& s : groups) {
    if (s.runs == 0) {
      std::printf("%-34s %5d %24s %24s\n", s.legend.c_str(), 0, "-", "-");
      continue;
    }
    std::printf("%-34s %5d %14.2f ± %-7.2f %14.2f ± %-7.2f\n", s.legend.c_str(), s.runs, s.final_mean,
                s.final_std, s.auc_mean, s.auc_std);
  }
  if (missing > 0) std::printf("(%d planned runs not finished)\n", missing);
  int diverged = 0;
  for (const report::GroupSummary& s : groups) diverged += s.diverged;
  if (diverged > 0) std::printf("(%d runs diverged: counted, not averaged)\n", diverged);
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

  auto dir = std::make_shared<std::string>();
  CLI::App* plot = app.add_subcommand("plot", "Plot a sweep's learning curves (PNG and SVG)");
  plot->add_option("sweep_dir", *dir, "sweep directory")->required();
  plot->callback([dir] {
    const report::FigurePaths paths = report::PlotSweep(*dir);
    std::printf("wrote %s and %s\n", paths.png.c_str(), paths.svg.c_str());
  });

  auto claim_dirs = std::make_shared<std::vector<std::string>>();
  CLI::App* claims = app.add_subcommand("claims", "Decide the paper's claims on one or more sweeps (e.g. one figure at several seed offsets)");
  claims->add_option("dirs", *claim_dirs, "sweep directories or `thor reproduce` output directories")->required();
  claims->callback([claim_dirs] { RunClaims(*claim_dirs); });

  auto expert_dirs = std::make_shared<std::vector<std::string>>();
  auto expert_out = std::make_shared<std::string>();
  CLI::App* experts = app.add_subcommand(
      "experts", "Check the expert rule on figures' results: plateaued, and at least as good as the baseline");
  experts->add_option("dirs", *expert_dirs, "`thor reproduce` output directories (e.g. docs/results/fig2d)")
      ->required()
      ->check(CLI::ExistingDirectory);
  auto expert_baselines = std::make_shared<std::string>();
  experts->add_option("--baselines-from", *expert_baselines,
                      "judge against the baselines of this results directory's sweep (e.g. a new expert against the "
                      "figure's committed TRPO-GAE)")
      ->check(CLI::ExistingDirectory);
  experts->add_option("--out", *expert_out, "also write the table (Markdown) here");
  experts->callback([expert_dirs, expert_baselines, expert_out] {
    RunExperts(*expert_dirs, *expert_baselines, *expert_out);
  });

  auto form_dirs = std::make_shared<std::vector<std::string>>();
  auto form_json = std::make_shared<std::string>();
  CLI::App* forms = app.add_subcommand(
      "compare-forms", "Choose a task's oracle form from its THOR sweeps with the time-input and the stationary oracle");
  forms->add_option("dirs", *form_dirs, "the two `thor reproduce` output directories (e.g. docs/results/fig1d docs/results/fig1d-time)")
      ->required()
      ->expected(2)
      ->check(CLI::ExistingDirectory);
  forms->add_option("--json", *form_json, "also write the decision as JSON here");
  forms->callback([form_dirs, form_json] { RunCompareForms(*form_dirs, *form_json); });

  auto compare_dirs = std::make_shared<std::vector<std::string>>();
  auto compare_alpha = std::make_shared<double>(0.05);
  auto compare_out = std::make_shared<std::string>();
  CLI::App* compare = app.add_subcommand(
      "compare-sweeps",
      "Whether two sweeps of one experiment that differ in some settings (e.g. precision) learn alike: paired "
      "t-tests per configuration on final reward and area, Holm-corrected");
  compare->add_option("dirs", *compare_dirs, "two sweep directories or `thor reproduce` output directories (A B)")
      ->required()
      ->expected(2)
      ->check(CLI::ExistingDirectory);
  compare->add_option("--alpha", *compare_alpha, "family-wise false-alarm rate of \"differs\"")
      ->check(CLI::Range(0.0, 1.0).description("in (0, 1)"));
  compare->add_option("--out", *compare_out, "also write the table to OUT.md and OUT.json");
  compare->callback([compare_dirs, compare_alpha, compare_out] {
    RunCompareSweeps(*compare_dirs, *compare_alpha, *compare_out);
  });

  auto status_dirs = std::make_shared<std::vector<std::string>>();
  auto status_json = std::make_shared<bool>(false);
  CLI::App* status = app.add_subcommand(
      "status", "Where sweeps stand, from their directories alone: seeds finished, interrupted and not started per "
                "configuration, the commits and vector ISAs of the finished runs, the time left");
  status->add_option("dirs", *status_dirs, "sweep directories or `thor reproduce` output directories")
      ->required()
      ->check(CLI::ExistingDirectory);
  status->add_flag("--json", *status_json, "one JSON array, one object per directory");
  status->callback([status_dirs, status_json] {
    Json all = Json::array();
    for (const std::string& status_dir : *status_dirs) {
      const report::SweepStatus s = report::ReadSweepStatus(status_dir);
      if (*status_json)
        all.push_back(report::SweepStatusToJson(s));
      else
        std::printf("%s", report::SweepStatusText(s).c_str());
    }
    if (*status_json) std::printf("%s\n", all.dump(2).c_str());
  });

  auto report_dir = std::make_shared<std::string>();
  CLI::App* report = app.add_subcommand("report", "Write a sweep's Markdown report (figure and table)");
  report->add_option("sweep_dir", *report_dir, "sweep directory")->required();
  report->callback([report_dir] {
    report::PlotSweep(*report_dir);
    const std::string path = report::WriteReport(*report_dir);
    PrintSummaryTable(*report_dir);
    std::printf("wrote %s\n", path.c_str());
  });
}

}  // namespace thor::cli
