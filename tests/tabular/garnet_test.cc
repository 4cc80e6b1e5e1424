#include "thor/tabular/garnet.h"

#include <gtest/gtest.h>

#include "thor/core/error.h"

namespace thor::tabular {
namespace {

GarnetConfig Config(int s, int a, int b) {
  GarnetConfig config;
  config.num_states = s;
  config.num_actions = a;
  config.branching = b;
  return config;
}

TEST(GarnetTest, RowsHaveExactlyBSuccessorsAndSumToOne) {
  const FiniteMdp mdp = MakeGarnet(Config(20, 3, 4), /*seed=*/1);
  std::string error;
  EXPECT_TRUE(mdp.Validate(&error)) << error;
  for (int a = 0; a < 3; ++a) {
    for (int s = 0; s < 20; ++s) {
      EXPECT_EQ((mdp.transitions[a].row(s).array() > 0.0).count(), 4);
      EXPECT_NEAR(mdp.transitions[a].row(s).sum(), 1.0, 1e-12);
    }
  }
  EXPECT_GE(mdp.costs.minCoeff(), 0.0);
  EXPECT_LT(mdp.costs.maxCoeff(), 1.0);
  EXPECT_NEAR(mdp.initial.sum(), 1.0, 1e-12);
}

TEST(GarnetTest, SameSeedSameMdpOtherSeedOther) {
  const FiniteMdp a = MakeGarnet(Config(10, 2, 3), 5);
  const FiniteMdp b = MakeGarnet(Config(10, 2, 3), 5);
  const FiniteMdp c = MakeGarnet(Config(10, 2, 3), 6);
  EXPECT_EQ(a.costs, b.costs);
  EXPECT_EQ(a.transitions[1], b.transitions[1]);
  EXPECT_NE(a.costs, c.costs);
}

TEST(GarnetTest, FullBranchingAndSingleSuccessor) {
  const FiniteMdp full = MakeGarnet(Config(5, 2, 5), 2);
  EXPECT_EQ((full.transitions[0].array() > 0.0).count(), 25);
  const FiniteMdp det = MakeGarnet(Config(5, 2, 1), 2);
  EXPECT_EQ((det.transitions[1].array() == 1.0).count(), 5);
}

TEST(GarnetTest, RejectsBadConfigs) {
  EXPECT_THROW(MakeGarnet(Config(-3, 2, 1), 0), Error);
  EXPECT_THROW(MakeGarnet(Config(4, 0, 1), 0), Error);
  EXPECT_THROW(MakeGarnet(Config(4, 2, 5), 0), Error);
  EXPECT_THROW(MakeGarnet(Config(4, 2, 0), 0), Error);
  GarnetConfig bad_gamma = Config(4, 2, 2);
  bad_gamma.discount = 1.0;
  EXPECT_THROW(MakeGarnet(bad_gamma, 0), Error);
}

TEST(GarnetTest, OracleNoiseModels) {
  const Vec v = (Vec(4) << 0.0, 1.0, 2.0, 10.0).finished();  // mean 3.25
  Rng rng(3);
  const Vec uniform = NoisyOracle(v, 0.5, OracleNoise::kUniform, &rng);
  EXPECT_LE((uniform - v).cwiseAbs().maxCoeff(), 0.5);
  EXPECT_GT((uniform - v).cwiseAbs().minCoeff(), 0.0);
  const Vec sign = NoisyOracle(v, 0.5, OracleNoise::kSign, &rng);
  EXPECT_TRUE(((sign - v).cwiseAbs().array() == 0.5).all());
  // adversarial: +eps at or below the mean, -eps above it
  const Vec adv = NoisyOracle(v, 0.5, OracleNoise::kAdversarial, &rng);
  EXPECT_EQ(adv, (Vec(4) << 0.5, 1.5, 2.5, 9.5).finished());
  EXPECT_THROW(NoisyOracle(v, -1.0, OracleNoise::kSign, &rng), Error);
  EXPECT_EQ(ParseOracleNoise("adversarial"), OracleNoise::kAdversarial);
  EXPECT_THROW(ParseOracleNoise("gaussian"), Error);
}

}  // namespace
}  // namespace thor::tabular
