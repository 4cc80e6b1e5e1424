#include "thor/core/rng.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

namespace thor {
namespace {

TEST(SplitMix64Test, MatchesReferenceValues) {
  // Reference outputs of Vigna's splitmix64.c seeded with 0: the generator adds the golden gamma
  // before mixing, which our SplitMix64(x) does for the state x.
  EXPECT_EQ(SplitMix64(0), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(SplitMix64(0x9E3779B97F4A7C15ULL), 0x6E789E6AA1B965F4ULL);
}

TEST(RngTest, SameSeedSameStreamOtherSeedOtherStream) {
  Rng a(7), b(7), c(8);
  std::vector<uint64_t> xa, xb, xc;
  for (int i = 0; i < 100; ++i) {
    xa.push_back(a.NextU64());
    xb.push_back(b.NextU64());
    xc.push_back(c.NextU64());
  }
  EXPECT_EQ(xa, xb);
  EXPECT_NE(xa, xc);
}

TEST(RngTest, DerivedSeedsDoNotCollideForNeighbouringRunsAndStreams) {
  std::set<uint64_t> seeds;
  for (uint64_t run = 0; run < 50; ++run)
    for (uint64_t stream = 0; stream < 50; ++stream) seeds.insert(DeriveSeed(run, stream));
  EXPECT_EQ(seeds.size(), 2500u);
  // `seed + i` style aliasing: run 1 stream 0 must differ from run 0 stream 1
  EXPECT_NE(DeriveSeed(1, 0), DeriveSeed(0, 1));
  EXPECT_NE(DeriveSeed(3, "env"), DeriveSeed(3, "policy"));
}

TEST(RngTest, DeriveSeedAndHashNameArePinned) {
  // FNV-1a 64 test vectors (the empty string is the offset basis)
  EXPECT_EQ(HashName(""), 0xCBF29CE484222325ULL);
  EXPECT_EQ(HashName("a"), 0xAF63DC4C8601EC8CULL);
  // DeriveSeed(parent, stream) = SplitMix64(parent ^ SplitMix64(stream)), values from an independent
  // Python transcription; a change here changes every run's random streams
  EXPECT_EQ(DeriveSeed(0, uint64_t{1}), 0x5E41AB087439611EULL);
  EXPECT_EQ(DeriveSeed(3, "critic_init"), 0x8FDCA0CD8A256015ULL);
  EXPECT_EQ(DeriveSeed(DeriveSeed(7, "reset"), uint64_t{2}), 0xB1D5E6FD09116362ULL);
}

TEST(RngTest, ChildDoesNotAdvanceParentAndIsDeterministic) {
  Rng parent(11);
  Rng child1 = parent.Child("rollout");
  Rng child2 = parent.Child("rollout");
  EXPECT_EQ(child1.NextU64(), child2.NextU64());
  Rng fresh(11);
  EXPECT_EQ(parent.NextU64(), fresh.NextU64());
}

TEST(RngTest, UniformMomentsAndRange) {
  Rng rng(1);
  const int n = 200000;
  double sum = 0, sum_sq = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum_sq += u * u;
  }
  const double mean = sum / n, var = sum_sq / n - mean * mean;
  EXPECT_NEAR(mean, 0.5, 4 * std::sqrt(1.0 / 12 / n));
  EXPECT_NEAR(var, 1.0 / 12, 2e-3);
}

TEST(RngTest, NormalMoments) {
  Rng rng(2);
  const int n = 200000;
  double sum = 0, sum_sq = 0, sum_4 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = rng.Normal();
    sum += z;
    sum_sq += z * z;
    sum_4 += z * z * z * z;
  }
  EXPECT_NEAR(sum / n, 0.0, 4 / std::sqrt(n));
  EXPECT_NEAR(sum_sq / n, 1.0, 0.02);
  EXPECT_NEAR(sum_4 / n, 3.0, 0.1);
}

TEST(RngTest, UniformIntIsUnbiased) {
  Rng rng(3);
  std::vector<int> counts(3, 0);
  const int n = 300000;
  for (int i = 0; i < n; ++i) ++counts[rng.UniformInt(3)];
  for (int c : counts) EXPECT_NEAR(c, n / 3.0, 5 * std::sqrt(n * 2.0 / 9));
}

TEST(RngTest, CategoricalFollowsWeightsAndSkipsZeros) {
  Rng rng(4);
  const double w[4] = {0.0, 1.0, 3.0, 0.0};
  std::vector<int> counts(4, 0);
  const int n = 100000;
  for (int i = 0; i < n; ++i) ++counts[rng.Categorical(w, 4)];
  EXPECT_EQ(counts[0], 0);
  EXPECT_EQ(counts[3], 0);
  EXPECT_NEAR(counts[2] / double(n), 0.75, 0.01);
}

}  // namespace
}  // namespace thor
