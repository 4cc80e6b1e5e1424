#include "thor/envs/cartpole.h"

#include <cmath>
#include <limits>

#include "discrete_action.h"
#include "thor/core/check.h"

namespace thor::envs {

using internal::Float32;

namespace {

Space CartPoleObservationSpace() {
  const double inf = std::numeric_limits<double>::infinity();
  Vec high(4);
  high << Float32(CartPole::kXThreshold * 2), inf, Float32(CartPole::kThetaThreshold * 2), inf;
  return Space::Box(-high, high);
}

}  // namespace

CartPole::CartPole(EnvSpec spec, CartPoleConfig config)
    : Env(std::move(spec), CartPoleObservationSpace(), Space::Discrete(2)), config_(config) {}

Vec CartPole::GetState() const { return Eigen::Map<const Vec>(state_.data(), 4); }

void CartPole::SetState(const Eigen::Ref<const Vec>& state) {
  THOR_CHECK_EQ(state.size(), 4);
  for (int i = 0; i < 4; ++i) state_[i] = state[i];
}

void CartPole::Observe(Eigen::Ref<Vec> obs) const {
  THOR_DCHECK_EQ(obs.size(), 4);
  for (int i = 0; i < 4; ++i) obs[i] = Float32(state_[i]);
}

std::vector<std::string> CartPole::state_names() const {
  return {"x", "x_dot", "theta", "theta_dot"};
}

void CartPole::DoReset(Rng& rng) {
  for (double& s : state_) s = rng.Uniform(-kResetBound, kResetBound);
  steps_beyond_terminated_ = -1;
}

StepResult CartPole::DoStep(const Eigen::Ref<const Vec>& action) {
  const int a = internal::DiscreteAction(action, 2);
  double x = state_[0], x_dot = state_[1], theta = state_[2], theta_dot = state_[3];

  // accelerations (docs/tasks.md §2; products left to right as in Gymnasium, np.square(v) = v*v)
  const double force = a == 1 ? kForceMag : -kForceMag;
  const double costheta = std::cos(theta);
  const double sintheta = std::sin(theta);
  const double temp = (force + kPoleMassLength * (theta_dot * theta_dot) * sintheta) / kTotalMass;
  const double thetaacc = (kGravity * sintheta - costheta * temp) /
                          (kLength * (4.0 / 3.0 - kMassPole * (costheta * costheta) / kTotalMass));
  const double xacc = temp - kPoleMassLength * thetaacc * costheta / kTotalMass;

  // integration: explicit Euler by default (positions use the old velocities)
  if (!config_.semi_implicit_euler) {
    x = x + kTau * x_dot;
    x_dot = x_dot + kTau * xacc;
    theta = theta + kTau * theta_dot;
    theta_dot = theta_dot + kTau * thetaacc;
  } else {
    x_dot = x_dot + kTau * xacc;
    x = x + kTau * x_dot;
    theta_dot = theta_dot + kTau * thetaacc;
    theta = theta + kTau * theta_dot;
  }
  state_ = {x, x_dot, theta, theta_dot};

  // termination on the float64 state; reward 1 up to and including the terminating step, then 0
  StepResult result;
  result.terminated =
      x < -kXThreshold || x > kXThreshold || theta < -kThetaThreshold || theta > kThetaThreshold;
  const bool sutton_barto = config_.sutton_barto_reward;
  if (!result.terminated) {
    result.reward = sutton_barto ? 0.0 : 1.0;
  } else if (steps_beyond_terminated_ < 0) {
    steps_beyond_terminated_ = 0;
    result.reward = sutton_barto ? -1.0 : 1.0;
  } else {
    ++steps_beyond_terminated_;
    result.reward = sutton_barto ? -1.0 : 0.0;
  }
  return result;
}

}  // namespace thor::envs
