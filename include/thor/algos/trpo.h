// One TRPO step (Schulman et al. 2015, as in the TRPO-GAE code base; spec thor.md §4): the surrogate
// L(theta) = mean_j exp(log pi_theta(a_j|s_j) - log pi_old(a_j|s_j)) A_j, its gradient g at theta_old,
// the natural direction s = F^-1 g by conjugate gradient (F: Fisher-vector product of the mean KL plus
// damping), scaled to the KL bound (full step s / sqrt(s'Fs / (2 max_kl))), then the backtracking line
// search on L; the old parameters are kept when no fraction is accepted.
#ifndef THOR_ALGOS_TRPO_H_
#define THOR_ALGOS_TRPO_H_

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
  TrpoStepSummary Step(const Eigen::Ref<const Mat>& obs, const Eigen::Ref<const Mat>& actions,
                       const Eigen::Ref<const Mat>& old_dist, const Eigen::Ref<const Vec>& advantages,
                       nn::Policy* policy);

 private:
  TrpoOptions options_;
  nn::PolicyWorkspace ws_, trial_ws_;
  nn::CgWorkspace cg_ws_;
  nn::Policy trial_;
  Vec logp_old_, logp_, g_, stepdir_, fstep_, theta_, theta_new_, weights_, scratch_;
};

}  // namespace thor::algos

#endif  // THOR_ALGOS_TRPO_H_
