// Hopper-v4 / -v5 (Gymnasium 1.4.0, hopper_v4.py / _v5.py; docs/tasks.md §9). A planar one-legged
// robot; the action (3, in [-1, 1]) gives torques 200·u N·m on the thigh, leg and foot joints.
//   model: assets/mujoco/hopper.xml, frame_skip 4 (dt 0.008 s), time limit 1000
//   observation: qpos[1:] (5) then clip(qvel, ±10) (6) = 11; all qpos (12) with
//                exclude_current_positions = false
//   healthy: every entry of (qpos[2:], qvel) in (-100, 100) (unclipped velocities), z = qpos[1] in
//            (0.7, inf), angle = qpos[2] in (-0.2, 0.2); all bounds strict
//   reward: forward_reward_weight·x_velocity + healthy_reward - ctrl_cost_weight·Σ action² (raw action),
//           weights 1, 1, 1e-3; x_velocity = (qpos[0] after - before) / dt; the healthy reward is
//           v4: healthy_reward·(healthy or terminate_when_unhealthy), i.e. also on the terminating step;
//           v5: healthy_reward·healthy, 0 on the terminating step
//   terminated: not healthy (if terminate_when_unhealthy, the default)
//   reset: qpos = qpos0 + U(-5e-3, 5e-3), qvel = U(-5e-3, 5e-3) (reset_noise_scale 5e-3)
//   info: v4 x_position, x_velocity; v5 adds reward_forward, reward_ctrl, reward_survive,
//         z_distance_from_origin (x_position and z_distance_from_origin after a reset)
#ifndef THOR_ENVS_MUJOCO_HOPPER_H_
#define THOR_ENVS_MUJOCO_HOPPER_H_

#include <limits>
#include <string>

#include "thor/envs/mujoco/mujoco_env.h"

namespace thor::envs {

struct HopperConfig {
  int version = 5;                                      // Gymnasium version, 4 or 5
  double forward_reward_weight = 1.0;                   // weight of x_velocity
  double ctrl_cost_weight = 1e-3;                       // weight of Σ action², >= 0
  double healthy_reward = 1.0;                          // reward per healthy step
  bool terminate_when_unhealthy = true;                 // end the episode when unhealthy
  double healthy_state_min = -100.0;                    // open bounds on (qpos[2:], qvel)
  double healthy_state_max = 100.0;
  double healthy_z_min = 0.7;                           // open bounds on the torso height qpos[1]
  double healthy_z_max = std::numeric_limits<double>::infinity();
  double healthy_angle_min = -0.2;                      // open bounds on the torso angle qpos[2]
  double healthy_angle_max = 0.2;
  double reset_noise_scale = 5e-3;                      // half-width of the uniform reset noise, >= 0
  bool exclude_current_positions = true;                // drop qpos[0] from the observation

  bool Validate(std::string* error) const;
};

class HopperEnv final : public MujocoEnv {
 public:
  explicit HopperEnv(const HopperConfig& config = {});
  static EnvSpec MakeSpec(int version);

  void Observe(Eigen::Ref<Vec> obs) const override;
  Info info() const override;
  // The health test on the current state.
  bool IsHealthy() const;

 protected:
  void DoReset(Rng& rng) override;
  StepResult DoStep(const Eigen::Ref<const Vec>& action) override;

 private:
  HopperConfig config_;
  bool after_reset_ = true;  // info() describes a reset rather than a step
  double x_velocity_ = 0.0;
  double forward_reward_ = 0.0;
  double ctrl_cost_ = 0.0;
  double healthy_reward_ = 0.0;
};

}  // namespace thor::envs

#endif  // THOR_ENVS_MUJOCO_HOPPER_H_
