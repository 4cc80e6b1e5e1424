#include "thor/algos/oracle.h"

#include <algorithm>
#include <utility>

#include "thor/core/check.h"
#include "thor/core/error.h"

namespace thor::algos {

void ZeroOracle::Values(const Eigen::Ref<const Mat>& raw_obs, const Eigen::Ref<const IVec>& time_steps,
                        Eigen::Ref<Vec> out) const {
  THOR_CHECK_EQ(raw_obs.rows(), obs_dim_);
  THOR_CHECK_EQ(time_steps.size(), raw_obs.cols());
  THOR_CHECK_EQ(out.size(), raw_obs.cols());
  out.setZero();
}

ClippedOracle::ClippedOracle(const CostToGoOracle* base, envs::ReturnRange range)
    : base_(base), range_(std::move(range)) {
  THOR_CHECK(base_ != nullptr);
  THOR_CHECK(range_.lo.size() >= 1 && range_.hi.size() == range_.lo.size());
}

void ClippedOracle::Values(const Eigen::Ref<const Mat>& raw_obs, const Eigen::Ref<const IVec>& time_steps,
                           Eigen::Ref<Vec> out) const {
  base_->Values(raw_obs, time_steps, out);
  const Index H = range_.lo.size() - 1;
  for (Index j = 0; j < out.size(); ++j) {
    THOR_CHECK_GE(time_steps[j], 0);
    const Index t = std::min<Index>(time_steps[j], H);
    out[j] = std::clamp(out[j], range_.lo[t], range_.hi[t]);
  }
}

ClippedOracle ClipToReturnRange(const CostToGoOracle* base, const envs::EnvSpec& spec, int horizon, double discount) {
  envs::ReturnRange range = envs::TaskReturnRange(spec, horizon, discount);
  Require(range.bounded(), Str("oracle_clip: task '", spec.id,
                               "' declares no finite reward bound (EnvSpec reward_min, reward_max), so no value is "
                               "outside its return range"));
  return ClippedOracle(base, std::move(range));
}

}  // namespace thor::algos
