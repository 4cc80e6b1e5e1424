// Learning curves of a sweep: per configuration, the undiscounted episode reward per iteration over
// seeds (mean and std, as the paper's figures), the final reward (mean of the last 10 iterations) and
// the area under the curve (here: the mean over all iterations of the reward, i.e. the area divided by
// the number of iterations, so that it reads in reward units).
#ifndef THOR_EXP_CURVES_H_
#define THOR_EXP_CURVES_H_

#include <string>
#include <vector>

namespace thor::exp {

struct Curve {
  std::vector<double> iteration;
  std::vector<double> reward;  // ep_reward_mean of each iteration
};

// Reads the iteration and ep_reward_mean columns of a progress.csv; errors name file and column.
Curve LoadCurve(const std::string& progress_csv);

// Mean of the last `last` rewards (of all, if fewer).
double FinalReward(const Curve& curve, int last = 10);
// Mean reward over all iterations.
double AreaUnderCurve(const Curve& curve);

struct GroupSummary {
  std::string label;
  std::string legend;
  int runs = 0;                   // finished runs found
  std::vector<double> mean, std;  // per iteration, over the runs (population std)
  double final_mean = 0, final_std = 0;
  double auc_mean = 0, auc_std = 0;
};

// Summaries of every configuration of the sweep in `sweep_dir`, in plan order; runs without a
// finished summary are left out (and counted in `missing` if given).
std::vector<GroupSummary> SummarizeSweep(const std::string& sweep_dir, int* missing = nullptr);

}  // namespace thor::exp

#endif  // THOR_EXP_CURVES_H_
