// Adam (Kingma & Ba, "Adam: A Method for Stochastic Optimization", ICLR 2015, Algorithm 1) on a flat
// parameter vector, with bias correction:
//   m_t = beta1 m_{t-1} + (1 - beta1) g_t,      v_t = beta2 v_{t-1} + (1 - beta2) g_t^2
//   m^_t = m_t / (1 - beta1^t),                 v^_t = v_t / (1 - beta2^t)
//   theta_t = theta_{t-1} - lr * m^_t / (sqrt(v^_t) + epsilon)
// Defaults are the paper's (lr 1e-3, beta1 0.9, beta2 0.999, epsilon 1e-8).
#ifndef THOR_NN_ADAM_H_
#define THOR_NN_ADAM_H_

#include <cstdint>
#include <string>

#include "thor/core/types.h"

namespace thor::nn {

struct AdamConfig {
  double learning_rate = 1e-3;  // step size alpha, > 0
  double beta1 = 0.9;           // first-moment decay, in [0, 1)
  double beta2 = 0.999;         // second-moment decay, in [0, 1)
  double epsilon = 1e-8;        // added to sqrt(v^), > 0

  bool Validate(std::string* error) const;
};

class Adam {
 public:
  // Optimiser for `num_params` parameters; the config must be valid (THOR_CHECK).
  Adam(Index num_params, const AdamConfig& config = {});

  // One update of `params` with the gradient `grad` of the loss (descends).
  void Step(const Eigen::Ref<const Vec>& grad, Eigen::Ref<Vec> params);
  // Forgets the moments and the step count.
  void Reset();

  int64_t step_count() const { return step_; }
  const Vec& first_moment() const { return m_; }
  const Vec& second_moment() const { return v_; }
  const AdamConfig& config() const { return config_; }

 private:
  AdamConfig config_;
  Vec m_;
  Vec v_;
  int64_t step_ = 0;
  double beta1_power_ = 1.0;  // beta1^t
  double beta2_power_ = 1.0;  // beta2^t
};

}  // namespace thor::nn

#endif  // THOR_NN_ADAM_H_
