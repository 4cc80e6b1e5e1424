#include "thor/core/number_text.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "thor/core/error.h"
#include "thor/core/format.h"

namespace thor {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no thor::Error";
  return "";
}

TEST(NumberTextTest, NumberListWithWhiteSpace) {
  const Vec v = ParseNumberList(" 0.5, -2 ,3e-4\t", "--state");
  ASSERT_EQ(v.size(), 3);
  EXPECT_EQ(v[0], 0.5);
  EXPECT_EQ(v[1], -2.0);
  EXPECT_EQ(v[2], 3e-4);
}

TEST(NumberTextTest, RefusesWhatIsNotOneFiniteNumber) {
  for (const std::string bad : {"", " ", "x", "1x", "1 2", "nan", "inf", "-inf", "1e999"})
    EXPECT_THAT(ErrorOf([&] { ParseFiniteNumber(bad, "value"); }), HasSubstr("is not a finite number"))
        << "'" << bad << "'";
  // strtod stops at an embedded NUL: the text after it must not be dropped silently
  EXPECT_THROW(ParseFiniteNumber(std::string("1\0" "5", 3), "value"), Error);
  EXPECT_THAT(ErrorOf([] { ParseNumberList("1,,2", "--state"); }),
              HasSubstr("--state component 1: '' is not a finite number"));
}

TEST(NumberTextTest, SequenceAllowsATrailingSeparator) {
  const std::vector<Vec> a = ParseNumberListSequence("1;0.5,2;", "action");
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].size(), 1);
  EXPECT_EQ(a[1][1], 2.0);
  EXPECT_TRUE(ParseNumberListSequence("", "action").empty());
  EXPECT_THAT(ErrorOf([] { ParseNumberListSequence("1;;2", "action"); }),
              HasSubstr("action 2 component 0"));
}

TEST(NumberTextTest, LinesSkipBlanksAndCommentsAndCountVectors) {
  const std::vector<Vec> a = ParseNumberListLines("# header\n1,2\r\n\n  # note\n 3,4 \n5,6", "action");
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a[1][0], 3.0);
  EXPECT_EQ(a[2][1], 6.0);
  // the third vector is on the sixth line; errors count vectors
  EXPECT_THAT(ErrorOf([] { ParseNumberListLines("#\n1\n\n2\n#\nz", "action"); }),
              HasSubstr("action 3 component 0: 'z'"));
}

TEST(FormatTest, JoinPutsTheSeparatorBetweenParts) {
  EXPECT_EQ(Join({}), "");
  EXPECT_EQ(Join({"a"}), "a");
  EXPECT_EQ(Join({"a", "", "c"}), "a, , c");
  EXPECT_EQ(Join({"x", "y"}, "; "), "x; y");
}

}  // namespace
}  // namespace thor
