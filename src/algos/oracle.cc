#include "thor/algos/oracle.h"

#include "thor/core/check.h"

namespace thor::algos {

void ZeroOracle::Values(const Eigen::Ref<const Mat>& raw_obs, const Eigen::Ref<const IVec>& time_steps,
                        Eigen::Ref<Vec> out) const {
  THOR_CHECK_EQ(raw_obs.rows(), obs_dim_);
  THOR_CHECK_EQ(time_steps.size(), raw_obs.cols());
  THOR_CHECK_EQ(out.size(), raw_obs.cols());
  out.setZero();
}

}  // namespace thor::algos
