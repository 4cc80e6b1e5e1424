#include "thor/envs/mujoco/hopper.h"

#include <algorithm>
#include <cmath>

#include "config_check.h"

namespace thor::envs {

namespace {
constexpr int kFrameSkip = 4;
constexpr double kVelocityClip = 10.0;  // bound on the observed velocities
}  // namespace

bool HopperConfig::Validate(std::string* error) const {
  using internal::Expect;
  return internal::ValidVersion(version, error) &&
         Expect(std::isfinite(forward_reward_weight), error,
                Str("forward_reward_weight must be finite, got ", forward_reward_weight)) &&
         internal::NonNegative(ctrl_cost_weight, "ctrl_cost_weight", error) &&
         Expect(std::isfinite(healthy_reward), error, Str("healthy_reward must be finite, got ", healthy_reward)) &&
         Expect(healthy_state_min < healthy_state_max, error,
                Str("healthy_state_min must be < healthy_state_max, got ", healthy_state_min, " and ",
                    healthy_state_max)) &&
         Expect(healthy_z_min < healthy_z_max, error,
                Str("healthy_z_min must be < healthy_z_max, got ", healthy_z_min, " and ", healthy_z_max)) &&
         Expect(healthy_angle_min < healthy_angle_max, error,
                Str("healthy_angle_min must be < healthy_angle_max, got ", healthy_angle_min, " and ",
                    healthy_angle_max)) &&
         internal::NonNegative(reset_noise_scale, "reset_noise_scale", error);
}

EnvSpec HopperEnv::MakeSpec(int version) {
  EnvSpec spec;
  spec.id = Str("Hopper-v", version);
  spec.max_episode_steps = 1000;
  spec.reward_threshold = 3800.0;
  spec.reference = Str("Gymnasium 1.4.0 hopper_v", version, ".py on MuJoCo 2.2.2 (docs/tasks.md §9)");
  spec.reward_summary = version == 4
      ? "x_velocity + 1 - 1e-3 sum(action^2) (raw action); the healthy bonus also on the terminating step"
      : "x_velocity + 1 (0 on the terminating step) - 1e-3 sum(action^2) (raw action)";
  return spec;
}

HopperEnv::HopperEnv(const HopperConfig& config)
    : MujocoEnv(MakeSpec(internal::Validated(config, "Hopper").version), LoadMujocoModel("hopper.xml"),
                kFrameSkip, /*obs_dim=*/config.exclude_current_positions ? 11 : 12),
      config_(config) {
  if (model()->nq != 6 || model()->nv != 6 || model()->nu != 3)
    throw Error("hopper.xml: expected 6 joints and 3 actuators");
}

bool HopperEnv::IsHealthy() const {
  const mjData* d = data();
  // (qpos[2:], qvel) strictly inside the state bounds (false for NaN)
  bool healthy_state = true;
  auto inside = [this](double v) { return config_.healthy_state_min < v && v < config_.healthy_state_max; };
  for (int i = 2; i < model()->nq; ++i) healthy_state = healthy_state && inside(d->qpos[i]);
  for (int i = 0; i < model()->nv; ++i) healthy_state = healthy_state && inside(d->qvel[i]);
  const double z = d->qpos[1];
  const double angle = d->qpos[2];
  const bool healthy_z = config_.healthy_z_min < z && z < config_.healthy_z_max;
  const bool healthy_angle = config_.healthy_angle_min < angle && angle < config_.healthy_angle_max;
  return healthy_state && healthy_z && healthy_angle;
}

void HopperEnv::Observe(Eigen::Ref<Vec> obs) const {
  const int skip = config_.exclude_current_positions ? 1 : 0;
  const int nq = model()->nq - skip;
  obs.head(nq) = qpos().tail(nq);
  for (int i = 0; i < model()->nv; ++i) obs[nq + i] = std::clamp(data()->qvel[i], -kVelocityClip, kVelocityClip);
}

void HopperEnv::DoReset(Rng& rng) {
  after_reset_ = true;
  x_velocity_ = forward_reward_ = ctrl_cost_ = healthy_reward_ = 0.0;
  ResetUniform(rng, config_.reset_noise_scale);
}

StepResult HopperEnv::DoStep(const Eigen::Ref<const Vec>& action) {
  const double x_before = data()->qpos[0];
  DoSimulation(action);
  x_velocity_ = (data()->qpos[0] - x_before) / dt();
  forward_reward_ = config_.forward_reward_weight * x_velocity_;
  // control cost on the raw action (the physics saw it clamped)
  ctrl_cost_ = config_.ctrl_cost_weight * SumOfSquares(action);
  // v4 pays the healthy bonus whenever unhealthy states terminate, so also on the failing step
  const bool healthy = IsHealthy();
  const bool paid = config_.version == 4 ? (healthy || config_.terminate_when_unhealthy) : healthy;
  healthy_reward_ = paid ? config_.healthy_reward : 0.0;
  after_reset_ = false;
  StepResult result;
  result.reward = (forward_reward_ + healthy_reward_) - ctrl_cost_;
  result.terminated = !healthy && config_.terminate_when_unhealthy;
  return result;
}

Info HopperEnv::info() const {
  const double x = data()->qpos[0];
  const double z_distance = data()->qpos[1] - init_qpos()[1];
  if (config_.version == 4) {
    if (after_reset_) return {};
    return {{"x_position", x}, {"x_velocity", x_velocity_}};
  }
  if (after_reset_) return {{"x_position", x}, {"z_distance_from_origin", z_distance}};
  return {{"reward_forward", forward_reward_}, {"reward_ctrl", -ctrl_cost_},
          {"reward_survive", healthy_reward_}, {"x_position", x},
          {"z_distance_from_origin", z_distance}, {"x_velocity", x_velocity_}};
}

}  // namespace thor::envs
