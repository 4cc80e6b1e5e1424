#include "thor/tabular/mdp_json.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "testing/run_cli.h"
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

// ReadMdpFile's error for `path` ("" if it reads).
std::string FileErrorOf(const std::string& path) {
  try {
    ReadMdpFile(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(MdpJsonTest, FilesThatCannotBeReadNameThePathAndPosition) {
  const std::string dir = testing::MakeTempDir("thor_mdp_");
  // a valid file reads as the JSON does
  std::ofstream(dir + "/ok.json") << TwoState().dump();
  EXPECT_EQ(FileErrorOf(dir + "/ok.json"), "");
  EXPECT_EQ(ReadMdpFile(dir + "/ok.json").oracle, MdpFromJson(TwoState(), "x").oracle);
  // broken JSON: the parser's line and column
  std::ofstream(dir + "/broken.json") << "{\"discount\": 0.9,\n  \"costs\": [[1, 2], [0 0]]}";
  EXPECT_THAT(FileErrorOf(dir + "/broken.json"), HasSubstr(dir + "/broken.json: invalid JSON"));
  EXPECT_THAT(FileErrorOf(dir + "/broken.json"), HasSubstr("line 2, column 24"));
  // valid JSON, wrong content: the file and the problem
  std::ofstream(dir + "/bad.json") << R"({"discount": 0.9})";
  EXPECT_THAT(FileErrorOf(dir + "/bad.json"), HasSubstr(dir + "/bad.json"));
  EXPECT_THAT(FileErrorOf(dir + "/bad.json"), HasSubstr("missing required key"));
  // a missing file
  EXPECT_THAT(FileErrorOf(dir + "/none.json"), HasSubstr(dir + "/none.json"));
  std::system(("rm -rf " + dir).c_str());
}

}  // namespace
}  // namespace thor::tabular
