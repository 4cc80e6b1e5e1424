// Stochastic policies on an MLP (docs/method.md §7):
//  * categorical: the network outputs logits over n actions (softmax);
//  * diagonal Gaussian: the network outputs the mean, with a state-independent log-std vector
//    (initial value `init_log_std`, 0 by default) as extra parameters.
//
// Flat parameters: the network's parameters, then (Gaussian only) the log-std. A batch's distribution
// is a "dist" Mat with one column per sample: log-probabilities (n x batch) for the categorical;
// mean rows then log-std rows (2 act_dim x batch) for the Gaussian. KL, entropy, log-probabilities
// and their gradients work on dists, so the old policy's distribution is just a stored Mat.
//
// The Fisher-vector product is the Hessian of the mean KL(old, new) at new = old, formed as J^T M J v
// (J: Jacobian of the network output in the parameters, M: the KL's Hessian in the output), which is
// exact there because the KL's gradient in the output vanishes at new = old.
#ifndef THOR_NN_POLICY_H_
#define THOR_NN_POLICY_H_

#include <string>
#include <vector>

#include "thor/core/rng.h"
#include "thor/core/types.h"
#include "thor/nn/mlp.h"

namespace thor::nn {

enum class PolicyKind { kCategorical, kGaussian };

// Scratch of one batch: network activations and buffers for gradients and FVPs.
struct PolicyWorkspace {
  MlpWorkspace net;
  Mat dist;       // the batch's distribution (see the file comment)
  Mat grad_out;   // gradient in the network output
  Mat tangent;    // J v
  Mat prob;       // categorical: exp(dist), computed once per Forward by the first FVP
  bool prob_valid = false;
  Vec net_grad;   // scratch in parameter space
};

class Policy {
 public:
  Policy() = default;
  // `action_size` is the number of actions (categorical) or the action dimension (Gaussian).
  Policy(PolicyKind kind, int obs_dim, int action_size, const std::vector<int>& hidden,
         Activation activation = Activation::kTanh, double init_log_std = 0.0);

  PolicyKind kind() const { return kind_; }
  int obs_dim() const { return net_.in_dim(); }
  int action_size() const { return net_.out_dim(); }
  // Rows of an action Mat: 1 (an index stored as a double) or the action dimension.
  int action_rows() const { return kind_ == PolicyKind::kCategorical ? 1 : net_.out_dim(); }
  int dist_rows() const { return kind_ == PolicyKind::kCategorical ? net_.out_dim() : 2 * net_.out_dim(); }
  Index num_params() const { return net_.num_params() + log_std_.size(); }
  const Mlp& net() const { return net_; }
  // Arithmetic of the network's passes (parameters and results stay double).
  void set_precision(Precision precision) { net_.set_precision(precision); }
  const Vec& log_std() const { return log_std_; }

  Vec GetParams() const;
  void SetParams(const Eigen::Ref<const Vec>& params);
  // Glorot init of the network with the output layer scaled by `output_scale`; log-std to its initial value.
  void Init(Rng& rng, double output_scale = 0.1);

  // Distribution of a batch of (filtered) observations, written to ws->dist.
  void Forward(const Eigen::Ref<const Mat>& obs, PolicyWorkspace* ws) const;
  // Draws one action per column of `dist` into `actions` (action_rows x n).
  void Sample(const Eigen::Ref<const Mat>& dist, Rng& rng, Eigen::Ref<Mat> actions) const;
  // Most likely action (argmax or mean).
  void Mode(const Eigen::Ref<const Mat>& dist, Eigen::Ref<Mat> actions) const;

  // Per-sample log pi(a | s), entropy and KL(p || q).
  void LogProb(const Eigen::Ref<const Mat>& dist, const Eigen::Ref<const Mat>& actions, Eigen::Ref<Vec> out) const;
  void Entropy(const Eigen::Ref<const Mat>& dist, Eigen::Ref<Vec> out) const;
  void Kl(const Eigen::Ref<const Mat>& p, const Eigen::Ref<const Mat>& q, Eigen::Ref<Vec> out) const;

  // Gradient in the flat parameters of sum_j w_j log pi(a_j | s_j), with ws from Forward(obs).
  void LogProbGradient(const Eigen::Ref<const Mat>& obs, PolicyWorkspace* ws, const Eigen::Ref<const Mat>& actions,
                       const Eigen::Ref<const Vec>& weights, Eigen::Ref<Vec> grad) const;
  // Gradient in the flat parameters of the mean over the batch of KL(old_j || pi(.|s_j)), ws from Forward(obs).
  void KlGradient(const Eigen::Ref<const Mat>& obs, PolicyWorkspace* ws, const Eigen::Ref<const Mat>& old_dist,
                  Eigen::Ref<Vec> grad) const;
  // Fisher-vector product of the mean KL at the current parameters (ws from Forward(obs)):
  //   out = H v + damping v, H the Hessian of mean_j KL(pi_current(.|s_j) || pi(.|s_j)) at pi = pi_current.
  void FisherVectorProduct(const Eigen::Ref<const Mat>& obs, PolicyWorkspace* ws, const Eigen::Ref<const Vec>& v,
                           double damping, Eigen::Ref<Vec> out) const;
  // The product in two parts, for a batch held in pieces (one per env copy): the data term of the
  // columns of `obs`, J^T M J v summed over them and divided by `count` (the whole batch's size), 0 in
  // the log-std entries; then, once on the sum of the pieces, the terms that do not depend on the
  // data: 2 v in the log-std entries (Gaussian) and damping v. FisherVectorProduct is the two on one
  // piece with count = its columns.
  void FisherDataTerm(const Eigen::Ref<const Mat>& obs, PolicyWorkspace* ws, const Eigen::Ref<const Vec>& v,
                      double count, Eigen::Ref<Vec> out) const;
  void FinishFisherVectorProduct(const Eigen::Ref<const Vec>& v, double damping, Eigen::Ref<Vec> out) const;

 private:
  PolicyKind kind_ = PolicyKind::kCategorical;
  Mlp net_;
  Vec log_std_;
  double init_log_std_ = 0.0;
};

}  // namespace thor::nn

#endif  // THOR_NN_POLICY_H_
