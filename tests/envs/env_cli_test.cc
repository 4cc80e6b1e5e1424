// End-to-end tests of `thor env list|info|replay`.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "testing/run_cli.h"

namespace thor {
namespace {

using ::testing::HasSubstr;
using ::testing::EndsWith;
using ::testing::StartsWith;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

TEST(EnvCliTest, ListShowsIdsWithHorizons) {
  const testing::CliResult r = testing::RunCli("env list");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("CartPole-v1"));
  EXPECT_THAT(r.out, HasSubstr("SR-CartPole"));
  bool acrobot = false;
  for (const std::string& line : Lines(r.out)) {
    if (line.rfind("Acrobot-v1", 0) == 0) {
      acrobot = true;
      EXPECT_THAT(line, HasSubstr("500"));
    }
    if (line.rfind("MountainCar-v0", 0) == 0) {
      EXPECT_THAT(line, HasSubstr("200"));
    }
  }
  EXPECT_TRUE(acrobot);
}

TEST(EnvCliTest, InfoDescribesTheTask) {
  testing::CliResult r = testing::RunCli("env info CartPole-v1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("Discrete(2)"));
  EXPECT_THAT(r.out, HasSubstr("Box(4"));
  EXPECT_THAT(r.out, HasSubstr("horizon:           500"));
  EXPECT_THAT(r.out, HasSubstr("475"));
  EXPECT_THAT(r.out, HasSubstr("reward range:      [0, 1]"));
  EXPECT_THAT(r.out, HasSubstr("cartpole.py"));
  EXPECT_THAT(r.out, HasSubstr("x_dot"));
  r = testing::RunCli("env info SR-CartPole");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("dense twin:        CartPole-v1"));
  EXPECT_THAT(r.out, HasSubstr("horizon:           200"));
  r = testing::RunCli("env info Pong-v5");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("unknown env id 'Pong-v5'"));
}

TEST(EnvCliTest, ReplayPrintsExactCsv) {
  const testing::CliResult r =
      testing::RunCli("env replay --env CartPole-v1 --state 0,0,0,0 --actions '1;1;1'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> lines = Lines(r.out);
  ASSERT_EQ(lines.size(), 5u);  // header, start, 3 steps
  EXPECT_EQ(lines[0], "step,a0,s0,s1,s2,s3,o0,o1,o2,o3,reward,terminated,truncated");
  EXPECT_EQ(lines[1], "0,,0,0,0,0,0,0,0,0,0,0,0");
  const std::vector<std::string> row = Cells(lines[1 + 1]);
  ASSERT_EQ(row.size(), 13u);
  EXPECT_EQ(row[0], "1");
  EXPECT_EQ(row[1], "1");
  // 17 significant digits read back to the golden doubles (scripts/classic_golden.py)
  EXPECT_EQ(std::strtod(row[3].c_str(), nullptr), 0x1.8f9c18f9c18fap-3);
  EXPECT_EQ(std::strtod(row[5].c_str(), nullptr), -0x1.2bb512bb512bbp-2);
  EXPECT_EQ(std::strtod(row[7].c_str(), nullptr), 0x1.8f9c180000000p-3);  // float32 observation
  EXPECT_EQ(row[10], "1");
  EXPECT_EQ(row[11], "0");
  EXPECT_EQ(std::strtod(Cells(lines[4])[2].c_str(), nullptr), 0x1.7fa017fa017fbp-7);
}

TEST(EnvCliTest, ReplayStopsAtTerminationUnlessRaw) {
  const std::string actions = "--actions '1;1;1;1;1;1;1;1;1;1;1;1'";
  testing::CliResult r = testing::RunCli("env replay --env CartPole-v1 --state 0,0,0,0 " + actions);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> lines = Lines(r.out);
  ASSERT_EQ(lines.size(), 11u);  // header, start, steps 1..9 (terminates on step 9)
  EXPECT_THAT(lines.back(), StartsWith("9,1,"));
  EXPECT_THAT(lines.back(), EndsWith(",1,1,0"));

  r = testing::RunCli("env replay --env CartPole-v1 --state 0,0,0,0 --raw " + actions);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  lines = Lines(r.out);
  ASSERT_EQ(lines.size(), 14u);
  EXPECT_THAT(lines.back(), EndsWith(",0,1,0"));  // reward 0 past termination
}

TEST(EnvCliTest, ReplayTruncatesAtTheTimeLimit) {
  const std::string dir = testing::MakeTempDir("env_cli");
  const std::string file = dir + "/actions.txt";
  {
    std::ofstream out(file);
    out << "# MountainCar, no push\n";
    for (int i = 0; i < 250; ++i) out << "1\n";
  }
  testing::CliResult r = testing::RunCli("env replay --env MountainCar-v0 --state -0.5,0 --actions-file " + file);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> lines = Lines(r.out);
  ASSERT_EQ(lines.size(), 202u);
  EXPECT_EQ(lines[0], "step,a0,s0,s1,o0,o1,reward,terminated,truncated");
  EXPECT_THAT(lines.back(), StartsWith("200,1,"));
  EXPECT_THAT(lines.back(), EndsWith(",-1,0,1"));

  r = testing::RunCli("env replay --env Acrobot-v1 --horizon 2 --state 0,0,0,0 --actions '2;2;2'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  lines = Lines(r.out);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "step,a0,s0,s1,s2,s3,o0,o1,o2,o3,o4,o5,reward,terminated,truncated");
  EXPECT_THAT(lines.back(), EndsWith(",-1,0,1"));
  std::system(("rm -rf " + dir).c_str());
}

TEST(EnvCliTest, BadInputExitsWithTwo) {
  struct Case {
    std::string args;
    std::string message;
  };
  for (const Case& c : std::vector<Case>{
           {"env replay --env CartPole-v7 --state 0,0,0,0 --actions 1", "unknown env id"},
           {"env replay --env CartPole-v1 --state 0,0,0 --actions 1", "needs 4 (x, x_dot, theta, theta_dot)"},
           {"env replay --env CartPole-v1 --state 0,0,0,0 --actions '1;2'", "action 2 (2) is not in"},
           {"env replay --env CartPole-v1 --state 0,0,0,0 --actions '1;0.5'", "action 2 (0.5) is not in"},
           {"env replay --env CartPole-v1 --state 0,0,0,0 --actions '1;1,0'", "action 2 (1,0) has 2 components"},
           {"env replay --env CartPole-v1 --state 0,0,0,0 --actions 'nan'", "'nan' is not a finite number"},
           {"env replay --env MountainCar-v0 --state 0,x --actions 1", "'x' is not a finite number"},
           {"env replay --env MountainCar-v0 --state 0,0", "--actions or --actions-file"},
           {"env replay --env MountainCar-v0 --state 0,0 --actions-file /no/such/file", "cannot read"},
       }) {
    SCOPED_TRACE(c.args);
    const testing::CliResult r = testing::RunCli(c.args);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_THAT(r.err, HasSubstr(c.message));
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

#ifdef THOR_WITH_MUJOCO
TEST(EnvCliTest, ReplayAcceptsAnyFiniteBoxActionAndThePhysicsClampsIt) {
  // InvertedPendulum's control range is [-3, 3]: MuJoCo clamps 7 to 3 and -12.5 to -3, so the states,
  // observations and rewards equal those of the in-range actions, while the action columns show the input
  const testing::CliResult out = testing::RunCli("env replay --env InvertedPendulum-v5 --raw --state 0,0.01,0,0 --actions '7;-12.5'");
  const testing::CliResult in = testing::RunCli("env replay --env InvertedPendulum-v5 --raw --state 0,0.01,0,0 --actions '3;-3'");
  ASSERT_EQ(out.exit_code, 0) << out.err;
  ASSERT_EQ(in.exit_code, 0) << in.err;
  const std::vector<std::string> out_lines = Lines(out.out), in_lines = Lines(in.out);
  ASSERT_EQ(out_lines.size(), 4u);
  ASSERT_EQ(in_lines.size(), 4u);
  EXPECT_EQ(out_lines[0], "step,a0,s0,s1,s2,s3,o0,o1,o2,o3,reward,terminated,truncated");
  for (size_t row = 1; row < 4; ++row) {
    const std::vector<std::string> a = Cells(out_lines[row]), b = Cells(in_lines[row]);
    ASSERT_EQ(a.size(), 13u);
    ASSERT_EQ(b.size(), 13u);
    for (size_t col = 2; col < a.size(); ++col) EXPECT_EQ(a[col], b[col]) << "row " << row << " col " << col;
  }
  EXPECT_EQ(Cells(out_lines[1])[1], "");  // the start row
  EXPECT_EQ(Cells(out_lines[2])[1], "7");
  EXPECT_EQ(Cells(out_lines[3])[1], "-12.5");
  EXPECT_NE(Cells(out_lines[2])[2], Cells(out_lines[1])[2]);  // the cart moved
  // non-finite values and wrong lengths are still refused, naming the action
  for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
           {"--actions '1;inf'", "action 2 component 0: 'inf' is not a finite number"},
           {"--actions '1;-nan'", "'-nan' is not a finite number"},
           {"--actions '1;1,2'", "action 2 (1,2) has 2 components; the action space Box(1"}}) {
    SCOPED_TRACE(args);
    const testing::CliResult r = testing::RunCli("env replay --env InvertedPendulum-v5 --state 0,0,0,0 " + args);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_THAT(r.err, HasSubstr(message));
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

TEST(EnvCliTest, MemoryMeasuresACopyOfATask) {
  const testing::CliResult r = testing::RunCli("env memory Hopper-v5 --copies 200 --steps 20");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, StartsWith("Hopper-v5: 200 copies, 20 steps each: "));
  // the model's <size> keeps an mjData at kilobytes (MuJoCo's default sizes: 3.2 MB)
  EXPECT_THAT(r.out, ::testing::ContainsRegex("[0-9.]+ kB resident per copy once made and reset, [0-9.]+ kB once "
                                              "stepped"));
  EXPECT_EQ(testing::RunCli("env memory Hopper-v5 --copies 0").exit_code, 2);
}
#endif

}  // namespace
}  // namespace thor
