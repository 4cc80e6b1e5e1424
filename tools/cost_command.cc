// `thor cost`: what one iteration of each figure's task costs, per phase, precision and env-copy
// threading, against the bare MuJoCo stepping under it, and the core-hours of the figures at their
// seeds (exp/iteration_cost.h). Prints a line per setting as it is measured and the Markdown tables at
// the end; --out writes them as cost.md and every sample as cost.json.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "thor/core/build_info.h"
#include "thor/core/enum_names.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/json_config.h"
#include "thor/exp/iteration_cost.h"

namespace thor::cli {
namespace {

struct CostArgs {
  std::vector<std::string> figures;
  int warmup = 2, repeats = 5, k = 100, seeds = 0;
  std::vector<std::string> precisions{"float64", "float32"};
  std::string threading = "1x1,2x2";
  bool no_side_by_side = false;
  long long bare_steps = 20000;
  std::vector<std::string> sets, merge;
  std::string out, load;
};

void Write(const exp::CostReport& report, const std::string& out) {
  const std::string md = exp::CostReportMarkdown(report);
  std::printf("\n%s", md.c_str());
  if (out.empty()) return;
  MakeDirs(out);
  WriteFileAtomic(out + "/cost.md", md);
  WriteFileAtomic(out + "/cost.json", exp::CostReportJson(report).dump(2) + "\n");
  std::printf("wrote %s/cost.md and %s/cost.json\n", out.c_str(), out.c_str());
}

void RunCost(const CostArgs& a) {
  Require(a.figures.empty() != a.merge.empty(), "thor cost takes figures to measure or --merge files, not both");
  if (!a.merge.empty()) {
    std::vector<exp::CostReport> reports;
    for (const std::string& file : a.merge) reports.push_back(exp::CostReportFromJson(ReadJsonFile(file), file));
    Write(exp::MergeCostReports(reports), a.out);
    return;
  }
  exp::CostOptions options;
  options.horizon_k = a.k;
  options.warmup = a.warmup;
  options.repeats = a.repeats;
  options.precisions.clear();
  for (const std::string& p : a.precisions) options.precisions.push_back(ParseEnum<nn::Precision>(p));
  options.threading = exp::ParseThreading(a.threading);
  options.side_by_side = !a.no_side_by_side;
  options.bare_steps = a.bare_steps;
  options.overrides = ConfigOverrides<algos::PolicySearchConfig>::FromAssignments(a.sets, "--set");
  options.say = PrintLines();
  // every config is read (and every setting checked) before anything is timed
  exp::CostReport report;
  report.commit = GitCommit();
  report.command_line = CommandLine();
  report.load = a.load;
  report.warmup = a.warmup;
  report.repeats = a.repeats;
  for (const std::string& figure : a.figures) {
    report.configs.push_back(exp::ExperimentConfig::Load(ExperimentConfigPath(figure)));
    exp::CostSettings(report.configs.back(), options.horizon_k, options.precisions, options.threading, options.overrides);
  }
  report.seeds = a.seeds > 0 ? a.seeds : report.configs.front().seeds;
  for (const exp::ExperimentConfig& config : report.configs)
    report.experiments.push_back(exp::MeasureExperimentCost(config, options));
  Write(report, a.out);
}

}  // namespace

void AddCostCommands(CLI::App& app) {
  auto a = std::make_shared<CostArgs>();
  CLI::App* cost = app.add_subcommand(
      "cost", "Seconds per iteration of figures' tasks per phase (env, network, advantages, critic, policy), "
              "precision and threading, against bare MuJoCo stepping; core-hours of the figures");
  cost->add_option("figures", a->figures, "fig2a..fig2d, any configs/<name>.json, or config files");
  cost->add_option("--warmup", a->warmup, "iterations before timing")->check(CLI::Range(0, 1000));
  cost->add_option("--repeats", a->repeats, "timed iterations per setting (medians over them)")->check(kCount);
  cost->add_option("--k", a->k, "THOR's k, run with an untrained oracle of the fit's shape (k does not change "
                                "the cost)")->check(kCount);
  cost->add_option("--precision", a->precisions, "float64 and/or float32 (repeatable; default both)");
  cost->add_option("--threading", a->threading, "COPIESxTHREADS list: num_envs x num_threads per setting");
  cost->add_flag("--no-side-by-side", a->no_side_by_side, "skip two one-thread runs at once");
  cost->add_option("--bare-steps", a->bare_steps, "bare MuJoCo steps timed per task (0: skip)")->check(kNonNegative);
  cost->add_option("--seeds", a->seeds, "seeds of the core-hours (default: the first config's)")->check(kCount);
  cost->add_option("--set", a->sets, "key=value over every run config, e.g. timesteps_per_batch=2000 (repeatable)");
  cost->add_option("--out", a->out, "directory for cost.md and cost.json");
  cost->add_option("--merge", a->merge, "cost.json files of earlier runs to join into one report (repeatable)");
  cost->add_option("--load", a->load, "what else ran on the machine, recorded in cost.json");
  cost->callback([a] { RunCost(*a); });
}

}  // namespace thor::cli
