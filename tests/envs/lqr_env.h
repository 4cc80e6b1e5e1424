// LQR: a one-dimensional linear-quadratic regulator with a finite horizon, a toy task whose optimal
// return is known exactly, so a learning test can set its threshold from it. State x, action u (Box(1),
// unbounded: the dynamics take the action as given), observation x.
//   dynamics  x_{t+1} = a x_t + b u_t
//   reward    r_t = -(q x_t^2 + r u_t^2)          (cost = -reward)
//   start     x_0 ~ U(-init_range, init_range);   never terminates; time limit H; no terminal cost.
// The optimal cost-to-go is V_t(x) = P_t x^2 with the Riccati recursion, from P_H = 0:
//   K_t = a b P_{t+1} / (r + b^2 P_{t+1}),   P_t = q + a^2 P_{t+1} - a b P_{t+1} K_t,
// and the optimal action u_t = -K_t x_t. The optimal expected return from the start distribution is
// -P_0 E[x_0^2] = -P_0 init_range^2 / 3. A stationary feedback u = -k x has cost-to-go p_t(k) x^2 with
// p_t = q + r k^2 + (a - b k)^2 p_{t+1}, p_H = 0 (the time-independent policy a plain MLP on x can
// represent). Defaults: a = 1, b = 0.5, q = 1, r = 0.1, H = 20, init_range = 1.
#ifndef THOR_TESTS_ENVS_LQR_ENV_H_
#define THOR_TESTS_ENVS_LQR_ENV_H_

#include <string>

#include "thor/envs/env.h"

namespace thor::testing {

struct LqrConfig {
  double a = 1.0;           // state transition
  double b = 0.5;           // control gain
  double q = 1.0;           // state cost weight (> 0)
  double r = 0.1;           // control cost weight (> 0)
  int horizon = 20;         // H
  double init_range = 1.0;  // x_0 ~ U(-init_range, init_range)

  // False (with a message naming the field) unless b != 0, q > 0, r > 0, horizon >= 1, init_range >= 0.
  bool Validate(std::string* error) const;
};

class LqrEnv final : public envs::Env {
 public:
  // Throws thor::Error if `config` does not validate.
  explicit LqrEnv(const LqrConfig& config = {});

  // Riccati coefficient P_t (optimal cost-to-go P_t x^2 from step t), t in [0, H]; P_H = 0.
  double RiccatiP(int t) const;
  // Optimal gain K_t (u_t = -K_t x_t), t in [0, H).
  double OptimalGain(int t) const;
  // Optimal return from x at step 0, -P_0 x^2, and its mean over the start distribution.
  double OptimalReturn(double x0) const { return -RiccatiP(0) * x0 * x0; }
  double OptimalExpectedReturn() const;
  // Expected return of the stationary feedback u = -k x from the start distribution.
  double StationaryExpectedReturn(double k) const;

  int state_dim() const override { return 1; }
  Vec GetState() const override { return Vec::Constant(1, x_); }
  void SetState(const Eigen::Ref<const Vec>& state) override;
  void Observe(Eigen::Ref<Vec> obs) const override { obs[0] = x_; }

 protected:
  void DoReset(Rng& rng) override;
  envs::StepResult DoStep(const Eigen::Ref<const Vec>& action) override;

 private:
  LqrConfig config_;
  Vec p_;  // P_0 .. P_H
  Vec k_;  // K_0 .. K_{H-1}
  double x_ = 0.0;
};

}  // namespace thor::testing

#endif  // THOR_TESTS_ENVS_LQR_ENV_H_
