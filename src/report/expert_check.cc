#include "thor/report/expert_check.h"

#include <cmath>

#include "thor/algos/policy_search.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/format.h"
#include "thor/core/json_config.h"
#include "thor/data/demonstrations.h"
#include "thor/exp/oracle_discounts.h"
#include "thor/exp/oracle_pipeline.h"
#include "thor/exp/sweep.h"
#include "thor/report/curves.h"

namespace thor::report {
namespace {

// The share of the expert's demonstration episodes that succeeded on the sparse task (whose return is
// 1 on the step that reaches H without failure, else 0): from the episodes when the demonstrations
// are on this machine; otherwise from the oracle's record of them, which holds only the count of
// episodes and of their states, so that it tells the rate only when every episode ran all H steps
// (NaN when it cannot tell).
double SparseSuccessRate(const std::string& oracle_dir, int horizon) {
  const std::string demos = oracle_dir + "/demos.h5";
  if (FileExists(demos)) {
    const data::Demonstrations d = data::LoadDemonstrations(demos);
    if (d.episodes.empty()) return std::nan("");
    // the expert's episodes from a reset, run to their end: coverage episodes (exp/coverage_demos.h)
    // start where a perturbed expert went, or are cut before H, and say nothing of its success
    double successes = 0, episodes = 0;
    for (const data::Episode& e : d.episodes) {
      if (e.time_steps.front() != 0 || !e.Finished(d.info.horizon)) continue;
      successes += e.rewards.sum();
      ++episodes;
    }
    return episodes > 0 ? successes / episodes : std::nan("");
  }
  const std::string oracle = exp::OracleFileOfSweep(oracle_dir, oracle_dir + "/../sweep");
  if (!FileExists(oracle)) return std::nan("");
  const Json a = exp::OracleAccuracySummary(oracle);
  const double episodes = a.value("train episodes", 0.0) + a.value("held-out episodes", 0.0);
  const double states = a.value("train states", 0.0) + a.value("held-out states", 0.0);
  return episodes > 0 && states == episodes * horizon ? 1.0 : std::nan("");
}

}  // namespace

ExpertCheck CheckExpert(const std::string& dir, const std::string& baselines_dir) {
  ExpertCheck c;
  c.dir = dir;
  const std::string expert_dir = dir + "/oracle/expert";
  const algos::PolicySearchConfig expert = algos::ReadRunConfigFile(expert_dir + "/config.json").config;
  c.expert_env = expert.env;
  c.horizon = expert.horizon;
  const Curve curve = LoadCurve(expert_dir + "/progress.csv");
  c.iterations = int(curve.reward.size());
  c.expert_final = FinalReward(curve);
  exp::ExpertOptions o;
  o.env = expert.env;
  o.horizon = expert.horizon;
  o.discount = expert.discount;
  o.gae_lambda = expert.gae_lambda;
  // the rule the expert was trained with, when its stamp records one
  const std::string stamp = dir + "/oracle/expert.stamp.json";
  if (FileExists(stamp)) {
    const Json j = ReadJsonFile(stamp);
    if (j.contains("until_plateau")) o.plateau.window = j["until_plateau"].value("window", o.plateau.window);
  }
  c.plateau = exp::CheckPlateau(curve.reward, exp::ExpertPlateauRule(o));

  const std::string sweep = (baselines_dir.empty() ? dir : baselines_dir) + "/sweep";
  if (FileExists(sweep + "/sweep.json")) {
    Json config;
    exp::ReadPlan(sweep, &config);
    c.task = config.value("env", std::string());
    for (const GroupSummary& g : SummarizeSweep(sweep)) {
      if (g.thor || g.runs == 0) continue;
      ++c.baselines;
      if (c.baseline.empty() || g.final_mean > c.baseline_final) {
        c.baseline = g.legend;
        c.baseline_final = g.final_mean;
        c.baseline_seeds = g.runs;
      }
    }
  }
  c.sparse = !c.task.empty() && c.task != c.expert_env;
  c.success = c.sparse ? SparseSuccessRate(dir + "/oracle", c.horizon) : std::nan("");

  std::vector<std::string> fails;
  if (!c.plateau.plateaued) fails.push_back(Str("not plateaued (", c.plateau.why, ")"));
  if (c.sparse) {
    if (std::isnan(c.success))
      fails.push_back(Str("success rate on ", c.task, " unknown (no demonstrations on this machine, and not every "
                          "recorded episode ran H steps)"));
    else if (!(c.success >= kMinSparseSuccess))
      fails.push_back(Str("success rate on ", c.task, " ", FormatFixed(c.success, 3), " below ", FormatShort(kMinSparseSuccess, 3)));
    if (c.baselines > 0 && !std::isnan(c.success) && !(c.success >= c.baseline_final))
      fails.push_back(Str("success rate ", FormatFixed(c.success, 3), " below ", c.baseline, "'s ",
                          FormatFixed(c.baseline_final, 3)));
  } else if (c.baselines > 0 && !(c.expert_final >= c.baseline_final)) {
    fails.push_back(Str("final ", FormatShort(c.expert_final, 5), " below ", c.baseline, "'s ",
                        FormatShort(c.baseline_final, 5)));
  }
  if (c.baselines == 0) fails.push_back("no baseline in the sweep to compare with");
  c.passes = fails.empty();
  for (const std::string& f : fails) c.why += Str(c.why.empty() ? "" : "; ", f);
  return c;
}

std::string ExpertTableMarkdown(const std::vector<ExpertCheck>& checks) {
  std::string md =
      "| results | task | expert trained on (H) | iterations | expert's final | success on the task | baseline's final "
      "(seeds) | plateau at the end | passes |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const ExpertCheck& c : checks) {
    const std::string plateau =
        c.plateau.enough ? Str(c.plateau.plateaued ? "yes" : "no", ": gain ", FormatShort(c.plateau.gain, 4), " ± ",
                               FormatShort(c.plateau.gain_se, 3), " over the last 2 windows of ", c.plateau.window)
                         : Str("no: ", c.plateau.why);
    md += Str("| ", c.dir, " | ", c.task.empty() ? "–" : c.task, " | ", c.expert_env, " (", c.horizon, ") | ",
              c.iterations, " | ", FormatShort(c.expert_final, 5), " | ",
              c.sparse ? FormatFixed(c.success, 3) : std::string("–"), " | ",
              c.baselines > 0 ? Str(FormatShort(c.baseline_final, 5), " (", c.baseline_seeds, ")") : std::string("–"),
              " | ", plateau, " | ", c.passes ? "yes" : Str("**no**: ", c.why), " |\n");
  }
  return md;
}

ExpertTable CheckExperts(const std::vector<std::string>& dirs, const std::string& baselines_dir) {
  ExpertTable table;
  for (const std::string& dir : dirs) table.checks.push_back(CheckExpert(dir, baselines_dir));
  table.markdown = ExpertTableMarkdown(table.checks);
  for (const ExpertCheck& c : table.checks) table.failing += c.passes ? 0 : 1;
  return table;
}

}  // namespace thor::report
