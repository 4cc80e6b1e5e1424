#include "thor/envs/mountain_car.h"

#include <algorithm>
#include <cmath>

#include "discrete_action.h"
#include "thor/core/check.h"

namespace thor::envs {

using internal::Float32;

namespace {

Space MountainCarObservationSpace() {
  Vec low(2), high(2);
  low << Float32(MountainCar::kMinPosition), Float32(-MountainCar::kMaxSpeed);
  high << Float32(MountainCar::kMaxPosition), Float32(MountainCar::kMaxSpeed);
  return Space::Box(low, high);
}

// np.clip(v, lo, hi) on a scalar
double Clip(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }

}  // namespace

MountainCar::MountainCar(EnvSpec spec, MountainCarConfig config)
    : Env(std::move(spec), MountainCarObservationSpace(), Space::Discrete(3)), config_(config) {}

Vec MountainCar::GetState() const {
  Vec state(2);
  state << position_, velocity_;
  return state;
}

void MountainCar::SetState(const Eigen::Ref<const Vec>& state) {
  THOR_CHECK_EQ(state.size(), 2);
  position_ = state[0];
  velocity_ = state[1];
}

void MountainCar::Observe(Eigen::Ref<Vec> obs) const {
  THOR_DCHECK_EQ(obs.size(), 2);
  obs[0] = Float32(position_);
  obs[1] = Float32(velocity_);
}

std::vector<std::string> MountainCar::state_names() const { return {"position", "velocity"}; }

void MountainCar::DoReset(Rng& rng) {
  position_ = rng.Uniform(kResetLow, kResetHigh);
  velocity_ = 0.0;
}

StepResult MountainCar::DoStep(const Eigen::Ref<const Vec>& action) {
  const int a = internal::DiscreteAction(action, 3);
  // velocity first (the increment is one term), clipped; then the position with the new velocity
  velocity_ += (a - 1) * kForce + std::cos(3 * position_) * (-kGravity);
  velocity_ = Clip(velocity_, -kMaxSpeed, kMaxSpeed);
  position_ += velocity_;
  position_ = Clip(position_, kMinPosition, kMaxPosition);
  // inelastic left wall only; at the right edge the velocity is kept
  if (position_ == kMinPosition && velocity_ < 0) velocity_ = 0.0;

  StepResult result;
  result.terminated = position_ >= kGoalPosition && velocity_ >= config_.goal_velocity;
  result.reward = -1.0;
  return result;
}

}  // namespace thor::envs
