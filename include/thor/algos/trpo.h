// One TRPO step (Schulman et al. 2015, as in the TRPO-GAE code base; docs/method.md §6): the surrogate
// L(theta) = mean_j exp(log pi_theta(a_j|s_j) - log pi_old(a_j|s_j)) A_j, its gradient g at theta_old,
// the natural direction s = F^-1 g by conjugate gradient (F: Fisher-vector product of the mean KL plus
// damping), scaled to the KL bound (full step s / sqrt(s'Fs / (2 max_kl))), then the backtracking line
// search on L; the old parameters are kept when no fraction is accepted.
//
// The batch may be held in pieces, one per env copy (over ranks: this rank's copies): every pass over
// the batch runs piece by piece over CopySum's threads, and every mean over the batch (L, g, the
// Fisher-vector products, the KL and entropy) is a sum of per-copy terms that CopySum adds in copy
// order, so the step is the same for every number of ranks and threads.
#ifndef THOR_ALGOS_TRPO_H_
#define THOR_ALGOS_TRPO_H_

#include <vector>

#include "thor/algos/copy_sum.h"
#include "thor/algos/rollout.h"
#include "thor/core/types.h"
#include "thor/nn/optim.h"
#include "thor/nn/policy.h"

namespace thor::algos {

struct TrpoOptions {
  double max_kl = 0.01;
  int cg_iters = 10;
  double cg_damping = 0.1;
  int max_backtracks = 10;
  double accept_ratio = 0.1;
};

struct TrpoStepSummary {
  bool accepted = false;
  double surrogate_before = 0;  // L(theta_old) (= mean advantage)
  double improvement = 0;       // L(theta_new) - L(theta_old)
  double expected_improvement = 0;
  double step_fraction = 0;     // accepted line-search fraction, 0 if rejected
  double kl = 0;                // mean KL(old, new) after the step
  double entropy = 0;           // mean entropy after the step
  int line_search_evals = 0;
  nn::CgSummary cg;
};

class TrpoUpdater {
 public:
  explicit TrpoUpdater(const TrpoOptions& options) : options_(options) {}
  // One step on the pieces copies[c] (obs, actions, dist) with their advantages[c].
  TrpoStepSummary Step(const std::vector<Batch>& copies, const std::vector<Vec>& advantages, CopySum* sum,
                       nn::Policy* policy);
  // One step on one piece on one rank.
  TrpoStepSummary Step(const Eigen::Ref<const Mat>& obs, const Eigen::Ref<const Mat>& actions,
                       const Eigen::Ref<const Mat>& old_dist, const Eigen::Ref<const Vec>& advantages,
                       nn::Policy* policy);

 private:
  // the mean over the batch of the per-sample values `f(c, out)` writes for piece c
  template <class PerSample>
  double Mean(PerSample&& f);

  TrpoOptions options_;
  CopySum* sum_ = nullptr;
  double n_ = 0;  // the batch's size
  std::vector<nn::PolicyWorkspace> ws_, trial_ws_;  // per piece
  std::vector<Vec> logp_old_, logp_, weights_, scratch_;
  nn::CgWorkspace cg_ws_;
  nn::Policy trial_;
  Mat partials_;              // per-piece terms of a sum in parameter space
  std::vector<Vec> pieces_;  // per piece: its term, in a buffer of its own
  Vec piece_sums_, g_, stepdir_, fstep_, theta_, theta_new_;
};

}  // namespace thor::algos

#endif  // THOR_ALGOS_TRPO_H_
