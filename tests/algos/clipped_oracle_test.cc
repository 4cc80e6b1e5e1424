// The clipped oracle on hand values: each value is clamped to its step's range, steps past the horizon
// to {0}, and values inside the range pass bit for bit.
#include <gtest/gtest.h>

#include "thor/algos/oracle.h"

namespace thor::algos {
namespace {

// V(s, t) = s[0]: the test writes the values it wants into the observations.
class EchoOracle final : public CostToGoOracle {
 public:
  void Values(const Eigen::Ref<const Mat>& raw_obs, const Eigen::Ref<const IVec>&,
              Eigen::Ref<Vec> out) const override {
    out = raw_obs.row(0).transpose();
  }
  int obs_dim() const override { return 1; }
};

TEST(ClippedOracleTest, ClampsEachValueToItsStepsRange) {
  EchoOracle echo;
  envs::ReturnRange range{(Vec(4) << -1, -0.5, 0, 0).finished(), (Vec(4) << 2, 1, 0.5, 0).finished()};
  const ClippedOracle clipped(&echo, range);
  EXPECT_EQ(clipped.obs_dim(), 1);
  Mat obs(1, 7);
  obs << -3, 0.123456789, 5, -0.25, 0.75, 7, -7;
  IVec t(7);
  t << 0, 0, 1, 1, 2, 3, 9;
  Vec v(7);
  clipped.Values(obs, t, v);
  const Vec expected = (Vec(7) << -1, 0.123456789, 1, -0.25, 0.5, 0, 0).finished();
  EXPECT_EQ(v, expected);
}

}  // namespace
}  // namespace thor::algos
