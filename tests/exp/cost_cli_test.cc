// End-to-end: `thor cost` on a small CartPole figure writes cost.md and cost.json, `--merge` joins two
// such files, and bad input exits with status 2 naming the problem. No timings are checked.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "testing/run_cli.h"
#include "thor/core/file_io.h"
#include "thor/core/json_config.h"

namespace thor {
namespace {

using ::testing::HasSubstr;

class CostCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir("cost_cli");
    const Json figure = {{"figure", "figx"},     {"env", "CartPole-v1"}, {"horizon", 100}, {"k_values", {1, 50}},
                         {"baselines", {"trpo"}}, {"batch", 300},         {"iterations", 4}, {"seeds", 2}};
    WriteFileAtomic(dir_ + "/figx.json", figure.dump());
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string dir_;
};

TEST_F(CostCliTest, MeasuresWritesAndMerges) {
  const std::string common = dir_ + "/figx.json --warmup 0 --repeats 1 --threading 1x1 --no-side-by-side";
  const testing::CliResult a = testing::RunCli("cost " + common + " --precision float64 --out " + dir_ + "/a");
  ASSERT_EQ(a.exit_code, 0) << a.out << a.err;
  EXPECT_THAT(a.out, HasSubstr("figx thor-k100 float64, 1 copy on 1 thread:"));
  EXPECT_THAT(a.out, HasSubstr("### Core-hours at 2 seeds"));
  const Json ja = ReadJsonFile(dir_ + "/a/cost.json");
  ASSERT_EQ(ja["experiments"].size(), 1u);
  EXPECT_EQ(ja["experiments"][0]["settings"].size(), 2u);  // THOR and TRPO-GAE
  EXPECT_TRUE(ja["experiments"][0]["bare_s_per_step"].is_null());  // CartPole has no MuJoCo floor
  EXPECT_TRUE(std::filesystem::exists(dir_ + "/a/cost.md"));

  const testing::CliResult b = testing::RunCli("cost " + common + " --precision float32 --out " + dir_ + "/b");
  ASSERT_EQ(b.exit_code, 0) << b.out << b.err;
  const testing::CliResult m = testing::RunCli("cost --merge " + dir_ + "/a/cost.json --merge " + dir_ +
                                               "/b/cost.json --out " + dir_ + "/m");
  ASSERT_EQ(m.exit_code, 0) << m.out << m.err;
  const Json jm = ReadJsonFile(dir_ + "/m/cost.json");
  ASSERT_EQ(jm["experiments"].size(), 1u);  // the one figure, both precisions
  EXPECT_EQ(jm["experiments"][0]["settings"].size(), 4u);
  EXPECT_EQ(jm["core_hours"].size(), 2u);
}

TEST_F(CostCliTest, BadInputExitsTwo) {
  struct Case {
    std::string args, message;
  };
  const Case cases[] = {
      {"cost", "takes figures to measure or --merge files"},
      {"cost " + dir_ + "/figx.json --threading 2", "threading must be a comma-separated list"},
      {"cost " + dir_ + "/figx.json --threading 1x2", "needs 1 <= threads <= copies"},
      {"cost " + dir_ + "/figx.json --precision float16", "float16"},
      {"cost " + dir_ + "/figx.json --set no_such_key=1", "no_such_key"},
      {"cost " + dir_ + "/missing.json", "missing.json"},
      {"cost --merge " + dir_ + "/figx.json", "missing key 'commit'"},
  };
  for (const Case& c : cases) {
    const testing::CliResult r = testing::RunCli(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.out << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.message)) << c.args;
  }
}

}  // namespace
}  // namespace thor
