#include "thor/envs/return_range.h"

#include <algorithm>

#include "thor/core/error.h"

namespace thor::envs {

bool ReturnRange::bounded() const {
  const Index H = lo.size() - 1;
  return lo.head(H).array().isFinite().any() || hi.head(H).array().isFinite().any();
}

ReturnRange TaskReturnRange(const EnvSpec& spec, int horizon, double discount) {
  Require(horizon >= 1, Str("return range of '", spec.id, "': horizon ", horizon, " (expected >= 1)"));
  Require(discount >= 0 && discount <= 1,
          Str("return range of '", spec.id, "': discount ", discount, " (expected in [0, 1])"));
  ReturnRange range{Vec::Zero(horizon + 1), Vec::Zero(horizon + 1)};
  for (int t = horizon - 1; t >= 0; --t) {
    const bool rewarded = !spec.reward_at_horizon_only || t == horizon - 1;
    const double r_lo = rewarded ? spec.reward_min : 0.0;
    const double r_hi = rewarded ? spec.reward_max : 0.0;
    // the episode may terminate after step t, which leaves 0 to come; with gamma 0 nothing after t
    // counts, even an unbounded reward (0 * inf would be NaN)
    const double rest_lo = discount == 0.0 ? 0.0 : discount * std::min(0.0, range.lo[t + 1]);
    const double rest_hi = discount == 0.0 ? 0.0 : discount * std::max(0.0, range.hi[t + 1]);
    range.lo[t] = r_lo + rest_lo;
    range.hi[t] = r_hi + rest_hi;
  }
  return range;
}

}  // namespace thor::envs
