#include "thor/algos/trpo.h"

#include <cmath>

#include "thor/core/check.h"

namespace thor::algos {

TrpoStepSummary TrpoUpdater::Step(const Eigen::Ref<const Mat>& obs, const Eigen::Ref<const Mat>& actions,
                                  const Eigen::Ref<const Mat>& old_dist, const Eigen::Ref<const Vec>& advantages,
                                  nn::Policy* policy) {
  const Index n = obs.cols();
  TrpoStepSummary summary;
  theta_ = policy->GetParams();
  const Index np = theta_.size();
  logp_old_.resize(n);
  logp_.resize(n);
  policy->LogProb(old_dist, actions, logp_old_);

  // surrogate gradient at theta_old: g = mean_j A_j grad log pi(a_j|s_j) (the ratio is 1 there)
  policy->Forward(obs, &ws_);
  weights_ = advantages / double(n);
  g_.resize(np);
  policy->LogProbGradient(obs, &ws_, actions, weights_, g_);
  summary.surrogate_before = advantages.mean();

  // natural direction by CG on (F + damping I) s = g
  stepdir_.resize(np);
  nn::LinearOperator fvp = [&](const Eigen::Ref<const Vec>& v, Eigen::Ref<Vec> y) {
    policy->FisherVectorProduct(obs, &ws_, v, options_.cg_damping, y);
  };
  summary.cg = nn::ConjugateGradient(fvp, g_, options_.cg_iters, /*residual_tol=*/1e-10, stepdir_, &cg_ws_);

  // scale to the KL bound: 0.5 s'Fs = max_kl
  fstep_.resize(np);
  fvp(stepdir_, fstep_);
  const double shs = 0.5 * stepdir_.dot(fstep_);
  theta_new_ = theta_;
  if (!(shs > 0) || !std::isfinite(shs)) {
    summary.kl = 0;
  } else {
    const double lm = std::sqrt(shs / options_.max_kl);
    const Vec full_step = stepdir_ / lm;
    const double expected_rate = g_.dot(stepdir_) / lm;
    // line search on -L (minimised)
    trial_ = *policy;
    auto neg_surrogate = [&](const Eigen::Ref<const Vec>& theta) {
      trial_.SetParams(theta);
      trial_.Forward(obs, &trial_ws_);
      trial_.LogProb(trial_ws_.dist, actions, logp_);
      return -((logp_ - logp_old_).array().exp() * advantages.array()).mean();
    };
    const double f0 = -summary.surrogate_before;
    const nn::LineSearchResult ls = nn::BacktrackingLineSearch(
        neg_surrogate, theta_, f0, full_step, expected_rate, options_.max_backtracks, options_.accept_ratio,
        theta_new_);
    summary.accepted = ls.accepted;
    summary.step_fraction = ls.step_fraction;
    summary.improvement = ls.improvement;
    summary.expected_improvement = ls.expected;
    summary.line_search_evals = ls.evaluations;
  }
  policy->SetParams(theta_new_);

  // diagnostics of the new policy: mean KL(old, new) and entropy, on the forward pass already done at
  // its parameters: the accepted trial of the line search, or the old policy's when no step was taken
  const Mat& new_dist = summary.accepted ? trial_ws_.dist : ws_.dist;
  scratch_.resize(n);
  policy->Kl(old_dist, new_dist, scratch_);
  summary.kl = scratch_.mean();
  policy->Entropy(new_dist, scratch_);
  summary.entropy = scratch_.mean();
  return summary;
}

}  // namespace thor::algos
