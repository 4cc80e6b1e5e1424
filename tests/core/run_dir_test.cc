#include "thor/core/run_dir.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "testing/run_cli.h"
#include "thor/core/build_info.h"
#include "thor/core/file_io.h"

namespace thor {
namespace {

TEST(RunDirTest, RecordsConfigSeedAndCommitThenFinishes) {
  const std::string dir = testing::MakeTempDir("thor_run_") + "/nested/run";
  const Json config = {{"env", "CartPole-v1"}, {"iters", 3}};
  RunDir run(dir, config, /*seed=*/42, "thor train --seed 42");
  const Json record = ReadJsonFile(dir + "/config.json");
  EXPECT_EQ(record["config"], config);
  EXPECT_EQ(record["seed"], 42);
  EXPECT_EQ(record["commit"], GitCommit());
  EXPECT_EQ(record["command_line"], "thor train --seed 42");
  EXPECT_FALSE(RunDir::IsFinished(dir));
  run.Finish({{"final_reward", 1.0}}, "complete");
  EXPECT_TRUE(RunDir::IsFinished(dir));
  EXPECT_EQ(ReadJsonFile(dir + "/summary.json")["status"], "complete");
}

TEST(RunDirTest, RestartingARunClearsItsFinishedMark) {
  const std::string dir = testing::MakeTempDir("thor_run_");
  {
    RunDir run(dir, Json::object(), 1, "");
    run.Finish(Json::object(), "complete");
  }
  RunDir again(dir, Json::object(), 1, "");
  EXPECT_FALSE(RunDir::IsFinished(dir));
  WriteFileAtomic(dir + "/summary.json", "{\"status\": \"running\"");  // broken JSON
  EXPECT_FALSE(RunDir::IsFinished(dir));
  std::filesystem::remove_all(dir);
}

TEST(BuildInfoTest, CommitIsRecorded) {
  const std::string commit = GitCommit();
  EXPECT_FALSE(commit.empty());
}

}  // namespace
}  // namespace thor
