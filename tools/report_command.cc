// `thor plot`, `thor report`, `thor claims`, `thor experts`, `thor compare-forms`, `thor compare-sweeps`, `thor grid`,
// `thor status`: the figures, reports, claims and checks made from what experiments wrote (include/thor/report/).
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "thor/core/file_io.h"
#include "thor/core/json_config.h"
#include "thor/report/claims.h"
#include "thor/report/curves.h"
#include "thor/report/expert_check.h"
#include "thor/report/form_decision.h"
#include "thor/report/plot.h"
#include "thor/report/setting_grid.h"
#include "thor/report/sweep_comparison.h"
#include "thor/report/sweep_status.h"

namespace thor::cli {
namespace {

// `thor experts DIR...`: the expert rule on each figure's expert, as a table; exit 1 when one fails.
void RunExperts(const std::vector<std::string>& dirs, const std::string& baselines, const std::string& out) {
  const report::ExpertTable table = report::CheckExperts(dirs, baselines);
  std::printf("%s", table.markdown.c_str());
  if (!out.empty()) {
    WriteFileAtomic(out, table.markdown);
    std::printf("\nwrote %s\n", out.c_str());
  }
  if (table.failing > 0) {
    std::printf("%d of %zu experts do not pass the expert rule\n", table.failing, table.checks.size());
    std::exit(1);
  }
}

// `thor compare-forms A B`: which oracle form the task's figure uses, from its sweeps with both.
void RunCompareForms(const std::vector<std::string>& dirs, const std::string& json_path) {
  const report::FormDecision d = report::RecordOracleFormDecision(dirs[0], dirs[1], json_path);
  std::printf("%s\nwrote oracle_form.md and oracle_form.json into %s/sweep and %s/sweep, and their reports\n",
              report::FormDecisionMarkdown(d).c_str(), d.time_dir.c_str(), d.stationary_dir.c_str());
}

// `thor compare-sweeps A B`: whether two sweeps of one experiment that differ in some settings learn alike.
void RunCompareSweeps(const std::vector<std::string>& dirs, double alpha, const std::string& out) {
  const report::SweepComparison c =
      report::CompareSweeps(report::LoadSweepSide(dirs[0]), report::LoadSweepSide(dirs[1]), alpha);
  std::printf("%s", report::SweepComparisonMarkdown(c).c_str());
  if (out.empty()) return;
  const std::string stem = report::WriteSweepComparison(c, out);
  std::printf("\nwrote %s.md and %s.json\n", stem.c_str(), stem.c_str());
}

// `thor grid DIR...`: each configuration's best cell of a grid of settings, by its area under the curve.
void RunGrid(const std::vector<std::string>& dirs, const std::string& out) {
  std::vector<report::SweepSide> cells;
  for (const std::string& d : dirs) cells.push_back(report::LoadSweepSide(d));
  const report::SettingGrid grid = report::BuildSettingGrid(cells);
  std::printf("%s", report::SettingGridMarkdown(grid).c_str());
  if (out.empty()) return;
  const std::string stem = report::WriteSettingGrid(grid, out);
  std::printf("\nwrote %s.md and %s.json\n", stem.c_str(), stem.c_str());
}

}  // namespace

void AddReportCommands(CLI::App& app) {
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
  claims->callback([claim_dirs] {
    std::printf("%s", report::ClaimsOverSweepsText(report::DecideClaimsOverSweeps(*claim_dirs)).c_str());
  });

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

  auto grid_dirs = std::make_shared<std::vector<std::string>>();
  auto grid_out = std::make_shared<std::string>();
  CLI::App* grid = app.add_subcommand(
      "grid", "Each configuration's best cell of a grid of settings (one sweep per cell, the same seeds), by its "
              "mean area under the curve, never a cell where all its runs are frozen");
  grid->add_option("dirs", *grid_dirs, "two or more sweep directories or `thor reproduce` output directories")
      ->required()
      ->check(CLI::ExistingDirectory);
  grid->add_option("--out", *grid_out, "also write the table to OUT.md and OUT.json");
  grid->callback([grid_dirs, grid_out] { RunGrid(*grid_dirs, *grid_out); });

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
    std::printf("%s", report::SummaryTableText(*report_dir).c_str());
    std::printf("wrote %s\n", path.c_str());
  });
}

}  // namespace thor::cli
