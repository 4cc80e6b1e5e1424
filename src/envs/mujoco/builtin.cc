// The one list of MuJoCo tasks.
#include "thor/envs/mujoco/builtin.h"

#include <limits>
#include <memory>
#include <string>

#include "thor/envs/mujoco/hopper.h"
#include "thor/envs/mujoco/inverted_double_pendulum.h"
#include "thor/envs/mujoco/inverted_pendulum.h"
#include "thor/envs/mujoco/swimmer.h"
#include "thor/envs/sparse_reward.h"

namespace thor::envs {

namespace {

// docs/tasks.md §10: the sparse task over `dense` (its v4 twin), same horizon 1000.
EnvSpec SparseSpec(const std::string& id, const EnvSpec& dense, const std::string& success) {
  EnvSpec spec;
  spec.id = id;
  spec.max_episode_steps = dense.max_episode_steps;
  spec.reward_threshold = std::numeric_limits<double>::quiet_NaN();
  spec.reference =
      "THOR-cpp's definition (docs/tasks.md §10; the paper's was never published), dynamics of " + dense.id;
  spec.reward_summary = "0 on every step; +1 on the step that reaches H " + success;
  spec.dense_twin = dense.id;
  spec.reward_min = 0.0;
  spec.reward_max = 1.0;
  spec.reward_at_horizon_only = true;
  return spec;
}

// Registers version `version` of the task `Env` (spec Env::MakeSpec(version)): one line per task
// version, as EnvPool registers its tasks.
template <class Env, class Config>
void AddVersion(Registry* registry, int version) {
  registry->Add(Env::MakeSpec(version), [version] {
    Config config;
    config.version = version;
    return std::make_unique<Env>(config);
  });
}

// Registers the sparse task `id` over version `version` of `Env`, whose episodes succeed on reaching H
// `success`.
template <class Env, class Config>
void AddSparse(Registry* registry, const std::string& id, int version, const std::string& success) {
  const EnvSpec spec = SparseSpec(id, Env::MakeSpec(version), success);
  registry->Add(spec, [spec, version] {
    Config config;
    config.version = version;
    return std::make_unique<SparseRewardEnv>(spec, std::make_unique<Env>(config));
  });
}

}  // namespace

void RegisterMujocoEnvs(Registry* registry) {
  AddVersion<InvertedPendulumEnv, InvertedPendulumConfig>(registry, /*version=*/4);
  AddVersion<InvertedPendulumEnv, InvertedPendulumConfig>(registry, /*version=*/5);
  AddVersion<InvertedDoublePendulumEnv, InvertedDoublePendulumConfig>(registry, /*version=*/4);
  AddVersion<InvertedDoublePendulumEnv, InvertedDoublePendulumConfig>(registry, /*version=*/5);
  AddVersion<SwimmerEnv, SwimmerConfig>(registry, /*version=*/4);
  AddVersion<SwimmerEnv, SwimmerConfig>(registry, /*version=*/5);
  AddVersion<HopperEnv, HopperConfig>(registry, /*version=*/4);
  AddVersion<HopperEnv, HopperConfig>(registry, /*version=*/5);
  AddSparse<InvertedPendulumEnv, InvertedPendulumConfig>(registry, "SR-InvertedPendulum", /*version=*/4,
                                                         "without failure");
  AddSparse<InvertedDoublePendulumEnv, InvertedDoublePendulumConfig>(registry, "SR-InvertedDoublePendulum",
                                                                     /*version=*/4, "with the tip still above 1");
}

}  // namespace thor::envs
