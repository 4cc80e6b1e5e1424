// The MuJoCo tasks' entries of the built-in registry (called from src/envs/builtin.cc when THOR-cpp is
// built with MuJoCo, i.e. THOR_WITH_MUJOCO is defined).
#ifndef THOR_ENVS_MUJOCO_BUILTIN_H_
#define THOR_ENVS_MUJOCO_BUILTIN_H_

#include "thor/envs/registry.h"

namespace thor::envs {

// Adds InvertedPendulum-v4/-v5, InvertedDoublePendulum-v4/-v5, Swimmer-v4/-v5, Hopper-v4/-v5,
// SR-InvertedPendulum and SR-InvertedDoublePendulum (docs/tasks.md §10, over the v4 tasks).
void RegisterMujocoEnvs(Registry* registry);

}  // namespace thor::envs

#endif  // THOR_ENVS_MUJOCO_BUILTIN_H_
