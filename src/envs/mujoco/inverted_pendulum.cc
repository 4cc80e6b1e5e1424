#include "thor/envs/mujoco/inverted_pendulum.h"

#include <cmath>

#include "config_check.h"

namespace thor::envs {

namespace {
constexpr int kObsDim = 4;
constexpr int kFrameSkip = 2;
}  // namespace

bool InvertedPendulumConfig::Validate(std::string* error) const {
  using internal::Expect;
  return internal::ValidVersion(version, error) &&
         internal::NonNegative(reset_noise_scale, "reset_noise_scale", error) &&
         Expect(max_angle > 0.0, error, Str("max_angle must be > 0, got ", max_angle));
}

EnvSpec InvertedPendulumEnv::MakeSpec(int version) {
  EnvSpec spec;
  spec.id = Str("InvertedPendulum-v", version);
  spec.max_episode_steps = 1000;
  spec.reward_threshold = 950.0;
  spec.reference = Str("Gymnasium 1.4.0 inverted_pendulum_v", version, ".py on MuJoCo 2.2.2 (docs/tasks.md §6)");
  spec.reward_summary = version == 4 ? "1 per step, also on the terminating step"
                                     : "1 per step while |angle| <= 0.2, 0 on the terminating step";
  return spec;
}

InvertedPendulumEnv::InvertedPendulumEnv(const InvertedPendulumConfig& config)
    : MujocoEnv(MakeSpec(internal::Validated(config, "InvertedPendulum").version),
                LoadMujocoModel("inverted_pendulum.xml"), kFrameSkip, kObsDim),
      config_(config) {}

void InvertedPendulumEnv::Observe(Eigen::Ref<Vec> obs) const { obs << qpos(), qvel(); }

void InvertedPendulumEnv::DoReset(Rng& rng) {
  after_reset_ = true;
  reward_survive_ = 0.0;
  ResetUniform(rng, config_.reset_noise_scale);
}

StepResult InvertedPendulumEnv::DoStep(const Eigen::Ref<const Vec>& action) {
  DoSimulation(action);
  after_reset_ = false;
  // terminated: a non-finite observation or the pole past the angle bound
  bool finite = true;
  for (int i = 0; i < model()->nq; ++i) finite = finite && std::isfinite(data()->qpos[i]);
  for (int i = 0; i < model()->nv; ++i) finite = finite && std::isfinite(data()->qvel[i]);
  StepResult result;
  result.terminated = !finite || std::abs(data()->qpos[1]) > config_.max_angle;
  // v4 pays the step that fails, v5 does not
  reward_survive_ = (config_.version == 4 || !result.terminated) ? 1.0 : 0.0;
  result.reward = reward_survive_;
  return result;
}

Info InvertedPendulumEnv::info() const {
  // v4 reports nothing, v5 the reward terms of a step (nothing after a reset)
  if (config_.version == 4 || after_reset_) return {};
  return {{"reward_survive", reward_survive_}};
}

}  // namespace thor::envs
