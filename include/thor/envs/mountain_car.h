// MountainCar: Gymnasium 1.4.0 `MountainCarEnv` (classic_control/mountain_car.py), exact to the last
// bit (docs/tasks.md §3). An under-powered car in a valley must rock back and forth to reach
// the flag on the right hill.
//
// State (float64) position, velocity. Observation = float32(state), Box([-1.2, -0.07], [0.6, 0.07]).
// Action Discrete(3): 0 accelerates left, 1 does not push, 2 accelerates right.
// Dynamics: velocity += (a - 1)·0.001 + cos(3·position)·(-0.0025), clipped to ±0.07; position +=
// new velocity, clipped to [-1.2, 0.6]; at the left wall a negative velocity is zeroed (the right
// edge keeps it). Termination: position >= 0.5 and velocity >= goal_velocity (default 0).
// Reward: -1 on every step, including the terminating one and any step after it.
// Registered as MountainCar-v0 (H = 200, threshold -110).
#ifndef THOR_ENVS_MOUNTAIN_CAR_H_
#define THOR_ENVS_MOUNTAIN_CAR_H_

#include <string>
#include <vector>

#include "thor/envs/env.h"

namespace thor::envs {

struct MountainCarConfig {
  double goal_velocity = 0.0;  // Gymnasium's `goal_velocity` constructor argument

  // False (with a message naming the field) if goal_velocity is not finite.
  bool Validate(std::string* error) const;
};

class MountainCar final : public Env {
 public:
  static constexpr double kMinPosition = -1.2;
  static constexpr double kMaxPosition = 0.6;
  static constexpr double kMaxSpeed = 0.07;
  static constexpr double kGoalPosition = 0.5;
  static constexpr double kForce = 0.001;
  static constexpr double kGravity = 0.0025;
  static constexpr double kResetLow = -0.6;
  static constexpr double kResetHigh = -0.4;

  // Throws thor::Error if `config` does not validate.
  explicit MountainCar(EnvSpec spec, MountainCarConfig config = {});

  int state_dim() const override { return 2; }
  Vec GetState() const override;
  void SetState(const Eigen::Ref<const Vec>& state) override;
  void Observe(Eigen::Ref<Vec> obs) const override;
  std::vector<std::string> state_names() const override;

  const MountainCarConfig& config() const { return config_; }

 protected:
  void DoReset(Rng& rng) override;
  StepResult DoStep(const Eigen::Ref<const Vec>& action) override;

 private:
  MountainCarConfig config_;
  double position_ = 0.0;
  double velocity_ = 0.0;
};

}  // namespace thor::envs

#endif  // THOR_ENVS_MOUNTAIN_CAR_H_
