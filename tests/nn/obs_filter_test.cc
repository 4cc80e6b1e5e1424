#include "thor/nn/obs_filter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "thor/core/rng.h"

namespace thor::nn {
namespace {

TEST(ObsFilterTest, RunningMomentsAndClipping) {
  ObsFilter filter(1, /*clip=*/5.0);
  Mat x(1, 4);
  x << 1, 2, 3, 4;
  filter.Update(x);
  EXPECT_EQ(filter.count(), 4);
  EXPECT_DOUBLE_EQ(filter.mean()[0], 2.5);
  EXPECT_NEAR(filter.Std()[0], std::sqrt(5.0 / 3.0), 1e-15);  // sample variance 5/3
  Mat y(1, 3), out(1, 3);
  y << 2.5, 2.5 + std::sqrt(5.0 / 3.0), 100;
  filter.Apply(y, out);
  EXPECT_EQ(out(0, 0), 0.0);
  EXPECT_NEAR(out(0, 1), 1.0, 1e-7);
  EXPECT_EQ(out(0, 2), 5.0);
  // updating in two halves gives the same statistics as in one go
  ObsFilter halves(1);
  halves.Update(x.leftCols(2));
  halves.Update(x.rightCols(2));
  EXPECT_EQ(halves.mean()[0], filter.mean()[0]);
  EXPECT_EQ(halves.m2()[0], filter.m2()[0]);
}

TEST(ObsFilterTest, StdIsOneUntilTwoObservationsAndTheFirstFilteredValueIsZero) {
  ObsFilter filter(2);
  EXPECT_EQ(filter.Std(), Vec::Ones(2));
  Mat x(2, 1), out(2, 1);
  x << 3.0, -7.0;
  // fresh: the identity (mean 0, std 1, up to the 1e-8 of the denominator)
  filter.Apply(x, out);
  EXPECT_NEAR(out(0, 0), 3.0, 1e-7);
  EXPECT_EQ(out(1, 0), -5.0);  // clipped
  // one observation: its own mean, std still 1, so it filters to exactly 0
  filter.Update(x);
  EXPECT_EQ(filter.Std(), Vec::Ones(2));
  filter.Apply(x, out);
  EXPECT_EQ(out, Mat::Zero(2, 1));
}

TEST(ObsFilterTest, WelfordMatchesTwoPassMomentsWithALargeOffset) {
  // 1000 values around 1e6 with std 0.01: the naive sum of squares would lose every digit
  Rng rng(2);
  const int n = 1000;
  Mat x(3, n);
  for (int j = 0; j < n; ++j) {
    x(0, j) = 1e6 + 0.01 * rng.Normal();
    x(1, j) = -2.0 + rng.Uniform();
    x(2, j) = 0.0;  // constant: std 0, filtered by 1 / 1e-8
  }
  ObsFilter filter(3);
  for (int j = 0; j < n; j += 7) filter.Update(x.middleCols(j, std::min(7, n - j)));
  EXPECT_EQ(filter.count(), n);
  const Vec mean = x.rowwise().mean();
  const Vec var = (x.colwise() - mean).array().square().rowwise().sum() / double(n - 1);
  EXPECT_NEAR(filter.mean()[0], mean[0], 1e-9);
  EXPECT_NEAR(filter.mean()[1], mean[1], 1e-14);
  EXPECT_NEAR(filter.Std()[0] / std::sqrt(var[0]), 1.0, 1e-9);
  EXPECT_NEAR(filter.Std()[1] / std::sqrt(var[1]), 1.0, 1e-12);
  EXPECT_EQ(filter.Std()[2], 0.0);
  // each row is standardised on its own; the constant row maps to 0 exactly, a step off it to the clip
  Mat y(3, 2), out(3, 2);
  y << mean[0] + std::sqrt(var[0]), mean[0], mean[1], mean[1] - 10.0, 0.0, 1e-6;
  filter.Apply(y, out);
  EXPECT_NEAR(out(0, 0), 1.0, 1e-5);  // the 1e-8 of the denominator is 1e-6 of this std
  EXPECT_NEAR(out(1, 0), 0.0, 1e-12);
  EXPECT_EQ(out(1, 1), -5.0);
  EXPECT_EQ(out(2, 0), 0.0);
  EXPECT_EQ(out(2, 1), 5.0);
}

TEST(ObsFilterTest, SetStateRestoresWhatApplyUses) {
  ObsFilter a(2, /*clip=*/3.0);
  Mat x(2, 5);
  x << 1, 2, 4, 8, 16, -1, 0, 1, 0, -1;
  a.Update(x);
  ObsFilter b(2, /*clip=*/3.0);
  b.SetState(a.count(), a.mean(), a.m2());
  EXPECT_EQ(b.count(), 5);
  EXPECT_EQ(b.Std(), a.Std());
  Mat probe(2, 3), out_a(2, 3), out_b(2, 3);
  probe << 0, 6.2, 100, 2, -0.5, -100;
  a.Apply(probe, out_a);
  b.Apply(probe, out_b);
  EXPECT_EQ(out_a, out_b);
  EXPECT_EQ(out_a(0, 2), 3.0);
  EXPECT_EQ(out_a(1, 2), -3.0);
  EXPECT_EQ(b.clip(), 3.0);
}

}  // namespace
}  // namespace thor::nn
