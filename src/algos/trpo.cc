#include "thor/algos/trpo.h"

#include <cmath>

#include "thor/core/check.h"

namespace thor::algos {

template <class PerSample>
double TrpoUpdater::Mean(PerSample&& f) {
  piece_sums_.resize(Index(ws_.size()));
  sum_->ForEach([&](int c) {
    f(size_t(c), scratch_[size_t(c)]);
    piece_sums_[c] = scratch_[size_t(c)].sum();
  });
  return sum_->Sum(piece_sums_) / n_;
}

TrpoStepSummary TrpoUpdater::Step(const std::vector<Batch>& copies, const std::vector<Vec>& advantages, CopySum* sum,
                                  nn::Policy* policy) {
  const size_t pieces = copies.size();
  THOR_CHECK_EQ(int(pieces), sum->count());
  THOR_CHECK_EQ(advantages.size(), pieces);
  sum_ = sum;
  ws_.resize(pieces);
  trial_ws_.resize(pieces);
  logp_old_.resize(pieces);
  logp_.resize(pieces);
  weights_.resize(pieces);
  scratch_.resize(pieces);
  pieces_.resize(pieces);
  TrpoStepSummary summary;
  theta_ = policy->GetParams();
  const Index np = theta_.size();
  // the batch's size, and log pi_old per piece
  piece_sums_.resize(Index(pieces));
  sum->ForEach([&](int c) {
    const size_t i = size_t(c);
    const Index n = copies[i].num_steps();
    piece_sums_[c] = double(n);
    logp_old_[i].resize(n);
    logp_[i].resize(n);
    scratch_[i].resize(n);
    policy->LogProb(copies[i].dist, copies[i].actions, logp_old_[i]);
  });
  n_ = sum->Sum(piece_sums_);

  // surrogate gradient at theta_old: g = mean_j A_j grad log pi(a_j|s_j) (the ratio is 1 there); the
  // pieces over the threads
  partials_.resize(np, Index(pieces));
  sum->ForEach([&](int c) {
    const size_t i = size_t(c);
    policy->Forward(copies[i].obs, &ws_[i]);
    weights_[i] = advantages[i] / n_;
    // into an own buffer first: Eigen's vectorised sums round by the output's alignment, and a
    // copy's column of partials_ sits elsewhere for another number of ranks
    pieces_[i].resize(np);
    policy->LogProbGradient(copies[i].obs, &ws_[i], copies[i].actions, weights_[i], pieces_[i]);
    partials_.col(c) = pieces_[i];
  });
  g_.resize(np);
  sum->Sum(partials_, g_);
  summary.surrogate_before = Mean([&](size_t c, Vec& out) { out = advantages[c]; });

  // natural direction by CG on (F + damping I) s = g
  stepdir_.resize(np);
  nn::LinearOperator fvp = [&](const Eigen::Ref<const Vec>& v, Eigen::Ref<Vec> y) {
    sum->ForEach([&](int c) {
      policy->FisherDataTerm(copies[size_t(c)].obs, &ws_[size_t(c)], v, n_, pieces_[size_t(c)]);
      partials_.col(c) = pieces_[size_t(c)];
    });
    sum->Sum(partials_, y);
    policy->FinishFisherVectorProduct(v, options_.cg_damping, y);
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
      return -Mean([&](size_t c, Vec& out) {
        trial_.Forward(copies[c].obs, &trial_ws_[c]);
        trial_.LogProb(trial_ws_[c].dist, copies[c].actions, logp_[c]);
        out = (logp_[c] - logp_old_[c]).array().exp() * advantages[c].array();
      });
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
  auto new_dist = [&](size_t c) -> const Mat& { return summary.accepted ? trial_ws_[c].dist : ws_[c].dist; };
  summary.kl = Mean([&](size_t c, Vec& out) { policy->Kl(copies[c].dist, new_dist(c), out); });
  summary.entropy = Mean([&](size_t c, Vec& out) { policy->Entropy(new_dist(c), out); });
  return summary;
}

TrpoStepSummary TrpoUpdater::Step(const Eigen::Ref<const Mat>& obs, const Eigen::Ref<const Mat>& actions,
                                  const Eigen::Ref<const Mat>& old_dist, const Eigen::Ref<const Vec>& advantages,
                                  nn::Policy* policy) {
  std::vector<Batch> one(1);
  one[0].obs = obs;
  one[0].actions = actions;
  one[0].dist = old_dist;
  one[0].rewards = Vec::Zero(obs.cols());  // sizes the piece
  CopySum serial(&SerialComm(), 1);
  return Step(one, {Vec(advantages)}, &serial, policy);
}

}  // namespace thor::algos
