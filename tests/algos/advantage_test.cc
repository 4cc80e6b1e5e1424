#include "thor/algos/advantage.h"

#include <gtest/gtest.h>

#include <cmath>

#include "thor/core/error.h"
#include "thor/core/rng.h"

namespace thor::algos {
namespace {

// Straight from the definition of docs/method.md §4.1, O(T k): the reference the O(T) recursion must match.
void NaiveTruncatedAdvantage(const Vec& r, const Vec& b, const AdvantageConfig& c, Vec* adv, Vec* ret) {
  const Index T = r.size();
  adv->resize(T);
  ret->resize(T);
  for (Index t = 0; t < T; ++t) {
    const Index m = std::min<Index>(c.horizon_k, T - t);
    double a = 0, g = 0;
    for (Index i = 0; i < m; ++i) {
      const Index j = t + i;
      const bool last = i == m - 1;
      const double d = (last && c.tail == Tail::kNone) ? r[j] - b[j] : r[j] + c.discount * b[j + 1] - b[j];
      a += std::pow(c.discount * c.gae_lambda, double(i)) * d;
      g += std::pow(c.discount, double(i)) * r[j];
    }
    (*adv)[t] = a;
    (*ret)[t] = g;
  }
}

struct Case {
  int k;
  Tail tail;
  std::vector<double> advantages;
  std::vector<double> returns;
};

TEST(TruncatedAdvantageTest, HandComputedPath) {
  // r' = (1, 2, 3), b = (0.5, 1.0, 1.5 | 0), gamma 0.9, lambda 0.8: deltas (1.4, 2.35, 1.5), gl = 0.72
  Vec r(3), b(4);
  r << 1, 2, 3;
  b << 0.5, 1.0, 1.5, 0.0;
  const std::vector<Case> cases = {
      {1, Tail::kNone, {0.5, 1.0, 1.5}, {1, 2, 3}},
      {1, Tail::kCritic, {1.4, 2.35, 1.5}, {1, 2, 3}},
      {2, Tail::kNone, {2.12, 3.43, 1.5}, {2.8, 4.7, 3}},
      {2, Tail::kCritic, {3.092, 3.43, 1.5}, {2.8, 4.7, 3}},
      {3, Tail::kNone, {3.8696, 3.43, 1.5}, {5.23, 4.7, 3}},
      {3, Tail::kCritic, {3.8696, 3.43, 1.5}, {5.23, 4.7, 3}},
      {1000, Tail::kNone, {3.8696, 3.43, 1.5}, {5.23, 4.7, 3}},
  };
  for (const Case& c : cases) {
    AdvantageConfig config;
    config.discount = 0.9;
    config.gae_lambda = 0.8;
    config.horizon_k = c.k;
    config.tail = c.tail;
    Vec adv(3), ret(3);
    TruncatedAdvantage(r, b, config, adv, ret);
    for (int t = 0; t < 3; ++t) {
      EXPECT_NEAR(adv[t], c.advantages[t], 1e-12) << "k=" << c.k << " tail=" << EnumName(c.tail) << " t=" << t;
      EXPECT_NEAR(ret[t], c.returns[t], 1e-12) << "k=" << c.k << " t=" << t;
    }
  }
}

TEST(TruncatedAdvantageTest, MatchesDefinitionOnRandomPaths) {
  Rng rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    const int T = 1 + static_cast<int>(rng.UniformInt(60));
    Vec r(T), b(T + 1);
    for (int t = 0; t < T; ++t) r[t] = rng.Normal() * 3;
    for (int t = 0; t <= T; ++t) b[t] = rng.Normal() * 10;
    if (rng.Uniform() < 0.5) b[T] = 0.0;
    AdvantageConfig config;
    config.discount = rng.Uniform(0.5, 1.0);
    config.gae_lambda = rng.Uniform() < 0.2 ? 1.0 : rng.Uniform();
    config.horizon_k = 1 + static_cast<int>(rng.UniformInt(70));
    config.tail = rng.Uniform() < 0.5 ? Tail::kNone : Tail::kCritic;
    Vec adv(T), ret(T), ref_adv, ref_ret;
    TruncatedAdvantage(r, b, config, adv, ret);
    NaiveTruncatedAdvantage(r, b, config, &ref_adv, &ref_ret);
    for (int t = 0; t < T; ++t) {
      ASSERT_NEAR(adv[t], ref_adv[t], 1e-9 * (1 + std::abs(ref_adv[t]))) << "trial " << trial << " t " << t;
      ASSERT_NEAR(ret[t], ref_ret[t], 1e-9 * (1 + std::abs(ref_ret[t]))) << "trial " << trial << " t " << t;
    }
  }
}

TEST(TruncatedAdvantageTest, LambdaOneIdentities) {
  // tail none: A_t = G_t - b_t; tail critic: A_t = G_t + gamma^m b_{t+m} - b_t
  Rng rng(6);
  const int T = 40;
  Vec r(T), b(T + 1);
  for (int t = 0; t < T; ++t) r[t] = rng.Normal();
  for (int t = 0; t <= T; ++t) b[t] = rng.Normal();
  for (int k : {1, 2, 7, 40}) {
    for (Tail tail : {Tail::kNone, Tail::kCritic}) {
      AdvantageConfig config;
      config.discount = 0.95;
      config.gae_lambda = 1.0;
      config.horizon_k = k;
      config.tail = tail;
      Vec adv(T), ret(T);
      TruncatedAdvantage(r, b, config, adv, ret);
      for (int t = 0; t < T; ++t) {
        const int m = std::min(k, T - t);
        const double expected = tail == Tail::kNone
                                    ? ret[t] - b[t]
                                    : ret[t] + std::pow(0.95, m) * b[t + m] - b[t];
        EXPECT_NEAR(adv[t], expected, 1e-10) << "k=" << k << " t=" << t;
      }
    }
  }
}

TEST(TruncatedAdvantageTest, UntruncatedIsIdenticalForBothTailsOnFinishedPaths) {
  // k >= H with b(s_T) = 0: both tails are plain GAE, bit for bit
  Rng rng(7);
  const int T = 200;
  Vec r(T), b(T + 1);
  for (int t = 0; t < T; ++t) r[t] = rng.Normal();
  for (int t = 0; t < T; ++t) b[t] = rng.Normal();
  b[T] = 0.0;
  AdvantageConfig none, critic;
  none.horizon_k = critic.horizon_k = T;
  critic.tail = Tail::kCritic;
  Vec a1(T), a2(T), g1(T), g2(T);
  TruncatedAdvantage(r, b, none, a1, g1);
  TruncatedAdvantage(r, b, critic, a2, g2);
  EXPECT_EQ(a1, a2);
  EXPECT_EQ(g1, g2);
}

TEST(ShapeRewardsTest, ShapedRewardsTelescope) {
  // sum_t gamma^t r'_t = sum_t gamma^t r_t - Ve(s_0) on a finished path (Ve(s_T) = 0)
  Rng rng(8);
  const int T = 50;
  const double gamma = 0.97;
  Vec r(T), ve(T + 1), shaped(T);
  for (int t = 0; t < T; ++t) r[t] = rng.Normal();
  for (int t = 0; t < T; ++t) ve[t] = rng.Normal() * 5;
  ve[T] = 0.0;
  ShapeRewards(r, ve, gamma, shaped);
  double lhs = 0, rhs = 0;
  for (int t = 0; t < T; ++t) {
    lhs += std::pow(gamma, t) * shaped[t];
    rhs += std::pow(gamma, t) * r[t];
  }
  EXPECT_NEAR(lhs, rhs - ve[0], 1e-10);
  EXPECT_DOUBLE_EQ(shaped[3], r[3] + gamma * ve[4] - ve[3]);
}

TEST(ShapeRewardsTest, KOneNoneGivesShapedRewardMinusCritic) {
  // AggreVaTeD (eq. 15): A_t = r'_t - b_t with r' the oracle-shaped reward
  Vec r(4), ve(5), b(5), shaped(4), adv(4), ret(4);
  r << -1, -1, -1, 0;
  ve << -3, -2.5, -1.2, -0.4, 0;
  b << 0.3, -0.2, 0.1, 0.05, 0;
  ShapeRewards(r, ve, 0.99, shaped);
  AdvantageConfig config;
  config.discount = 0.99;
  config.horizon_k = 1;
  TruncatedAdvantage(shaped, b, config, adv, ret);
  for (int t = 0; t < 4; ++t) EXPECT_DOUBLE_EQ(adv[t], shaped[t] - b[t]);
  EXPECT_DOUBLE_EQ(shaped[0], -1 + 0.99 * -2.5 - -3);
}

TEST(StandardizeTest, ZeroMeanUnitStdAndConstantBatch) {
  Vec x(4);
  x << 1, 2, 3, 4;
  Standardize(x);
  EXPECT_NEAR(x.mean(), 0, 1e-15);
  EXPECT_NEAR(std::sqrt(x.squaredNorm() / 4), 1, 1e-15);
  EXPECT_NEAR(x[0], -1.5 / std::sqrt(1.25), 1e-15);
  Vec c = Vec::Constant(3, 2.0);
  Standardize(c);
  EXPECT_EQ(c, Vec::Zero(3));
}

TEST(TailTest, ParsesItsNames) {
  EXPECT_THROW(ParseEnum<Tail>("both"), Error);
  EXPECT_EQ(ParseEnum<Tail>("critic"), Tail::kCritic);
}

}  // namespace
}  // namespace thor::algos
