// The one list of MuJoCo tasks.
#include "thor/envs/mujoco/builtin.h"

#include <limits>
#include <memory>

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

}  // namespace

void RegisterMujocoEnvs(Registry* registry) {
  for (int version : {4, 5}) {
    registry->Add(InvertedPendulumEnv::MakeSpec(version), [version] {
      InvertedPendulumConfig config;
      config.version = version;
      return std::make_unique<InvertedPendulumEnv>(config);
    });
  }
  for (int version : {4, 5}) {
    registry->Add(InvertedDoublePendulumEnv::MakeSpec(version), [version] {
      InvertedDoublePendulumConfig config;
      config.version = version;
      return std::make_unique<InvertedDoublePendulumEnv>(config);
    });
  }
  for (int version : {4, 5}) {
    registry->Add(SwimmerEnv::MakeSpec(version), [version] {
      SwimmerConfig config;
      config.version = version;
      return std::make_unique<SwimmerEnv>(config);
    });
  }
  for (int version : {4, 5}) {
    registry->Add(HopperEnv::MakeSpec(version), [version] {
      HopperConfig config;
      config.version = version;
      return std::make_unique<HopperEnv>(config);
    });
  }

  const EnvSpec sr_ip = SparseSpec("SR-InvertedPendulum", InvertedPendulumEnv::MakeSpec(4), "without failure");
  registry->Add(sr_ip, [sr_ip] {
    InvertedPendulumConfig config;
    config.version = 4;
    return std::make_unique<SparseRewardEnv>(sr_ip, std::make_unique<InvertedPendulumEnv>(config));
  });
  const EnvSpec sr_idp =
      SparseSpec("SR-InvertedDoublePendulum", InvertedDoublePendulumEnv::MakeSpec(4), "with the tip still above 1");
  registry->Add(sr_idp, [sr_idp] {
    InvertedDoublePendulumConfig config;
    config.version = 4;
    return std::make_unique<SparseRewardEnv>(sr_idp, std::make_unique<InvertedDoublePendulumEnv>(config));
  });
}

}  // namespace thor::envs
