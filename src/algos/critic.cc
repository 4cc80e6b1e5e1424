#include "thor/algos/critic.h"

#include "thor/core/check.h"

namespace thor::algos {

Critic::Critic(int obs_dim, const std::vector<int>& hidden, nn::Activation activation, int horizon,
               const CriticOptions& options)
    : net_(obs_dim + 1, hidden, 1, activation), horizon_(horizon), options_(options) {}

void Critic::Init(Rng& rng) { net_.InitGlorot(rng, options_.output_scale); }

void Critic::Features(const Eigen::Ref<const Mat>& obs, const Eigen::Ref<const IVec>& time_steps,
                      Mat* features) const {
  features->resize(obs.rows() + 1, obs.cols());
  features->topRows(obs.rows()) = obs;
  features->row(obs.rows()) = time_steps.cast<double>().transpose() / double(horizon_);
}

void Critic::Predict(const Eigen::Ref<const Mat>& features, Eigen::Ref<Vec> out) {
  net_.Forward(features, &ws_);
  out = ws_.output().row(0).transpose();
}

double Critic::Loss(const Eigen::Ref<const Mat>& features, const Eigen::Ref<const Vec>& y,
                    const Eigen::Ref<const Vec>& p, Eigen::Ref<Vec> grad) {
  const Index n = features.cols();
  // MSE and its gradient by backpropagation
  net_.set_params(p);
  net_.Forward(features, &ws_);
  grad_out_.resize(1, n);
  grad_out_ = ws_.output() - y.transpose();
  const double mse = grad_out_.squaredNorm() / double(n);
  grad_out_ *= 2.0 / double(n);
  net_.Backward(features, &ws_, grad_out_, grad);
  // l2 * |params|^2, weights and biases
  grad += 2.0 * options_.l2 * p;
  return mse + options_.l2 * p.squaredNorm();
}

CriticFitSummary Critic::Fit(const Eigen::Ref<const Mat>& features, const Eigen::Ref<const Vec>& targets,
                             const Eigen::Ref<const Vec>& current) {
  const Index n = features.cols();
  THOR_CHECK_EQ(targets.size(), n);
  // mixed target
  const Vec y = options_.mix * targets + (1.0 - options_.mix) * current;
  nn::Objective objective = [&](const Eigen::Ref<const Vec>& p, Eigen::Ref<Vec> g) {
    return Loss(features, y, p, g);
  };
  Vec p = net_.params();
  nn::LbfgsOptions lo;
  lo.max_iters = options_.lbfgs_iters;
  const nn::LbfgsSummary s = nn::Lbfgs(objective, p, lo);
  net_.set_params(p);
  CriticFitSummary summary;
  summary.loss_before = s.initial_value;
  summary.loss_after = s.final_value;
  summary.iterations = s.iterations;
  summary.evaluations = s.evaluations;
  return summary;
}

}  // namespace thor::algos
