#include "thor/envs/mujoco/inverted_double_pendulum.h"

#include <algorithm>
#include <cmath>

#include "config_check.h"
#include "thor/core/check.h"

namespace thor::envs {

namespace {
constexpr int kFrameSkip = 5;
constexpr double kClip = 10.0;             // bound on the observed velocities and constraint forces
constexpr double kTargetHeight = 2.0;      // the distance penalty pulls the tip towards y = 2
constexpr double kMinTipHeight = 1.0;      // terminated once the tip is at or below this
constexpr double kDistWeightX = 0.01;
constexpr double kVelWeight1 = 1e-3;
constexpr double kVelWeight2 = 5e-3;

double Clip(double x) { return std::clamp(x, -kClip, kClip); }
}  // namespace

bool InvertedDoublePendulumConfig::Validate(std::string* error) const {
  return internal::ValidVersion(version, error) &&
         internal::Expect(std::isfinite(healthy_reward), error,
                          Str("healthy_reward must be finite, got ", healthy_reward)) &&
         internal::NonNegative(reset_noise_scale, "reset_noise_scale", error);
}

EnvSpec InvertedDoublePendulumEnv::MakeSpec(int version) {
  EnvSpec spec;
  spec.id = Str("InvertedDoublePendulum-v", version);
  spec.max_episode_steps = 1000;
  spec.reward_threshold = 9100.0;
  spec.reference =
      Str("Gymnasium 1.4.0 inverted_double_pendulum_v", version, ".py on MuJoCo 2.2.2 (docs/tasks.md §7)");
  spec.reward_summary = version == 4
      ? "10 - 0.01 x^2 - (y - 2)^2 - 1e-3 w1^2 - 5e-3 w2^2 (tip x, y; alive bonus also on the terminating step)"
      : "10 (0 on the terminating step) - 0.01 x^2 - (y - 2)^2 - 1e-3 w1^2 - 5e-3 w2^2 (tip x, y)";
  return spec;
}

InvertedDoublePendulumEnv::InvertedDoublePendulumEnv(const InvertedDoublePendulumConfig& config)
    : MujocoEnv(MakeSpec(internal::Validated(config, "InvertedDoublePendulum").version),
                LoadMujocoModel("inverted_double_pendulum.xml"), kFrameSkip,
                /*obs_dim=*/config.version == 4 ? 11 : 9),
      config_(config) {
  tip_site_ = mj_name2id(model(), mjOBJ_SITE, "tip");
  if (tip_site_ < 0 || model()->nq != 3 || model()->nv != 3 || model()->nu != 1)
    throw Error("inverted_double_pendulum.xml: expected 3 joints, 1 actuator and a site named 'tip'");
}

void InvertedDoublePendulumEnv::Observe(Eigen::Ref<Vec> obs) const {
  const mjData* d = data();
  obs[0] = d->qpos[0];
  obs[1] = std::sin(d->qpos[1]);
  obs[2] = std::sin(d->qpos[2]);
  obs[3] = std::cos(d->qpos[1]);
  obs[4] = std::cos(d->qpos[2]);
  for (int i = 0; i < 3; ++i) obs[5 + i] = Clip(d->qvel[i]);
  // constraint forces as left by the last RK4 stage; v5 keeps only the slider's
  const int num_forces = config_.version == 4 ? 3 : 1;
  for (int i = 0; i < num_forces; ++i) obs[8 + i] = Clip(d->qfrc_constraint[i]);
}

void InvertedDoublePendulumEnv::DoReset(Rng& rng) {
  after_reset_ = true;
  reward_survive_ = dist_penalty_ = vel_penalty_ = 0.0;
  ResetUniformNormal(rng, config_.reset_noise_scale);
}

StepResult InvertedDoublePendulumEnv::DoStep(const Eigen::Ref<const Vec>& action) {
  using internal::PowSquare;
  DoSimulation(action);
  after_reset_ = false;
  // the tip's world x and z (called y), straight from mjData after mj_step (last RK4 stage)
  const double x = data()->site_xpos[3 * tip_site_];
  const double y = data()->site_xpos[3 * tip_site_ + 2];
  StepResult result;
  result.terminated = y <= kMinTipHeight;
  // penalties on the tip's distance to the target and on the hinge rates
  const double v1 = data()->qvel[1];
  const double v2 = data()->qvel[2];
  dist_penalty_ = kDistWeightX * PowSquare(x) + PowSquare(y - kTargetHeight);
  vel_penalty_ = kVelWeight1 * PowSquare(v1) + kVelWeight2 * PowSquare(v2);
  // v4 pays the alive bonus on the failing step too, v5 does not
  reward_survive_ = (config_.version == 4 || !result.terminated) ? config_.healthy_reward : 0.0;
  result.reward = reward_survive_ - dist_penalty_ - vel_penalty_;
  return result;
}

Info InvertedDoublePendulumEnv::info() const {
  // v4 reports nothing, v5 the reward terms of a step (nothing after a reset)
  if (config_.version == 4 || after_reset_) return {};
  return {{"reward_survive", reward_survive_},
          {"distance_penalty", -dist_penalty_},
          {"velocity_penalty", -vel_penalty_}};
}

}  // namespace thor::envs
