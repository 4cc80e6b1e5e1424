#include "thor/tabular/mdp_json.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "thor/core/error.h"

namespace thor::tabular {
namespace {

using ::testing::HasSubstr;

Json TwoState() {
  return Json::parse(R"({"discount": 0.9, "costs": [[1, 2], [0, 0]],
    "transitions": [[[1, 0], [0, 1]], [[0, 1], [1, 0]]], "initial": [1, 0], "oracle": [1, 2]})");
}

std::string ErrorOf(const Json& json) {
  try {
    MdpFromJson(json, "test.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(MdpJsonTest, ParsesTheTwoStateMdp) {
  const MdpWithOracle in = MdpFromJson(TwoState(), "test.json");
  EXPECT_EQ(in.mdp.num_states(), 2);
  EXPECT_EQ(in.mdp.num_actions(), 2);
  EXPECT_EQ(in.mdp.costs(0, 1), 2.0);
  EXPECT_EQ(in.mdp.transitions[1](0, 1), 1.0);
  EXPECT_EQ(in.oracle(1), 2.0);
  EXPECT_NEAR(SolveOptimal(in.mdp).values(0), 2.0, 1e-12);
}

TEST(MdpJsonTest, DefaultsInitialAndOracle) {
  Json json = TwoState();
  json.erase("initial");
  json.erase("oracle");
  const MdpWithOracle in = MdpFromJson(json, "test.json");
  EXPECT_EQ(in.mdp.initial(0), 0.5);
  EXPECT_EQ(in.oracle, Vec::Zero(2));
}

TEST(MdpJsonTest, ErrorsNameTheProblem) {
  Json json = TwoState();
  json["transitions"][0][1] = {0.5, 0.4};
  EXPECT_THAT(ErrorOf(json), HasSubstr("test.json: MDP: transition row of state 1, action 0 sums to 0.9"));
  json = TwoState();
  json["transitions"][1][0] = {1.0};
  EXPECT_THAT(ErrorOf(json), HasSubstr("row of state 0, action 1 has 1 entries, expected 2"));
  json = TwoState();
  json.erase("costs");
  EXPECT_THAT(ErrorOf(json), HasSubstr("missing required key 'costs'"));
  json = TwoState();
  json["gama"] = 0.9;
  EXPECT_THAT(ErrorOf(json), HasSubstr("gama"));
  json = TwoState();
  json["discount"] = 1.5;
  EXPECT_THAT(ErrorOf(json), HasSubstr("gamma must be in [0, 1)"));
  json = TwoState();
  json["oracle"] = {1, 2, 3};
  EXPECT_THAT(ErrorOf(json), HasSubstr("'oracle' has 3 entries, expected 2"));
  json = TwoState();
  json["costs"] = "lots";
  EXPECT_THAT(ErrorOf(json), HasSubstr("wrong type"));
}

}  // namespace
}  // namespace thor::tabular
