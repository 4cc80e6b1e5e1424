#include "thor/core/config_fields.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "thor/core/error.h"

namespace thor {
namespace {

using ::testing::HasSubstr;

struct Toy {
  int iterations = 10;          // at least 1
  double discount = 0.99;       // in [0, 1]
  std::vector<int> hidden{64};  // sizes
  std::string name = "toy";

  template <class Self, class Field>
  static void Fields(Self& c, Field&& field) {
    field("iterations", c.iterations, AtLeast(1));
    field("discount", c.discount, InRange(0, 1));
    field("hidden", c.hidden, AtLeast(1));
    field("name", c.name);
  }
};

// Only the stated fields travel, typed, over whatever config they are applied to.
TEST(ConfigOverridesTest, TheStatedFieldsGoOverAConfig) {
  const auto o = ConfigOverrides<Toy>::FromJson(Json{{"discount", 0.5}, {"hidden", {8, 8}}}, "t");
  EXPECT_TRUE(o.Has("discount"));
  EXPECT_FALSE(o.Has("iterations"));
  EXPECT_EQ(o.ToJson(), (Json{{"discount", 0.5}, {"hidden", {8, 8}}}));
  EXPECT_EQ(o.settings().discount, 0.5);
  EXPECT_EQ(o.settings().iterations, 10);  // the default
  Toy built;
  built.iterations = 3;
  built.discount = 0.9;
  o.ApplyTo(&built, "built");
  EXPECT_EQ(built.iterations, 3);  // not stated: the builder's
  EXPECT_EQ(built.discount, 0.5);
  EXPECT_EQ(built.hidden, (std::vector<int>{8, 8}));
  EXPECT_TRUE(ConfigOverrides<Toy>().empty());
}

// The CLI's key=value text, typed once: a bad key or value is refused there, naming the source and the key.
TEST(ConfigOverridesTest, AssignmentsAreTypedWhereTheyAreMade) {
  const auto o = ConfigOverrides<Toy>::FromAssignments({"iterations=4", "name=big", "hidden=[2]"}, "--set");
  EXPECT_EQ(o.settings().iterations, 4);
  EXPECT_EQ(o.settings().name, "big");
  auto error = [](const std::vector<std::string>& sets) {
    try {
      ConfigOverrides<Toy>::FromAssignments(sets, "--set");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error({"iteratons=4"}), HasSubstr("--set: unknown key 'iteratons'"));
  EXPECT_THAT(error({"iterations=0"}), HasSubstr("--set: key 'iterations' must be >= 1, got 0"));
  EXPECT_THAT(error({"discount=\"high\""}), HasSubstr("'discount' has the wrong type"));
  EXPECT_THAT(error({"discount"}), HasSubstr("discount"));
  EXPECT_THROW(ConfigOverrides<Toy>::FromJson(Json::array(), "t"), Error);
}

// As a field of another config, overrides are read and written in their own JSON form.
struct Outer {
  ConfigOverrides<Toy> train;

  template <class Self, class Field>
  static void Fields(Self& c, Field&& field) {
    field("train", c.train);
  }
};

TEST(ConfigOverridesTest, AFieldOfOverridesKeepsItsStatedKeys) {
  const Outer o = ConfigFromJson<Outer>(Json{{"train", {{"iterations", 7}}}}, "outer.json");
  EXPECT_EQ(o.train.settings().iterations, 7);
  EXPECT_EQ(ConfigToJson(o), (Json{{"train", {{"iterations", 7}}}}));
  try {
    ConfigFromJson<Outer>(Json{{"train", {{"discount", 2}}}}, "outer.json");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("outer.json: train: key 'discount' must be in [0, 1], got 2"));
  }
}

}  // namespace
}  // namespace thor
