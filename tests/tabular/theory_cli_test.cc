// End-to-end tests of `thor theory ...` through the built CLI.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "testing/run_cli.h"
#include "thor/core/file_io.h"
#include "thor/core/json_config.h"

namespace thor {
namespace {

using ::testing::HasSubstr;
using testing::RunCli;

void ExpectExit2(const std::string& args, const std::string& message) {
  const testing::CliResult r = RunCli(args);
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.out << r.err;
  EXPECT_THAT(r.err, HasSubstr(message)) << args;
}

TEST(TheoryCliTest, LowerBoundJson) {
  const testing::CliResult r =
      RunCli("theory lower-bound --gamma 0.9 --delta 0.01 --k 2 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = Json::parse(r.out);
  EXPECT_NEAR(j.at("J_optimal").get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(j.at("J_greedy").get<double>(), 9.0, 1e-9);
  EXPECT_NEAR(j.at("J_lookahead").get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(j.at("J_stationary").get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(j.at("epsilon").get<double>(), 0.51, 1e-12);
}

TEST(TheoryCliTest, LowerBoundFiniteChainText) {
  const testing::CliResult r = RunCli("theory lower-bound --gamma 0.5 --k 1 --horizon 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("finite, H = 2 (6 states)"));
  EXPECT_THAT(r.out, HasSubstr("0.7500000000"));  // greedy: 0.5 + 0.25
}

TEST(TheoryCliTest, SweepWritesCsv) {
  const std::string dir = testing::MakeTempDir("thor_theory_");
  const std::string csv = dir + "/sweep.csv";
  const testing::CliResult r = RunCli(
      "theory sweep --states 5 --actions 2 --branching 2 --seeds 4 --k 1,3 --eps 0.2 "
      "--noise adversarial --gamma 0.8 --out " + csv);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("noise=adversarial"));
  const std::string text = ReadFile(csv);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 3);
  EXPECT_THAT(text, HasSubstr("5,2,2,0.8,0.2,adversarial,4,1,3,"));
}

TEST(TheoryCliTest, SweepFallsBackToLocalSearch) {
  const testing::CliResult r =
      RunCli("theory sweep --states 5 --seeds 2 --k 2 --max-policies 10");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("local search (NOT exact)"));
}

TEST(TheoryCliTest, SolveReadsAnMdpFile) {
  const std::string dir = testing::MakeTempDir("thor_theory_");
  const std::string path = dir + "/mdp.json";
  WriteFileAtomic(path, R"({"discount": 0.9, "costs": [[1, 2], [0, 0]],
    "transitions": [[[1, 0], [0, 1]], [[0, 1], [1, 0]]], "initial": [1, 0]})");
  const testing::CliResult r = RunCli("theory solve --k 3 --json --mdp " + path);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = Json::parse(r.out);
  EXPECT_NEAR(j.at("J_optimal").get<double>(), 2.0, 1e-12);
  EXPECT_NEAR(j.at("J_greedy").get<double>(), 10.0, 1e-12);  // myopic a0 at s0
  EXPECT_NEAR(j.at("J_lookahead").get<double>(), 2.0, 1e-12);
  EXPECT_NEAR(j.at("J_stationary").get<double>(), 2.0, 1e-12);
}

TEST(TheoryCliTest, ReportRuns) {
  const testing::CliResult r = RunCli("theory report");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("Theorem 1 chain"));
  EXPECT_THAT(r.out, HasSubstr("noise=adversarial"));
}

TEST(TheoryCliTest, BadInputExitsWithTwo) {
  ExpectExit2("theory lower-bound --gamma 1.0", "--gamma must be in [0, 1), got 1");
  ExpectExit2("theory lower-bound --gamma -0.5", "--gamma must be in [0, 1)");
  ExpectExit2("theory lower-bound --k 0", "--k must be >= 1, got 0");
  ExpectExit2("theory lower-bound --delta 0", "--delta must be finite and >= 1e-12");
  ExpectExit2("theory lower-bound --horizon -1", "--horizon must be >= 0");
  ExpectExit2("theory lower-bound --no-such-flag", "no-such-flag");
  ExpectExit2("theory sweep --states -3", "--states must be >= 1, got -3");
  ExpectExit2("theory sweep --actions 0", "--actions must be >= 1");
  ExpectExit2("theory sweep --states 4 --branching 5", "--branching must be in [1, --states = 4]");
  ExpectExit2("theory sweep --k 1,0,4", "--k must be >= 1, got 0");
  ExpectExit2("theory sweep --gamma 1", "--gamma must be in [0, 1)");
  ExpectExit2("theory sweep --noise gaussian", "noise must be one of uniform|sign|adversarial");
  ExpectExit2("theory sweep --eps -1", "--eps must be finite and >= 0");
  ExpectExit2("theory sweep --bogus 3", "bogus");
  ExpectExit2("theory solve --mdp /nonexistent/mdp.json", "/nonexistent/mdp.json");
  ExpectExit2("theory nonsense", "A subcommand is required");

  const std::string dir = testing::MakeTempDir("thor_theory_");
  const std::string path = dir + "/bad.json";
  WriteFileAtomic(path, R"({"discount": 0.9, "costs": [[1, 2], [0, 0]],
    "transitions": [[[1, 0], [0.3, 0.3]], [[0, 1], [1, 0]]]})");
  ExpectExit2("theory solve --mdp " + path, "transition row of state 1, action 0 sums to 0.6");
  WriteFileAtomic(path, R"({"discount": 0.9, "costs": [[1, 2], [0, 0]],
    "transitions": [[[1, 0], [0, 1]], [[0, 1], [1, 0]]]})");
  ExpectExit2("theory solve --k 0 --mdp " + path, "--k must be >= 1");
}

}  // namespace
}  // namespace thor
