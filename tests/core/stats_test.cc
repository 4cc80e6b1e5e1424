#include "thor/core/stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace thor {
namespace {

TEST(StatsTest, MedianOfOddEvenAndEmpty) {
  EXPECT_EQ(Median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(Median({4.0, 1.0, 3.0, 2.0}), 2.5);  // mean of the middle two
  EXPECT_EQ(Median({7.0}), 7.0);
  EXPECT_EQ(Median({5.0, 5.0, 1.0, 9.0, 5.0}), 5.0);
  EXPECT_TRUE(std::isnan(Median({})));
}

TEST(StatsTest, IncompleteBetaMatchesItsClosedForms) {
  for (double x : {0.0, 0.1, 0.37, 0.5, 0.9, 1.0}) {
    EXPECT_NEAR(RegularizedIncompleteBeta(1, 1, x), x, 1e-14);
    EXPECT_NEAR(RegularizedIncompleteBeta(3, 1, x), x * x * x, 1e-14);
    EXPECT_NEAR(RegularizedIncompleteBeta(1, 4, x), 1 - std::pow(1 - x, 4), 1e-14);
    // the symmetry I_x(a, b) = 1 - I_{1-x}(b, a), across the branch point of the continued fraction
    EXPECT_NEAR(RegularizedIncompleteBeta(2.5, 7, x), 1 - RegularizedIncompleteBeta(7, 2.5, 1 - x), 1e-13);
  }
  EXPECT_TRUE(std::isnan(RegularizedIncompleteBeta(0, 1, 0.5)));
  EXPECT_TRUE(std::isnan(RegularizedIncompleteBeta(1, 1, 1.5)));
}

TEST(StatsTest, StudentTTailsMatchTheirClosedForms) {
  for (double t : {0.0, 0.3, 1.0, 2.0, 7.5, -2.0}) {
    const double a = std::fabs(t);
    EXPECT_NEAR(StudentTTwoSidedP(t, 1), 1 - 2 / std::numbers::pi * std::atan(a), 1e-13) << t;
    EXPECT_NEAR(StudentTTwoSidedP(t, 2), 1 - a / std::sqrt(a * a + 2), 1e-13) << t;
    const double u = a / std::sqrt(3.0);
    EXPECT_NEAR(StudentTTwoSidedP(t, 3), 1 - 2 / std::numbers::pi * (std::atan(u) + u / (1 + u * u)), 1e-13) << t;
  }
  // tables: the two-sided 5% points for 10 and 30 degrees of freedom, and the normal limit
  EXPECT_NEAR(StudentTTwoSidedP(2.228138852, 10), 0.05, 1e-9);
  EXPECT_NEAR(StudentTTwoSidedP(2.042272456, 30), 0.05, 1e-9);
  EXPECT_NEAR(StudentTTwoSidedP(1.959963985, 1e6), 0.05, 1e-6);
  EXPECT_EQ(StudentTTwoSidedP(INFINITY, 4), 0.0);
  EXPECT_TRUE(std::isnan(StudentTTwoSidedP(1.0, 0)));
}

TEST(StatsTest, StudentTQuantileInvertsTheTail) {
  EXPECT_NEAR(StudentTQuantile(0.975, 10), 2.228138852, 1e-8);
  EXPECT_NEAR(StudentTQuantile(0.025, 10), -2.228138852, 1e-8);
  EXPECT_NEAR(StudentTQuantile(0.975, 1), std::tan(std::numbers::pi * 0.475), 1e-8);  // Cauchy
  EXPECT_EQ(StudentTQuantile(0.5, 7), 0.0);
  EXPECT_TRUE(std::isnan(StudentTQuantile(1.0, 7)));
}

TEST(StatsTest, HolmAdjustsStepDownAndKeepsTheOrder) {
  // sorted: 0.005 x 4 = 0.02, 0.01 x 3 = 0.03, 0.03 x 2 = 0.06, 0.04 x 1 = 0.04 -> raised to 0.06
  const std::vector<double> adjusted = HolmAdjusted({0.01, 0.04, 0.03, NAN, 0.005});
  ASSERT_EQ(adjusted.size(), 5u);
  EXPECT_DOUBLE_EQ(adjusted[0], 0.03);
  EXPECT_DOUBLE_EQ(adjusted[1], 0.06);
  EXPECT_DOUBLE_EQ(adjusted[2], 0.06);
  EXPECT_TRUE(std::isnan(adjusted[3]));
  EXPECT_DOUBLE_EQ(adjusted[4], 0.02);
  EXPECT_DOUBLE_EQ(HolmAdjusted({0.6, 0.7})[1], 1.0);  // capped at 1
}

TEST(StatsTest, PairedTTestByHand) {
  // differences 1, 2, 3, 4: mean 2.5, sample sd sqrt(5/3), SE sqrt(5/12), t = sqrt(15), 3 df
  const PairedTTest r = PairedT({11, 12, 13, 14}, {10, 10, 10, 10});
  EXPECT_EQ(r.n, 4);
  EXPECT_DOUBLE_EQ(r.mean_difference, 2.5);
  EXPECT_NEAR(r.sd, std::sqrt(5.0 / 3), 1e-14);
  EXPECT_NEAR(r.t, std::sqrt(15.0), 1e-13);
  EXPECT_EQ(r.df, 3);
  const double u = std::sqrt(5.0);  // t / sqrt(3)
  EXPECT_NEAR(r.p, 1 - 2 / std::numbers::pi * (std::atan(u) + u / (1 + u * u)), 1e-13);
  const double half = 3.182446305 * std::sqrt(5.0 / 12);  // t(0.975, 3)
  EXPECT_NEAR(r.ci_low, 2.5 - half, 1e-7);
  EXPECT_NEAR(r.ci_high, 2.5 + half, 1e-7);
  // the pairing matters: the same values unpaired would not differ significantly from a shift
  EXPECT_DOUBLE_EQ(PairedT({1, 5, 9}, {1, 5, 9}).p, 1.0);
  EXPECT_DOUBLE_EQ(PairedT({2, 6, 10}, {1, 5, 9}).p, 0.0);
  EXPECT_TRUE(std::isnan(PairedT({1}, {2}).p));
}

}  // namespace
}  // namespace thor
