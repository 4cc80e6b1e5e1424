// Swimmer-v4 / -v5 (Gymnasium 1.4.0, swimmer_v4.py / _v5.py; docs/tasks.md §8). Three capsules in a
// viscous fluid; the action (2, in [-1, 1]) gives torques 150·u N·m on the two joints between segments.
//   model: assets/mujoco/swimmer.xml, frame_skip 4 (dt 0.04 s), time limit 1000
//   observation: qpos[2:] (3) then qvel (5) = 8; with exclude_current_positions = false, all qpos (10)
//   reward: forward_reward_weight·x_velocity - ctrl_cost_weight·Σ action² (the raw action), weights 1, 1e-4;
//           x_velocity = (qpos[0] after - before) / dt (slider1: the torso frame origin)
//   terminated: never
//   reset: qpos, qvel = init + U(-0.1, 0.1) each (reset_noise_scale 0.1)
//   info: v4 reward_fwd, reward_ctrl, x_position, y_position, distance_from_origin, x_velocity,
//         y_velocity, forward_reward; v5 reward_forward, reward_ctrl, x/y_position, distance_from_origin,
//         x/y_velocity (and x/y_position, distance_from_origin after a reset)
// v4 and v5 have the same dynamics, observations and rewards; only info differs.
#ifndef THOR_ENVS_MUJOCO_SWIMMER_H_
#define THOR_ENVS_MUJOCO_SWIMMER_H_

#include <string>

#include "thor/envs/mujoco/mujoco_env.h"

namespace thor::envs {

struct SwimmerConfig {
  int version = 5;                        // Gymnasium version, 4 or 5
  double forward_reward_weight = 1.0;     // weight of x_velocity
  double ctrl_cost_weight = 1e-4;         // weight of Σ action², >= 0
  double reset_noise_scale = 0.1;         // half-width of the uniform reset noise, >= 0
  bool exclude_current_positions = true;  // drop qpos[0:2] from the observation

  bool Validate(std::string* error) const;
};

class SwimmerEnv final : public MujocoEnv {
 public:
  explicit SwimmerEnv(const SwimmerConfig& config = {});
  static EnvSpec MakeSpec(int version);

  void Observe(Eigen::Ref<Vec> obs) const override;
  Info info() const override;

 protected:
  void DoReset(Rng& rng) override;
  StepResult DoStep(const Eigen::Ref<const Vec>& action) override;

 private:
  SwimmerConfig config_;
  bool after_reset_ = true;  // info() describes a reset rather than a step
  double x_velocity_ = 0.0;
  double y_velocity_ = 0.0;
  double forward_reward_ = 0.0;
  double ctrl_cost_ = 0.0;
};

}  // namespace thor::envs

#endif  // THOR_ENVS_MUJOCO_SWIMMER_H_
