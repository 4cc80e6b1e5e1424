// Learning curves of a sweep: per configuration, the undiscounted episode reward per iteration over
// seeds (mean and std, as the paper's figures), the final reward (mean of the last 10 iterations) and
// the area under the curve (here: the mean over all iterations of the reward, i.e. the area divided by
// the number of iterations, so that it reads in reward units).
#ifndef THOR_REPORT_CURVES_H_
#define THOR_REPORT_CURVES_H_

#include <string>
#include <vector>

namespace thor::report {

struct Curve {
  std::vector<double> iteration;
  std::vector<double> reward;  // ep_reward_mean of each iteration
  // the shaped reward's mean in the last k steps before the time limit and before them (empty for
  // runs written before those columns; NaN in an iteration without such steps)
  std::vector<double> shaped_last_k, shaped_before_last_k;
  std::vector<double> kl;  // train/kl of each iteration's step (empty for runs without the column)
};

// A policy whose largest KL step stays below this never moved: its advantages were all zero (or its
// every step rejected), so what it ends at says nothing about its method.
constexpr double kFrozenKl = 1e-12;

// Whether `curve`'s policy never changed (every finite train/kl below kFrozenKl; false without the column).
bool IsFrozen(const Curve& curve);
// The largest finite train/kl of `curve` (NaN without the column).
double LargestKl(const Curve& curve);

// Reads the iteration, ep_reward_mean (and, when present, the shaped-reward and train/kl) columns of a
// progress.csv; errors name file and column.
Curve LoadCurve(const std::string& progress_csv);

// Mean of the finite values (NaN when there is none).
double FiniteMean(const std::vector<double>& values);

// Mean of the last `last` rewards (of all, if fewer).
double FinalReward(const Curve& curve, int last = 10);
// Mean reward over all iterations.
double AreaUnderCurve(const Curve& curve);

struct GroupSummary {
  std::string label;
  std::string legend;
  bool thor = false;              // a THOR run (AggreVaTeD at k = 1), else a baseline (TRPO-GAE)
  int k = 0;                      // resolved truncation length (H when not truncated)
  int horizon = 0;                // resolved H
  int runs = 0;                   // finished runs found (diverged ones not counted)
  int diverged = 0;               // runs that stopped on non-finite numbers: counted, not averaged
  int frozen = 0;                 // finished runs whose policy never changed (IsFrozen)
  double largest_kl = 0;          // the largest train/kl of any of its runs (NaN without the column)
  std::vector<double> mean, std;  // per iteration, over the runs (population std)
  double final_mean = 0, final_std = 0;
  double auc_mean = 0, auc_std = 0;
  // per finished, not diverged run, in plan order
  std::vector<int> seeds;
  std::vector<Curve> curves;
  std::vector<double> finals, aucs;
};

// The shaped reward's mean over a group's runs in the last k steps before the time limit and before
// them (each run's mean over its iterations first); NaN where no run has such steps or the columns.
struct ShapedRewardMeans {
  double last_k, before_last_k;
};
ShapedRewardMeans ShapedRewardOf(const GroupSummary& group);

// Summaries of every configuration of the sweep in `sweep_dir`, in plan order; runs without a
// finished summary are left out (and counted in `missing` if given); diverged runs are counted in
// their group and left out of its curves.
std::vector<GroupSummary> SummarizeSweep(const std::string& sweep_dir, int* missing = nullptr);

// Writes <sweep_dir>/curves.csv: every finished run's reward per iteration (columns configuration,
// seed, iteration, ep_reward_mean), so that the report's table can be recomputed from one small file.
std::string WriteCurvesCsv(const std::string& sweep_dir, const std::vector<GroupSummary>& groups);

// The final-reward and area table of the sweep in `sweep_dir`, one line per configuration, with the
// counts of unfinished and diverged runs, as `thor report` and `thor reproduce` print it.
std::string SummaryTableText(const std::string& sweep_dir);

}  // namespace thor::report

#endif  // THOR_REPORT_CURVES_H_
