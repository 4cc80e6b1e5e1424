// A replay of a task's dynamics from a given full state, generic over the Env API (any task with
// GetState/SetState): the trajectory of a list of actions as CSV, one row per step, as `thor env
// replay` prints it.
#ifndef THOR_ENVS_REPLAY_H_
#define THOR_ENVS_REPLAY_H_

#include <string>
#include <vector>

#include "thor/core/types.h"
#include "thor/envs/env.h"

namespace thor::envs {

// Resets `env` (seed 0, which clears the episode's bookkeeping and step count), sets the full state
// `state` and steps through `actions`; returns the CSV with the columns step, a0.., s0.., o0.., reward,
// terminated, truncated, row 0 the start state. Stops after the step that ends the episode, or with
// `raw` steps through every action by StepRaw (the bare dynamics, past termination and the time
// limit). Every action has the space's length; a discrete one must be one of its values, while a Box
// action may be any finite vector, as Gymnasium's MuJoCo tasks accept it (the physics clamps the
// control). Throws thor::Error naming the state's or the action's fault.
std::string ReplayCsv(Env& env, const Eigen::Ref<const Vec>& state, const std::vector<Vec>& actions, bool raw);

}  // namespace thor::envs

#endif  // THOR_ENVS_REPLAY_H_
