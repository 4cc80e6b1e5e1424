#include "thor/nn/policy.h"

#include <cmath>

#include "thor/core/check.h"

namespace thor::nn {
namespace {
constexpr double kLog2Pi = 1.8378770664093454836;  // log(2 pi)
}  // namespace

Policy::Policy(PolicyKind kind, int obs_dim, int action_size, const std::vector<int>& hidden,
               Activation activation, double init_log_std)
    : kind_(kind), net_(obs_dim, hidden, action_size, activation), init_log_std_(init_log_std) {
  if (kind_ == PolicyKind::kGaussian) log_std_ = Vec::Constant(action_size, init_log_std);
}

Vec Policy::GetParams() const {
  Vec p(num_params());
  p << net_.params(), log_std_;
  return p;
}

void Policy::SetParams(const Eigen::Ref<const Vec>& params) {
  THOR_CHECK_EQ(params.size(), num_params());
  net_.set_params(params.head(net_.num_params()));
  log_std_ = params.tail(log_std_.size());
}

void Policy::Init(Rng& rng, double output_scale) {
  net_.InitGlorot(rng, output_scale);
  log_std_.setConstant(init_log_std_);
}

void Policy::Forward(const Eigen::Ref<const Mat>& obs, PolicyWorkspace* ws) const {
  net_.Forward(obs, &ws->net);
  ws->prob_valid = false;
  const auto out = ws->net.output();
  const Index n = out.cols();
  ws->dist.resize(dist_rows(), n);
  if (kind_ == PolicyKind::kCategorical) {
    // log-softmax per column, shifted by the max for stability
    for (Index j = 0; j < n; ++j) {
      const double m = out.col(j).maxCoeff();
      const double lse = m + std::log((out.col(j).array() - m).exp().sum());
      ws->dist.col(j).array() = out.col(j).array() - lse;
    }
  } else {
    const Index d = out.rows();
    ws->dist.topRows(d) = out;
    ws->dist.bottomRows(d).colwise() = log_std_;
  }
}

void Policy::Sample(const Eigen::Ref<const Mat>& dist, Rng& rng, Eigen::Ref<Mat> actions) const {
  const Index n = dist.cols();
  THOR_CHECK_EQ(actions.cols(), n);
  if (kind_ == PolicyKind::kCategorical) {
    const int k = action_size();
    double w[64];
    THOR_CHECK_LE(k, 64);
    for (Index j = 0; j < n; ++j) {
      for (int i = 0; i < k; ++i) w[i] = std::exp(dist(i, j));
      actions(0, j) = rng.Categorical(w, k);
    }
  } else {
    const Index d = action_size();
    for (Index j = 0; j < n; ++j)
      for (Index i = 0; i < d; ++i) actions(i, j) = dist(i, j) + std::exp(dist(d + i, j)) * rng.Normal();
  }
}

void Policy::Mode(const Eigen::Ref<const Mat>& dist, Eigen::Ref<Mat> actions) const {
  const Index n = dist.cols();
  if (kind_ == PolicyKind::kCategorical) {
    for (Index j = 0; j < n; ++j) {
      Index best;
      dist.col(j).maxCoeff(&best);
      actions(0, j) = double(best);
    }
  } else {
    actions = dist.topRows(action_size());
  }
}

void Policy::LogProb(const Eigen::Ref<const Mat>& dist, const Eigen::Ref<const Mat>& actions,
                     Eigen::Ref<Vec> out) const {
  const Index n = dist.cols();
  THOR_CHECK_EQ(out.size(), n);
  if (kind_ == PolicyKind::kCategorical) {
    for (Index j = 0; j < n; ++j) out[j] = dist(Index(actions(0, j)), j);
  } else {
    const Index d = action_size();
    for (Index j = 0; j < n; ++j) {
      double s = 0.0;
      for (Index i = 0; i < d; ++i) {
        const double z = (actions(i, j) - dist(i, j)) * std::exp(-dist(d + i, j));
        s += -0.5 * z * z - dist(d + i, j) - 0.5 * kLog2Pi;
      }
      out[j] = s;
    }
  }
}

void Policy::Entropy(const Eigen::Ref<const Mat>& dist, Eigen::Ref<Vec> out) const {
  const Index n = dist.cols();
  if (kind_ == PolicyKind::kCategorical) {
    for (Index j = 0; j < n; ++j) out[j] = -(dist.col(j).array().exp() * dist.col(j).array()).sum();
  } else {
    const Index d = action_size();
    for (Index j = 0; j < n; ++j) out[j] = dist.col(j).tail(d).sum() + 0.5 * d * (kLog2Pi + 1.0);
  }
}

void Policy::Kl(const Eigen::Ref<const Mat>& p, const Eigen::Ref<const Mat>& q, Eigen::Ref<Vec> out) const {
  const Index n = p.cols();
  THOR_CHECK_EQ(q.cols(), n);
  if (kind_ == PolicyKind::kCategorical) {
    for (Index j = 0; j < n; ++j) out[j] = (p.col(j).array().exp() * (p.col(j) - q.col(j)).array()).sum();
  } else {
    const Index d = action_size();
    for (Index j = 0; j < n; ++j) {
      double s = 0.0;
      for (Index i = 0; i < d; ++i) {
        const double lp = p(d + i, j), lq = q(d + i, j);
        const double dm = p(i, j) - q(i, j);
        // sigma_p^2 / sigma_q^2 as one exp, so that KL(p, p) is exactly 0
        s += lq - lp + 0.5 * (std::exp(2 * (lp - lq)) + dm * dm * std::exp(-2 * lq)) - 0.5;
      }
      out[j] = s;
    }
  }
}

void Policy::LogProbGradient(const Eigen::Ref<const Mat>& obs, PolicyWorkspace* ws,
                             const Eigen::Ref<const Mat>& actions, const Eigen::Ref<const Vec>& weights,
                             Eigen::Ref<Vec> grad) const {
  const Index n = obs.cols();
  const Index d = action_size();
  THOR_CHECK_EQ(grad.size(), num_params());
  ws->grad_out.resize(d, n);
  if (kind_ == PolicyKind::kCategorical) {
    // d log softmax(z)_a / dz = e_a - p
    for (Index j = 0; j < n; ++j) {
      ws->grad_out.col(j) = -weights[j] * ws->dist.col(j).array().exp();
      ws->grad_out(Index(actions(0, j)), j) += weights[j];
    }
    net_.Backward(obs, &ws->net, ws->grad_out, grad);
  } else {
    // d/dmu = (a - mu) / sigma^2, d/dlog_std = (a - mu)^2 / sigma^2 - 1
    Vec g_ls = Vec::Zero(d);
    for (Index j = 0; j < n; ++j)
      for (Index i = 0; i < d; ++i) {
        const double inv_var = std::exp(-2 * log_std_[i]);
        const double diff = actions(i, j) - ws->dist(i, j);
        ws->grad_out(i, j) = weights[j] * diff * inv_var;
        g_ls[i] += weights[j] * (diff * diff * inv_var - 1.0);
      }
    net_.Backward(obs, &ws->net, ws->grad_out, grad.head(net_.num_params()));
    grad.tail(d) = g_ls;
  }
}

void Policy::KlGradient(const Eigen::Ref<const Mat>& obs, PolicyWorkspace* ws, const Eigen::Ref<const Mat>& old_dist,
                        Eigen::Ref<Vec> grad) const {
  const Index n = obs.cols();
  const Index d = action_size();
  ws->grad_out.resize(d, n);
  if (kind_ == PolicyKind::kCategorical) {
    // d KL(p || softmax(z)) / dz = q - p
    ws->grad_out = (ws->dist.array().exp() - old_dist.array().exp()) / double(n);
    net_.Backward(obs, &ws->net, ws->grad_out, grad);
  } else {
    Vec g_ls = Vec::Zero(d);
    for (Index j = 0; j < n; ++j)
      for (Index i = 0; i < d; ++i) {
        const double inv_var = std::exp(-2 * log_std_[i]);
        const double dm = ws->dist(i, j) - old_dist(i, j);
        ws->grad_out(i, j) = dm * inv_var / double(n);
        g_ls[i] += (1.0 - (std::exp(2 * old_dist(d + i, j)) + dm * dm) * inv_var) / double(n);
      }
    net_.Backward(obs, &ws->net, ws->grad_out, grad.head(net_.num_params()));
    grad.tail(d) = g_ls;
  }
}

void Policy::FisherVectorProduct(const Eigen::Ref<const Mat>& obs, PolicyWorkspace* ws,
                                 const Eigen::Ref<const Vec>& v, double damping, Eigen::Ref<Vec> out) const {
  FisherDataTerm(obs, ws, v, double(obs.cols()), out);
  FinishFisherVectorProduct(v, damping, out);
}

void Policy::FisherDataTerm(const Eigen::Ref<const Mat>& obs, PolicyWorkspace* ws, const Eigen::Ref<const Vec>& v,
                            double count, Eigen::Ref<Vec> out) const {
  const Index n = obs.cols();
  const Index d = action_size();
  const Index np = net_.num_params();
  ws->tangent.resize(d, n);
  ws->grad_out.resize(d, n);
  // t = J v
  net_.Jvp(obs, &ws->net, v.head(np), ws->tangent);
  if (kind_ == PolicyKind::kCategorical) {
    // M t with M = diag(p) - p p^T, the Hessian of KL(p || softmax(z)) in z; p is the same for every
    // FVP of a CG solve, so it is computed once
    if (!ws->prob_valid) {
      ws->prob = ws->dist.array().exp();
      ws->prob_valid = true;
    }
    for (Index j = 0; j < n; ++j) {
      const double pt = (ws->prob.col(j).array() * ws->tangent.col(j).array()).sum();
      ws->grad_out.col(j).array() = ws->prob.col(j).array() * (ws->tangent.col(j).array() - pt) / count;
    }
  } else {
    // M = diag(1 / sigma^2) in the mean; 2 per log-std entry (FinishFisherVectorProduct)
    for (Index i = 0; i < d; ++i) ws->grad_out.row(i) = ws->tangent.row(i) * (std::exp(-2 * log_std_[i]) / count);
  }
  // J^T (M J v)
  net_.Backward(obs, &ws->net, ws->grad_out, out.head(np));
  if (kind_ == PolicyKind::kGaussian) out.tail(d).setZero();
}

void Policy::FinishFisherVectorProduct(const Eigen::Ref<const Vec>& v, double damping, Eigen::Ref<Vec> out) const {
  if (kind_ == PolicyKind::kGaussian) out.tail(action_size()) = 2.0 * v.tail(action_size());
  out += damping * v;
}

}  // namespace thor::nn
