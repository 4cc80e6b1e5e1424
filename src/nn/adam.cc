#include "thor/nn/adam.h"

#include <cmath>

#include "thor/core/check.h"
#include "thor/core/error.h"

namespace thor::nn {

bool AdamConfig::Validate(std::string* error) const {
  if (!(learning_rate > 0) || !std::isfinite(learning_rate)) {
    *error = Str("learning_rate must be > 0, got ", learning_rate);
    return false;
  }
  if (!(beta1 >= 0 && beta1 < 1)) {
    *error = Str("beta1 must be in [0, 1), got ", beta1);
    return false;
  }
  if (!(beta2 >= 0 && beta2 < 1)) {
    *error = Str("beta2 must be in [0, 1), got ", beta2);
    return false;
  }
  if (!(epsilon > 0)) {
    *error = Str("epsilon must be > 0, got ", epsilon);
    return false;
  }
  return true;
}

Adam::Adam(Index num_params, const AdamConfig& config)
    : config_(config), m_(Vec::Zero(num_params)), v_(Vec::Zero(num_params)) {
  std::string error;
  THOR_CHECK_MSG(config_.Validate(&error), error);
}

void Adam::Step(const Eigen::Ref<const Vec>& grad, Eigen::Ref<Vec> params) {
  THOR_CHECK_EQ(grad.size(), m_.size());
  THOR_CHECK_EQ(params.size(), m_.size());
  ++step_;
  beta1_power_ *= config_.beta1;
  beta2_power_ *= config_.beta2;
  // biased moment estimates
  m_ = config_.beta1 * m_ + (1.0 - config_.beta1) * grad;
  v_ = config_.beta2 * v_ + (1.0 - config_.beta2) * grad.cwiseAbs2();
  // bias-corrected step
  const double c1 = 1.0 / (1.0 - beta1_power_);
  const double c2 = 1.0 / (1.0 - beta2_power_);
  params.array() -= config_.learning_rate * (c1 * m_.array()) /
                    ((c2 * v_.array()).sqrt() + config_.epsilon);
}

void Adam::Reset() {
  m_.setZero();
  v_.setZero();
  step_ = 0;
  beta1_power_ = 1.0;
  beta2_power_ = 1.0;
}

}  // namespace thor::nn
