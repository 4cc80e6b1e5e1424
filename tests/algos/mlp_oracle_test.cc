#include "thor/algos/mlp_oracle.h"

#include <gtest/gtest.h>

#include "algos/test_oracles.h"

namespace thor::algos {
namespace {

TEST(MlpOracleTest, StandardisesInputsAndScalesOutputs) {
  const MlpOracle oracle = SomeOracle();
  Mat obs(2, 3);
  obs << 1, 2, 3, 4, 5, 6;
  IVec t(3);
  t << 0, 7, 20;
  Mat features(3, 3);
  oracle.Features(obs, t, features);
  EXPECT_DOUBLE_EQ(features(0, 1), (2 - 0.5) / 2);
  EXPECT_DOUBLE_EQ(features(1, 1), (5 + 1) / 0.25);
  EXPECT_DOUBLE_EQ(features(2, 1), (7 - 10) / 5.0);
  Vec v(3);
  oracle.Values(obs, t, v);
  const Mat net_out = oracle.net().Predict(features);
  EXPECT_DOUBLE_EQ(v(0), -40 + 7 * net_out(0, 0));
  EXPECT_DOUBLE_EQ(v(1), -40 + 7 * net_out(0, 1));
  EXPECT_EQ(v(2), 0.0);  // t = H: the value after the horizon is 0
  // one column at a time gives the same numbers
  Vec single(1);
  oracle.Values(obs.col(1), t.segment(1, 1), single);
  EXPECT_EQ(single(0), v(1));
}

}  // namespace
}  // namespace thor::algos
