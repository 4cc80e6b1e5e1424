#include "thor/exp/plateau.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace thor::exp {
namespace {

using ::testing::HasSubstr;

// 8 iterations the rule never looks at (the first half of a 16-iteration curve), then windows of 4
// alternating a - 1, a + 1: sample variance 4/3, so two such windows differ by an SE of
// sqrt(2 * (4/3) / 4) = sqrt(2/3) = 0.816.
std::vector<double> TwoWindows(double a, double b) {
  return {-50, 70, 3, -9, 1e3, 0, 8, 8, a - 1, a + 1, a - 1, a + 1, b - 1, b + 1, b - 1, b + 1};
}

PlateauRule Window4() {
  PlateauRule r;
  r.window = 4;
  r.min_window = 4;
  r.min_relative_gain = 0.01;
  return r;
}

TEST(PlateauTest, HandValuesOfEachCondition) {
  // gain 1.0 < 2 SE = 1.63: no gain beyond noise
  const PlateauCheck flat = CheckPlateau(TwoWindows(10, 11), Window4());
  ASSERT_TRUE(flat.enough);
  EXPECT_DOUBLE_EQ(flat.previous_mean, 10.0);
  EXPECT_DOUBLE_EQ(flat.last_mean, 11.0);
  EXPECT_DOUBLE_EQ(flat.gain, 1.0);
  EXPECT_NEAR(flat.gain_se, std::sqrt(2.0 / 3.0), 1e-12);
  EXPECT_TRUE(flat.plateaued);
  EXPECT_THAT(flat.why, HasSubstr("no gain beyond 2 SE"));
  // gain 2.0 > 1.63 and 2 > 1% of 12: still rising
  const PlateauCheck rising = CheckPlateau(TwoWindows(10, 12), Window4());
  EXPECT_FALSE(rising.plateaued);
  EXPECT_THAT(rising.why, HasSubstr("still rising"));
  // gain 2.0 beyond 2 SE, but below 1% of 1002: too small to matter
  const PlateauCheck small = CheckPlateau(TwoWindows(1000, 1002), Window4());
  EXPECT_TRUE(small.plateaued);
  EXPECT_THAT(small.why, HasSubstr("gain below 1% of 1002"));
  // a rising curve at its ceiling: 12 >= 12.2 - 2% of 12.2
  PlateauRule capped = Window4();
  capped.ceiling = 12.2;
  const PlateauCheck ceiling = CheckPlateau(TwoWindows(10, 12), capped);
  EXPECT_TRUE(ceiling.plateaued);
  EXPECT_THAT(ceiling.why, HasSubstr("at the ceiling 12.2"));
  capped.ceiling = 12.5;  // 12 < 12.25: not at it, and still rising
  EXPECT_FALSE(CheckPlateau(TwoWindows(10, 12), capped).plateaued);
}

TEST(PlateauTest, NeedsTwoWindowsAndLooksAtTheFirstNIterations) {
  const std::vector<double> curve = TwoWindows(10, 12);
  const PlateauCheck early = CheckPlateauAt(curve, 15, Window4());  // windows of 15 / 4 = 3 < 4
  EXPECT_FALSE(early.enough);
  EXPECT_FALSE(early.plateaued);
  EXPECT_THAT(early.why, HasSubstr("too short: 15 iterations, fewer than 4 windows of 4"));
  // a flat stretch followed by a rise: the rule at n = 16 sees the flat part only
  std::vector<double> longer = TwoWindows(10, 10.5);
  for (double v : {19.0, 21.0, 19.0, 21.0}) longer.push_back(v);
  EXPECT_TRUE(CheckPlateauAt(longer, 16, Window4()).plateaued);
  EXPECT_FALSE(CheckPlateau(longer, Window4()).plateaued);
  // a long curve keeps the rule's window: 40 iterations compare windows of 4, not of 10
  std::vector<double> flat_then_rise(30, 0.0);
  for (double v : {0.0, 0.0, 19.0, 21.0, 19.0, 21.0, 19.0, 21.0, 19.0, 21.0}) flat_then_rise.push_back(v);
  const PlateauCheck last = CheckPlateau(flat_then_rise, Window4());
  EXPECT_EQ(last.window, 4);
  EXPECT_TRUE(last.plateaued);  // the last two windows of 4 are both at 20
}

TEST(PlateauTest, ValidateNamesTheField) {
  PlateauRule r;
  std::string error;
  EXPECT_TRUE(r.Validate(&error));
  r.window = 1;
  EXPECT_FALSE(r.Validate(&error));
  EXPECT_THAT(error, HasSubstr("window must be >= min_window >= 2"));
  EXPECT_FALSE(r.ToJson().contains("ceiling"));  // infinite: none
}

}  // namespace
}  // namespace thor::exp
