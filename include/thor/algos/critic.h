// The critic b(s, t) of TRPO-GAE and THOR (docs/method.md §5): an MLP on (filtered observation, t/H).
// Init: Glorot-uniform weights and zero biases, without the policy's output scaling (the reference
// TRPO-GAE code scales only the policy's output layer; `output_scale` keeps the other choice as an option).
// Fit: the target is mixed as 0.1 * new + 0.9 * the current prediction (`mix` = 0.1), the loss is the
// mean squared error plus l2 * the sum of squares of all parameters, biases included (as the reference
// code's weight decay on every trainable variable), minimised by L-BFGS for `lbfgs_iters` iterations on
// the full batch, warm-started from the current parameters.
// `standardize` (not the reference) fits in the units of the mixed targets' batch mean and std: the
// output layer is mapped into those units, fitted, and mapped back, so the network always predicts in
// the task's units and no extra state is kept. The weight decay then weighs against an MSE of order 1
// whatever the reward's scale; with the reference loss, targets of order 1e-2 (the sparse tasks) leave
// an MSE far below l2 * |params|^2 and the fit drives the critic to a constant.
#ifndef THOR_ALGOS_CRITIC_H_
#define THOR_ALGOS_CRITIC_H_

#include <vector>

#include "thor/algos/copy_sum.h"
#include "thor/core/rng.h"
#include "thor/core/types.h"
#include "thor/nn/mlp.h"
#include "thor/nn/optim.h"

namespace thor::algos {

struct CriticOptions {
  double mix = 0.1;           // weight of the new target
  double l2 = 1e-3;           // weight decay on all parameters, biases included
  int lbfgs_iters = 25;       // L-BFGS iterations per fit
  double output_scale = 1.0;  // Glorot scale of the output layer at init (1: plain Glorot, the reference)
  bool standardize = false;   // fit in the units of the targets' batch mean and std (false: the reference)
};

struct CriticFitSummary {
  double loss_before = 0;  // objective at the warm start (in standardised units when standardising)
  double loss_after = 0;
  double target_mean = 0;  // the units of a standardised fit (0 and 1 otherwise)
  double target_std = 1;
  int iterations = 0;
  int evaluations = 0;  // values of the loss taken by L-BFGS
  int gradients = 0;    // of which also differentiated (the start and the accepted steps)
};

class Critic {
 public:
  Critic() = default;
  Critic(int obs_dim, const std::vector<int>& hidden, nn::Activation activation, int horizon,
         const CriticOptions& options);

  // Glorot init with the output layer scaled by options.output_scale.
  void Init(Rng& rng);
  const nn::Mlp& net() const { return net_; }
  void set_params(const Eigen::Ref<const Vec>& p) { net_.set_params(p); }
  void set_precision(nn::Precision precision) { net_.set_precision(precision); }

  // Features [obs; t / H] (obs_dim + 1 rows).
  void Features(const Eigen::Ref<const Mat>& obs, const Eigen::Ref<const IVec>& time_steps, Mat* features) const;
  void Predict(const Eigen::Ref<const Mat>& features, Eigen::Ref<Vec> out);
  // The same in the caller's workspace, safe to call from several threads at once.
  void Predict(const Eigen::Ref<const Mat>& features, Eigen::Ref<Vec> out, nn::MlpWorkspace* ws) const;
  // Fits to `targets` (mixed with the current predictions `current`, which are Predict(features)) on
  // a batch held in pieces, one per env copy of this rank (features[c], targets[c], current[c]);
  // `sum` runs the pieces' passes over its threads and adds their terms of the loss and its gradient
  // over all ranks in copy order.
  CriticFitSummary Fit(const std::vector<Mat>& features, const std::vector<Vec>& targets,
                       const std::vector<Vec>& current, CopySum* sum);
  // The fit's objective: MSE to the (already mixed) target y plus l2 * |p|^2, at parameters p, which
  // it leaves set in the network; writes the gradient to grad.
  double Loss(const std::vector<Mat>& features, const std::vector<Vec>& y, const Eigen::Ref<const Vec>& p,
              Eigen::Ref<Vec> grad, CopySum* sum);
  // The same on one piece on one rank.
  CriticFitSummary Fit(const Eigen::Ref<const Mat>& features, const Eigen::Ref<const Vec>& targets,
                       const Eigen::Ref<const Vec>& current);
  double Loss(const Eigen::Ref<const Mat>& features, const Eigen::Ref<const Vec>& y, const Eigen::Ref<const Vec>& p,
              Eigen::Ref<Vec> grad);

 private:
  nn::Mlp net_;
  std::vector<nn::MlpWorkspace> ws_;  // one per piece, as LossGradient backpropagates LossValue's passes
  int horizon_ = 1;
  CriticOptions options_;
  std::vector<Mat> grad_out_;  // per piece
  std::vector<Vec> piece_;     // per piece: its gradient, in a buffer of its own
  Mat partials_;
  Vec squared_errors_;
  // The loss at p, with the batch's size n given; leaves p set in the network and each piece's
  // activations in ws_. `input` says whether the features are those of the last LossValue (a fit's
  // later evaluations), whose converted copies ws_ then still holds.
  double LossValue(const std::vector<Mat>& features, const std::vector<Vec>& y, const Eigen::Ref<const Vec>& p,
                   CopySum* sum, double n, nn::Input input = nn::Input::kNew);
  // The mixed targets' mean and std over the batch (all ranks, copy order); std 1 for constant targets.
  void TargetUnits(const std::vector<Vec>& y, CopySum* sum, double n, double* mean, double* std);
  // Maps the output layer of p from predicting in the task's units to predicting (value - mean) / std.
  void ToUnits(double mean, double std, Vec* p) const;
  void FromUnits(double mean, double std, Vec* p) const;
  // Its gradient at the parameters of the last LossValue, from its activations.
  void LossGradient(const std::vector<Mat>& features, const std::vector<Vec>& y, Eigen::Ref<Vec> grad, CopySum* sum,
                    double n);
};

}  // namespace thor::algos

#endif  // THOR_ALGOS_CRITIC_H_
