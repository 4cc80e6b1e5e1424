// InvertedPendulum-v4 / -v5 (Gymnasium 1.4.0, inverted_pendulum_v4.py / _v5.py; docs/tasks.md §6).
// A cart on a rail with a hinged pole; the action (1, in [-3, 3]) pushes the cart with 100·u N.
//   model: assets/mujoco/inverted_pendulum.xml, frame_skip 2 (dt 0.04 s), time limit 1000
//   observation (4): qpos (slider x, hinge angle), qvel
//   terminated: any observation entry non-finite, or |angle| > 0.2
//   reward: v4 1 on every step, also the terminating one; v5 1 while healthy, 0 on the terminating step
//           (info "reward_survive", v5 only)
//   reset: qpos, qvel = init + U(-reset_noise_scale, reset_noise_scale) each, reset_noise_scale 0.01
#ifndef THOR_ENVS_MUJOCO_INVERTED_PENDULUM_H_
#define THOR_ENVS_MUJOCO_INVERTED_PENDULUM_H_

#include <string>

#include "thor/envs/mujoco/mujoco_env.h"

namespace thor::envs {

struct InvertedPendulumConfig {
  int version = 5;                 // Gymnasium version, 4 or 5
  double reset_noise_scale = 0.01;  // half-width of the uniform reset noise, >= 0
  double max_angle = 0.2;          // |hinge angle| above this terminates (rad)

  bool Validate(std::string* error) const;
};

class InvertedPendulumEnv final : public MujocoEnv {
 public:
  explicit InvertedPendulumEnv(const InvertedPendulumConfig& config = {});
  static EnvSpec MakeSpec(int version);

  void Observe(Eigen::Ref<Vec> obs) const override;
  Info info() const override;

 protected:
  void DoReset(Rng& rng) override;
  StepResult DoStep(const Eigen::Ref<const Vec>& action) override;

 private:
  InvertedPendulumConfig config_;
  bool after_reset_ = true;       // info() describes a reset rather than a step
  double reward_survive_ = 0.0;  // last step's survival reward (v5 info)
};

}  // namespace thor::envs

#endif  // THOR_ENVS_MUJOCO_INVERTED_PENDULUM_H_
