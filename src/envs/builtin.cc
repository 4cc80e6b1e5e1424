// The one list of built-in tasks.
#include <limits>
#include <memory>

#include "thor/envs/acrobot.h"
#include "thor/envs/cartpole.h"
#include "thor/envs/mountain_car.h"
#include "thor/envs/registry.h"
#include "thor/envs/sparse_reward.h"

#ifdef THOR_WITH_MUJOCO
#include "thor/envs/mujoco/builtin.h"
#endif

namespace thor::envs {
namespace {

constexpr char kGymnasium[] = "Gymnasium 1.4.0 classic_control/";

EnvSpec MakeSpec(const char* id, int horizon, double threshold, double reward_min,
                 double reward_max, std::string reference, std::string reward_summary,
                 std::string dense_twin = "") {
  EnvSpec spec;
  spec.reward_min = reward_min;
  spec.reward_max = reward_max;
  spec.id = id;
  spec.max_episode_steps = horizon;
  spec.reward_threshold = threshold;
  spec.reference = std::move(reference);
  spec.reward_summary = std::move(reward_summary);
  spec.dense_twin = std::move(dense_twin);
  return spec;
}

// Gymnasium's classic-control tasks observe float32.
EnvSpec Float32Observations(EnvSpec spec) {
  spec.float32_observations = true;
  return spec;
}

void AddClassicControl(Registry* r) {
  const std::string cartpole_reward = "+1 every step, including the terminating one";
  const EnvSpec cartpole_v1 = Float32Observations(
      MakeSpec("CartPole-v1", /*horizon=*/500, /*threshold=*/475.0, /*reward_min=*/0.0, /*reward_max=*/1.0,
               std::string(kGymnasium) + "cartpole.py (CartPoleEnv); Barto, Sutton & Anderson 1983",
               cartpole_reward));
  r->Add(cartpole_v1, [cartpole_v1] { return std::make_unique<CartPole>(cartpole_v1); });

  const EnvSpec cartpole_v0 = Float32Observations(
      MakeSpec("CartPole-v0", /*horizon=*/200, /*threshold=*/195.0, /*reward_min=*/0.0, /*reward_max=*/1.0,
               std::string(kGymnasium) + "cartpole.py (CartPoleEnv); Barto, Sutton & Anderson 1983",
               cartpole_reward));
  r->Add(cartpole_v0, [cartpole_v0] { return std::make_unique<CartPole>(cartpole_v0); });

  const EnvSpec mountain_car = Float32Observations(
      MakeSpec("MountainCar-v0", /*horizon=*/200, /*threshold=*/-110.0, /*reward_min=*/-1.0, /*reward_max=*/-1.0,
               std::string(kGymnasium) + "mountain_car.py (MountainCarEnv); Moore 1990",
               "-1 every step, including the one reaching the goal"));
  r->Add(mountain_car, [mountain_car] { return std::make_unique<MountainCar>(mountain_car); });

  const EnvSpec acrobot = Float32Observations(
      MakeSpec("Acrobot-v1", /*horizon=*/500, /*threshold=*/-100.0, /*reward_min=*/-1.0, /*reward_max=*/0.0,
               std::string(kGymnasium) + "acrobot.py (AcrobotEnv, book dynamics); Sutton 1996",
               "-1 every step, 0 on the terminating step"));
  r->Add(acrobot, [acrobot] { return std::make_unique<Acrobot>(acrobot); });

  // docs/tasks.md §10: this project's sparse-reward CartPole (the paper's definition is unpublished)
  EnvSpec sr_cartpole = Float32Observations(MakeSpec(
      "SR-CartPole", /*horizon=*/200, /*threshold=*/std::numeric_limits<double>::quiet_NaN(),
      /*reward_min=*/0.0, /*reward_max=*/1.0,
      "THOR-cpp's definition (docs/tasks.md §10) on CartPole-v1 dynamics and failure test",
      "0 every step; +1 on the step that reaches H = 200 without the pole having fallen",
      /*dense_twin=*/"CartPole-v1"));
  sr_cartpole.reward_at_horizon_only = true;
  r->Add(sr_cartpole, [sr_cartpole, cartpole_v1] {
    return std::make_unique<SparseRewardEnv>(sr_cartpole, std::make_unique<CartPole>(cartpole_v1));
  });
}

}  // namespace

const Registry& BuiltinRegistry() {
  static const Registry* registry = [] {
    auto* r = new Registry();
    AddClassicControl(r);
#ifdef THOR_WITH_MUJOCO
    RegisterMujocoEnvs(r);
#endif
    return r;
  }();
  return *registry;
}

}  // namespace thor::envs
