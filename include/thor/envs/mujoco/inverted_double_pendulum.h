// InvertedDoublePendulum-v4 / -v5 (Gymnasium 1.4.0, inverted_double_pendulum_v4.py / _v5.py; docs/tasks.md
// §7). A cart on a rail with two hinged poles; the action (1, in [-1, 1]) pushes the cart with 500·u N.
//   model: assets/mujoco/inverted_double_pendulum.xml, frame_skip 5 (dt 0.05 s), time limit 1000
//   observation: x, sin(hinge, hinge2), cos(hinge, hinge2), clip(qvel, ±10) (3), clip(qfrc_constraint, ±10):
//                v4 all 3 entries (11 in total), v5 only the slider's (9)
//   tip (x, y) = world x and z of site "tip", read after mj_step, i.e. from the last RK4 stage
//   reward: alive - (0.01·x² + (y - 2)²) - (1e-3·v1² + 5e-3·v2²), v1, v2 = hinge rates (unclipped);
//           alive = 10 on every step in v4, 10·(not terminated) in v5 (info keys reward_survive,
//           distance_penalty, velocity_penalty, v5 only, penalties negated as in Gymnasium)
//   terminated: y <= 1
//   reset: qpos = init + U(-0.1, 0.1), qvel = init + 0.1·N(0, 1) (reset_noise_scale 0.1)
// The squares of the penalties are libm pow(x, 2.0), as numpy-scalar `x**2` (docs/tasks.md §12.13).
#ifndef THOR_ENVS_MUJOCO_INVERTED_DOUBLE_PENDULUM_H_
#define THOR_ENVS_MUJOCO_INVERTED_DOUBLE_PENDULUM_H_

#include <string>

#include "thor/envs/mujoco/mujoco_env.h"

namespace thor::envs {

struct InvertedDoublePendulumConfig {
  int version = 5;                 // Gymnasium version, 4 or 5
  double healthy_reward = 10.0;    // alive bonus per step
  double reset_noise_scale = 0.1;  // uniform half-width on qpos, normal std on qvel, >= 0

  bool Validate(std::string* error) const;
};

class InvertedDoublePendulumEnv final : public MujocoEnv {
 public:
  explicit InvertedDoublePendulumEnv(const InvertedDoublePendulumConfig& config = {});
  static EnvSpec MakeSpec(int version);

  void Observe(Eigen::Ref<Vec> obs) const override;
  Info info() const override;

 protected:
  void DoReset(Rng& rng) override;
  StepResult DoStep(const Eigen::Ref<const Vec>& action) override;

 private:
  InvertedDoublePendulumConfig config_;
  int tip_site_ = -1;
  bool after_reset_ = true;       // info() describes a reset rather than a step
  double reward_survive_ = 0.0;   // last step's alive bonus
  double dist_penalty_ = 0.0;     // last step's distance penalty (positive)
  double vel_penalty_ = 0.0;      // last step's velocity penalty (positive)
};

}  // namespace thor::envs

#endif  // THOR_ENVS_MUJOCO_INVERTED_DOUBLE_PENDULUM_H_
