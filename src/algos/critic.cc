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

namespace {
// the batch's size: the pieces' columns summed over every rank
double Columns(const std::vector<Mat>& features, CopySum* sum) {
  Vec counts(Index(features.size()));
  for (size_t c = 0; c < features.size(); ++c) counts[Index(c)] = double(features[c].cols());
  return sum->Sum(counts);
}
}  // namespace

double Critic::Loss(const std::vector<Mat>& features, const std::vector<Vec>& y, const Eigen::Ref<const Vec>& p,
                    Eigen::Ref<Vec> grad, CopySum* sum) {
  return Loss(features, y, p, grad, sum, Columns(features, sum));
}

double Critic::Loss(const std::vector<Mat>& features, const std::vector<Vec>& y, const Eigen::Ref<const Vec>& p,
                    Eigen::Ref<Vec> grad, CopySum* sum, double n) {
  const Index np = net_.num_params();
  THOR_CHECK_EQ(features.size(), y.size());
  // per piece: its squared error and the gradient of its share of the MSE, by backpropagation
  net_.set_params(p);
  partials_.resize(np + 1, Index(features.size()));
  for (size_t c = 0; c < features.size(); ++c) {
    net_.Forward(features[c], &ws_);
    grad_out_.resize(1, features[c].cols());
    grad_out_ = ws_.output() - y[c].transpose();
    partials_(np, Index(c)) = grad_out_.squaredNorm();
    grad_out_ *= 2.0 / n;
    // into an own buffer first, as the alignment of a column of partials_ would change the rounding
    piece_.resize(np);
    net_.Backward(features[c], &ws_, grad_out_, piece_);
    partials_.col(Index(c)).head(np) = piece_;
  }
  // the pieces added in copy order: MSE and its gradient
  total_.resize(np + 1);
  sum->Sum(partials_, total_);
  grad = total_.head(np);
  const double mse = total_[np] / n;
  // l2 * |params|^2, weights and biases
  grad += 2.0 * options_.l2 * p;
  return mse + options_.l2 * p.squaredNorm();
}

CriticFitSummary Critic::Fit(const std::vector<Mat>& features, const std::vector<Vec>& targets,
                             const std::vector<Vec>& current, CopySum* sum) {
  THOR_CHECK_EQ(features.size(), targets.size());
  THOR_CHECK_EQ(features.size(), current.size());
  // mixed target
  std::vector<Vec> y(features.size());
  for (size_t c = 0; c < features.size(); ++c) {
    THOR_CHECK_EQ(targets[c].size(), features[c].cols());
    y[c] = options_.mix * targets[c] + (1.0 - options_.mix) * current[c];
  }
  const double n = Columns(features, sum);
  nn::Objective objective = [&](const Eigen::Ref<const Vec>& p, Eigen::Ref<Vec> g) {
    return Loss(features, y, p, g, sum, n);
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

CriticFitSummary Critic::Fit(const Eigen::Ref<const Mat>& features, const Eigen::Ref<const Vec>& targets,
                             const Eigen::Ref<const Vec>& current) {
  CopySum one(&SerialComm(), 1);
  return Fit({Mat(features)}, {Vec(targets)}, {Vec(current)}, &one);
}

double Critic::Loss(const Eigen::Ref<const Mat>& features, const Eigen::Ref<const Vec>& y,
                    const Eigen::Ref<const Vec>& p, Eigen::Ref<Vec> grad) {
  CopySum one(&SerialComm(), 1);
  return Loss({Mat(features)}, {Vec(y)}, p, grad, &one);
}

}  // namespace thor::algos
