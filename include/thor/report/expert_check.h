// The expert rule, checked on a figure's results: an expert must have converged (its curve plateaued
// by exp/plateau.h at the end of its training) and end at least as good as the figure's baseline ends.
// On a sparse task, whose expert trains on the dense twin, "as good" is its success rate on the sparse
// task (the share of its demonstration episodes there that succeeded, as recorded on that task): at least
// kMinSparseSuccess and at least the best baseline's final success rate. An expert that fails the
// rule gives an oracle that cannot show what THOR does with a good one.
#ifndef THOR_REPORT_EXPERT_CHECK_H_
#define THOR_REPORT_EXPERT_CHECK_H_

#include <string>
#include <vector>

#include "thor/exp/plateau.h"

namespace thor::report {

constexpr double kMinSparseSuccess = 0.9;

struct ExpertCheck {
  std::string dir;           // the figure's results directory (oracle/ and sweep/ under it)
  std::string expert_env;    // the task the expert trained on
  std::string task;          // the figure's task ("" when there is no sweep)
  int horizon = 0;           // the expert's H
  int iterations = 0;        // it trained for
  double expert_final = 0;   // mean of its last 10 iterations' ep_reward_mean, on expert_env
  exp::PlateauCheck plateau;      // the rule at the end of its curve
  bool sparse = false;       // the figure's task is not the expert's (a sparse task's dense twin)
  double success = 0;        // sparse: its demonstrations' success rate on the task (NaN: unknown)
  int baselines = 0;         // baseline configurations with finished runs in the sweep
  std::string baseline;      // the best of them by final reward
  double baseline_final = 0; // its final reward (mean over seeds of the last 10 iterations)
  int baseline_seeds = 0;
  bool passes = false;       // plateaued and at least the baseline (see above)
  std::string why;           // the reason it does not pass ("" when it passes)
};

// The rule on `dir`/oracle/expert (progress.csv, config.json), its demonstrations' success
// (`dir`/oracle) and the baselines of `baselines_dir`/sweep (`dir` when empty: a new expert is judged
// against the figure's committed baseline before its own sweep exists). Throws thor::Error naming a
// missing or unreadable file.
ExpertCheck CheckExpert(const std::string& dir, const std::string& baselines_dir = "");

// The table of docs/experts.md: task, expert's final, baseline's final, plateau, verdict.
std::string ExpertTableMarkdown(const std::vector<ExpertCheck>& checks);

// The rule on several figures' results, as `thor experts` shows it.
struct ExpertTable {
  std::vector<ExpertCheck> checks;  // CheckExpert of each directory, in the order given
  std::string markdown;             // ExpertTableMarkdown(checks)
  int failing = 0;                  // checks that do not pass
};
// `baselines_dir` as CheckExpert takes it, for every directory.
ExpertTable CheckExperts(const std::vector<std::string>& dirs, const std::string& baselines_dir = "");

}  // namespace thor::report

#endif  // THOR_REPORT_EXPERT_CHECK_H_
