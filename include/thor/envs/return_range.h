// The values a task's discounted reward-to-go can take, from its declared reward bounds (EnvSpec): the
// return from step t of an episode with time limit H is r_t + gamma (terminated ? 0 : return from t + 1),
// so its bounds follow backwards from step H, where nothing is left. A value estimate outside them is
// wrong for every policy; the policy search can clip its oracle to them (oracle_clip).
#ifndef THOR_ENVS_RETURN_RANGE_H_
#define THOR_ENVS_RETURN_RANGE_H_

#include "thor/core/types.h"
#include "thor/envs/env.h"

namespace thor::envs {

// lo[t] <= reward-to-go from step t <= hi[t] for t = 0..H (H + 1 entries; lo[H] = hi[H] = 0). Infinite
// where the reward is unbounded. For a task with reward_at_horizon_only and rewards in [0, 1]:
// [0, gamma^(H-1-t)].
struct ReturnRange {
  Vec lo;
  Vec hi;
  // Whether any bound is finite before the horizon (else no value is ever outside the range).
  bool bounded() const;
};

// Throws thor::Error for horizon < 1 or discount outside [0, 1].
ReturnRange TaskReturnRange(const EnvSpec& spec, int horizon, double discount);

}  // namespace thor::envs

#endif  // THOR_ENVS_RETURN_RANGE_H_
