// CartPole: Gymnasium 1.4.0 `CartPoleEnv` (classic_control/cartpole.py), exact to the last bit
// (docs/tasks.md §2). A pole hinged on a cart on a frictionless track; push the cart left or
// right with a force of 10 N to keep the pole upright.
//
// State (float64) x, x_dot, theta, theta_dot; theta = 0 is upright. Observation = float32(state),
// Box(±(4.8, inf, 0.41887903, inf)). Action Discrete(2): 0 pushes left, 1 pushes right.
// Dynamics: explicit Euler with tau = 0.02 (positions advance with the old velocities).
// Termination: |x| > 2.4 or |theta| > 12·2π/360, on the float64 state.
// Reward: 1 on every step, also the terminating one; 0 on every further step after termination
// (until reset). With `sutton_barto_reward`: 0 per non-terminal step, -1 on and after termination.
// Registered as CartPole-v1 (H = 500, threshold 475) and CartPole-v0 (H = 200, threshold 195).
#ifndef THOR_ENVS_CARTPOLE_H_
#define THOR_ENVS_CARTPOLE_H_

#include <array>
#include <string>
#include <vector>

#include "thor/envs/env.h"

namespace thor::envs {

struct CartPoleConfig {
  bool sutton_barto_reward = false;  // Gymnasium's `sutton_barto_reward` constructor argument
  bool semi_implicit_euler = false;  // kinematics_integrator != "euler" (not the default)
};

class CartPole final : public Env {
 public:
  static constexpr double kGravity = 9.8;
  static constexpr double kMassCart = 1.0;
  static constexpr double kMassPole = 0.1;
  static constexpr double kTotalMass = kMassPole + kMassCart;
  static constexpr double kLength = 0.5;  // half the pole length
  static constexpr double kPoleMassLength = kMassPole * kLength;
  static constexpr double kForceMag = 10.0;
  static constexpr double kTau = 0.02;
  // 12 * 2 * pi / 360 evaluated left to right, as Gymnasium does (math.radians(12) differs)
  static constexpr double kThetaThreshold = 12 * 2 * 3.141592653589793 / 360;
  static constexpr double kXThreshold = 2.4;
  static constexpr double kResetBound = 0.05;

  explicit CartPole(EnvSpec spec, CartPoleConfig config = {});

  int state_dim() const override { return 4; }
  Vec GetState() const override;
  // Sets (x, x_dot, theta, theta_dot), like assigning env.unwrapped.state in Gymnasium: the
  // count of steps past termination is kept.
  void SetState(const Eigen::Ref<const Vec>& state) override;
  void Observe(Eigen::Ref<Vec> obs) const override;
  std::vector<std::string> state_names() const override;

  const CartPoleConfig& config() const { return config_; }

 protected:
  void DoReset(Rng& rng) override;
  StepResult DoStep(const Eigen::Ref<const Vec>& action) override;

 private:
  CartPoleConfig config_;
  std::array<double, 4> state_{};
  int steps_beyond_terminated_ = -1;  // Gymnasium's steps_beyond_terminated; -1 is None
};

}  // namespace thor::envs

#endif  // THOR_ENVS_CARTPOLE_H_
