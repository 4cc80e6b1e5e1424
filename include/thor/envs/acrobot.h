// Acrobot: Gymnasium 1.4.0 `AcrobotEnv` (classic_control/acrobot.py), exact to the last bit (docs/tasks.md
// §4). Two links hanging from a pivot, torque only at the elbow; swing the free end
// above the height of one link over the pivot.
//
// State (float64) theta1, theta2, dtheta1, dtheta2 (theta1 = 0 hangs down; theta2 relative to
// link 1). Observation float32 [cos θ1, sin θ1, cos θ2, sin θ2, dθ1, dθ2], Box(±(1, 1, 1, 1, 4π, 9π)).
// Action Discrete(3): torque -1, 0, +1.
// Dynamics: one classical RK4 step of 0.2 s on (θ1, θ2, dθ1, dθ2, torque) with the "book" equations
// (Sutton & Barto) by default; angles wrapped to [-π, π] by repeated ±2π, velocities clamped to
// ±4π and ±9π. Squares of state-dependent values are libm pow(x, 2.0), as numpy's scalar x**2.
// Termination: -cos θ1 - cos(θ2 + θ1) > 1 on the wrapped state. Reward: -1, or 0 on a terminal step.
// Reset: U(-0.1, 0.1)^4 rounded to float32 (thor::Rng, not numpy's stream). Gymnasium takes the
// reset observation's cos/sin of that float32 state in numpy float32 arithmetic; here they are
// taken in float64 and rounded, which can differ in the last float32 bit of the reset observation
// only (after a step, or after SetState, the state is float64 in both).
// torque_noise_max is 0 (Gymnasium's default; the noisy variant is not offered).
// Registered as Acrobot-v1 (H = 500, threshold -100); the paper also uses H = 200 (set_horizon).
#ifndef THOR_ENVS_ACROBOT_H_
#define THOR_ENVS_ACROBOT_H_

#include <array>
#include <string>
#include <vector>

#include "thor/envs/env.h"

namespace thor::envs {

enum class AcrobotDynamics { kBook, kNips };

struct AcrobotConfig {
  AcrobotDynamics dynamics = AcrobotDynamics::kBook;  // Gymnasium's book_or_nips ("book")
};

class Acrobot final : public Env {
 public:
  static constexpr double kPi = 3.141592653589793;
  static constexpr double kDt = 0.2;
  static constexpr double kLinkLength1 = 1.0;
  static constexpr double kLinkMass1 = 1.0;
  static constexpr double kLinkMass2 = 1.0;
  static constexpr double kLinkComPos1 = 0.5;
  static constexpr double kLinkComPos2 = 0.5;
  static constexpr double kLinkMoi = 1.0;
  static constexpr double kGravity = 9.8;
  static constexpr double kMaxVel1 = 4 * kPi;
  static constexpr double kMaxVel2 = 9 * kPi;
  static constexpr double kResetBound = 0.1;

  explicit Acrobot(EnvSpec spec, AcrobotConfig config = {});

  int state_dim() const override { return 4; }
  Vec GetState() const override;
  void SetState(const Eigen::Ref<const Vec>& state) override;
  void Observe(Eigen::Ref<Vec> obs) const override;
  std::vector<std::string> state_names() const override;

  const AcrobotConfig& config() const { return config_; }

 protected:
  void DoReset(Rng& rng) override;
  StepResult DoStep(const Eigen::Ref<const Vec>& action) override;

 private:
  // caches the observation of state_ and cos/sin of theta2 (reused by the next step's first stage)
  void UpdateObservation();

  AcrobotConfig config_;
  std::array<double, 4> state_{};
  std::array<double, 6> obs_{};
  double cos2_ = 1.0;  // cos(state_[1])
  double sin2_ = 0.0;  // sin(state_[1])
};

// libm pow(x, 2.0), bit for bit, without the call when x*x is certainly the same double (exposed
// for tests). GCC would rewrite a plain pow(x, 2.0) as x*x, which differs in ~0.1% of cases.
double LibmSquare(double x);

}  // namespace thor::envs

#endif  // THOR_ENVS_ACROBOT_H_
