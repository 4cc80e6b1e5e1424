#include "thor/algos/critic.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>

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
  if (ws_.empty()) ws_.resize(1);
  Predict(features, out, &ws_[0]);
}

void Critic::Predict(const Eigen::Ref<const Mat>& features, Eigen::Ref<Vec> out, nn::MlpWorkspace* ws) const {
  net_.Forward(features, ws);
  out = ws->output().row(0).transpose();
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
  const double n = Columns(features, sum);
  const double loss = LossValue(features, y, p, sum, n);
  LossGradient(features, y, grad, sum, n);
  return loss;
}

double Critic::LossValue(const std::vector<Mat>& features, const std::vector<Vec>& y, const Eigen::Ref<const Vec>& p,
                         CopySum* sum, double n, nn::Input input) {
  THOR_CHECK_EQ(features.size(), y.size());
  // per piece, over the threads: its squared error, its activations kept in its own workspace for
  // LossGradient
  net_.set_params(p);
  if (ws_.size() < features.size()) ws_.resize(features.size());
  grad_out_.resize(features.size());
  piece_.resize(features.size());
  squared_errors_.resize(Index(features.size()));
  sum->ForEach([&](int c) {
    const size_t i = size_t(c);
    net_.Forward(features[i], &ws_[i], input);
    grad_out_[i].resize(1, features[i].cols());
    grad_out_[i] = ws_[i].output() - y[i].transpose();
    squared_errors_[c] = grad_out_[i].squaredNorm();
  });
  // the pieces added in copy order; l2 * |params|^2, weights and biases
  return sum->Sum(squared_errors_) / n + options_.l2 * p.squaredNorm();
}

void Critic::LossGradient(const std::vector<Mat>& features, const std::vector<Vec>& y, Eigen::Ref<Vec> grad,
                          CopySum* sum, double n) {
  const Index np = net_.num_params();
  // per piece, over the threads: the gradient of its share of the MSE, by backpropagation from
  // LossValue's activations
  partials_.resize(np, Index(features.size()));
  sum->ForEach([&](int c) {
    const size_t i = size_t(c);
    grad_out_[i] = ws_[i].output() - y[i].transpose();
    grad_out_[i] *= 2.0 / n;
    // into an own buffer first, as the alignment of a column of partials_ would change the rounding
    piece_[i].resize(np);
    net_.Backward(features[i], &ws_[i], grad_out_[i], piece_[i]);
    partials_.col(c) = piece_[i];
  });
  sum->Sum(partials_, grad);
  grad += 2.0 * options_.l2 * net_.params();
}

namespace {
// the fit's objective: the loss's value at every trial point, its gradient at the accepted ones
class FitObjective final : public nn::Differentiable {
 public:
  using Value_ = std::function<double(const Eigen::Ref<const Vec>&)>;
  using Gradient_ = std::function<void(Eigen::Ref<Vec>)>;
  FitObjective(Value_ value, Gradient_ gradient) : value_(std::move(value)), gradient_(std::move(gradient)) {}
  double Value(const Eigen::Ref<const Vec>& x) override { return value_(x); }
  void Gradient(Eigen::Ref<Vec> grad) override { gradient_(grad); }

 private:
  Value_ value_;
  Gradient_ gradient_;
};
}  // namespace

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
  Vec p = net_.params();
  CriticFitSummary summary;
  if (options_.standardize) {
    TargetUnits(y, sum, n, &summary.target_mean, &summary.target_std);
    for (Vec& piece : y) piece = (piece.array() - summary.target_mean) / summary.target_std;
    ToUnits(summary.target_mean, summary.target_std, &p);
  }
  // every evaluation of the fit is on the same features
  nn::Input input = nn::Input::kNew;
  FitObjective objective(
      [&](const Eigen::Ref<const Vec>& x) {
        const double loss = LossValue(features, y, x, sum, n, input);
        input = nn::Input::kAsLastForward;
        return loss;
      },
      [&](Eigen::Ref<Vec> g) { LossGradient(features, y, g, sum, n); });
  nn::LbfgsOptions lo;
  lo.max_iters = options_.lbfgs_iters;
  const nn::LbfgsSummary s = nn::Lbfgs(objective, p, lo);
  if (options_.standardize) FromUnits(summary.target_mean, summary.target_std, &p);
  net_.set_params(p);
  summary.loss_before = s.initial_value;
  summary.loss_after = s.final_value;
  summary.iterations = s.iterations;
  summary.evaluations = s.evaluations;
  summary.gradients = s.gradients;
  return summary;
}

void Critic::TargetUnits(const std::vector<Vec>& y, CopySum* sum, double n, double* mean, double* std) {
  // two passes, each summed over the pieces in copy order, as the loss is
  Vec piece(Index(y.size()));
  for (size_t c = 0; c < y.size(); ++c) piece[Index(c)] = y[c].sum();
  *mean = sum->Sum(piece) / n;
  for (size_t c = 0; c < y.size(); ++c) piece[Index(c)] = (y[c].array() - *mean).square().sum();
  const double sd = std::sqrt(sum->Sum(piece) / n);
  // constant targets carry no scale; dividing by a vanishing std would blow the output layer up
  *std = sd > 1e-12 * std::max(1.0, std::abs(*mean)) ? sd : 1.0;
}

void Critic::ToUnits(double mean, double std, Vec* p) const {
  const int out = net_.num_layers() - 1;
  const Index w = net_.weight_offset(out), b = net_.bias_offset(out), nw = b - w;
  p->segment(w, nw) /= std;
  (*p)[b] = ((*p)[b] - mean) / std;
}

void Critic::FromUnits(double mean, double std, Vec* p) const {
  const int out = net_.num_layers() - 1;
  const Index w = net_.weight_offset(out), b = net_.bias_offset(out), nw = b - w;
  p->segment(w, nw) *= std;
  (*p)[b] = (*p)[b] * std + mean;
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
