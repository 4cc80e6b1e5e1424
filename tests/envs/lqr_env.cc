#include "envs/lqr_env.h"

#include <cmath>
#include <limits>

#include "thor/core/check.h"
#include "thor/core/error.h"

namespace thor::testing {
namespace {

envs::EnvSpec MakeSpec(const LqrConfig& config) {
  std::string error;
  if (!config.Validate(&error)) throw Error("LQR: " + error);
  envs::EnvSpec spec;
  spec.id = "LQR-toy";
  spec.max_episode_steps = config.horizon;
  spec.reward_threshold = std::numeric_limits<double>::quiet_NaN();
  spec.reference = "tests/testing/lqr_env.h (toy task)";
  spec.reward_summary = "-(q x^2 + r u^2)";
  spec.reward_max = 0.0;
  return spec;
}

envs::Space Unbounded() {
  const double inf = std::numeric_limits<double>::infinity();
  return envs::Space::Box(Vec::Constant(1, -inf), Vec::Constant(1, inf));
}

}  // namespace

bool LqrConfig::Validate(std::string* error) const {
  auto fail = [error](const std::string& message) {
    *error = message;
    return false;
  };
  if (!std::isfinite(a)) return fail(Str("a must be finite, got ", a));
  if (!(std::isfinite(b) && b != 0)) return fail(Str("b must be finite and non-zero, got ", b));
  if (!(std::isfinite(q) && q > 0)) return fail(Str("q must be > 0, got ", q));
  if (!(std::isfinite(r) && r > 0)) return fail(Str("r must be > 0, got ", r));
  if (horizon < 1) return fail(Str("horizon must be >= 1, got ", horizon));
  if (!(std::isfinite(init_range) && init_range >= 0)) return fail(Str("init_range must be >= 0, got ", init_range));
  return true;
}

LqrEnv::LqrEnv(const LqrConfig& config) : Env(MakeSpec(config), Unbounded(), Unbounded()), config_(config) {
  // Riccati recursion backwards from P_H = 0
  const int h = config.horizon;
  const double a = config.a, b = config.b;
  p_ = Vec::Zero(h + 1);
  k_ = Vec::Zero(h);
  for (int t = h - 1; t >= 0; --t) {
    const double next = p_[t + 1];
    k_[t] = a * b * next / (config.r + b * b * next);
    p_[t] = config.q + a * a * next - a * b * next * k_[t];
  }
}

double LqrEnv::RiccatiP(int t) const {
  THOR_CHECK(t >= 0 && t <= config_.horizon);
  return p_[t];
}

double LqrEnv::OptimalGain(int t) const {
  THOR_CHECK(t >= 0 && t < config_.horizon);
  return k_[t];
}

double LqrEnv::OptimalExpectedReturn() const {
  // E[x0^2] of U(-c, c) is c^2 / 3
  return -p_[0] * config_.init_range * config_.init_range / 3.0;
}

double LqrEnv::StationaryExpectedReturn(double k) const {
  // p_t = q + r k^2 + (a - b k)^2 p_{t+1} from p_H = 0
  const double closed = config_.a - config_.b * k;
  double p = 0.0;
  for (int t = config_.horizon - 1; t >= 0; --t) p = config_.q + config_.r * k * k + closed * closed * p;
  return -p * config_.init_range * config_.init_range / 3.0;
}

void LqrEnv::SetState(const Eigen::Ref<const Vec>& state) {
  THOR_CHECK_EQ(state.size(), 1);
  x_ = state[0];
}

void LqrEnv::DoReset(Rng& rng) { x_ = rng.Uniform(-config_.init_range, config_.init_range); }

envs::StepResult LqrEnv::DoStep(const Eigen::Ref<const Vec>& action) {
  // quadratic cost of (x_t, u_t), then the linear dynamics
  const double u = action[0];
  envs::StepResult result;
  result.reward = -(config_.q * x_ * x_ + config_.r * u * u);
  x_ = config_.a * x_ + config_.b * u;
  return result;
}

}  // namespace thor::testing
