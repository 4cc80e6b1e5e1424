#include "thor/envs/mujoco/swimmer.h"

#include <cmath>

#include "config_check.h"

namespace thor::envs {

namespace {
constexpr int kFrameSkip = 4;
}  // namespace

bool SwimmerConfig::Validate(std::string* error) const {
  return internal::ValidVersion(version, error) &&
         internal::Expect(std::isfinite(forward_reward_weight), error,
                          Str("forward_reward_weight must be finite, got ", forward_reward_weight)) &&
         internal::NonNegative(ctrl_cost_weight, "ctrl_cost_weight", error) &&
         internal::NonNegative(reset_noise_scale, "reset_noise_scale", error);
}

EnvSpec SwimmerEnv::MakeSpec(int version) {
  EnvSpec spec;
  spec.id = Str("Swimmer-v", version);
  spec.max_episode_steps = 1000;
  spec.reward_threshold = 360.0;
  spec.reference = Str("Gymnasium 1.4.0 swimmer_v", version, ".py on MuJoCo 2.2.2 (docs/tasks.md §8)");
  spec.reward_summary = "x_velocity - 1e-4 sum(action^2) (raw action); never terminates";
  return spec;
}

SwimmerEnv::SwimmerEnv(const SwimmerConfig& config)
    : MujocoEnv(MakeSpec(internal::Validated(config, "Swimmer").version), LoadMujocoModel("swimmer.xml"),
                kFrameSkip, /*obs_dim=*/config.exclude_current_positions ? 8 : 10),
      config_(config) {
  if (model()->nq != 5 || model()->nv != 5 || model()->nu != 2)
    throw Error("swimmer.xml: expected 5 joints and 2 actuators");
}

void SwimmerEnv::Observe(Eigen::Ref<Vec> obs) const {
  const int skip = config_.exclude_current_positions ? 2 : 0;
  const int nq = model()->nq - skip;
  obs.head(nq) = qpos().tail(nq);
  obs.tail(model()->nv) = qvel();
}

void SwimmerEnv::DoReset(Rng& rng) {
  after_reset_ = true;
  x_velocity_ = y_velocity_ = forward_reward_ = ctrl_cost_ = 0.0;
  ResetUniform(rng, config_.reset_noise_scale);
}

StepResult SwimmerEnv::DoStep(const Eigen::Ref<const Vec>& action) {
  const double x_before = data()->qpos[0];
  const double y_before = data()->qpos[1];
  DoSimulation(action);
  // velocity of the torso frame origin over the step
  x_velocity_ = (data()->qpos[0] - x_before) / dt();
  y_velocity_ = (data()->qpos[1] - y_before) / dt();
  forward_reward_ = config_.forward_reward_weight * x_velocity_;
  // control cost on the raw action (the physics saw it clamped)
  ctrl_cost_ = config_.ctrl_cost_weight * SumOfSquares(action);
  after_reset_ = false;
  StepResult result;
  result.reward = forward_reward_ - ctrl_cost_;
  return result;
}

Info SwimmerEnv::info() const {
  const double x = data()->qpos[0];
  const double y = data()->qpos[1];
  if (config_.version == 4) {
    if (after_reset_) return {};
    return {{"reward_fwd", forward_reward_}, {"reward_ctrl", -ctrl_cost_},
            {"x_position", x},               {"y_position", y},
            {"distance_from_origin", std::sqrt(x * x + y * y)},
            {"x_velocity", x_velocity_},     {"y_velocity", y_velocity_},
            {"forward_reward", forward_reward_}};
  }
  // v5 measures the distance from the initial position qpos0[0:2]
  const double dx = x - init_qpos()[0];
  const double dy = y - init_qpos()[1];
  const double distance = std::sqrt(dx * dx + dy * dy);
  if (after_reset_) return {{"x_position", x}, {"y_position", y}, {"distance_from_origin", distance}};
  return {{"x_position", x},           {"y_position", y},
          {"distance_from_origin", distance},
          {"x_velocity", x_velocity_}, {"y_velocity", y_velocity_},
          {"reward_forward", forward_reward_}, {"reward_ctrl", -ctrl_cost_}};
}

}  // namespace thor::envs
