#include "thor/core/run_dir.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>

#include "testing/run_cli.h"
#include "thor/core/build_info.h"
#include "thor/core/file_io.h"

namespace thor {
namespace {

// The first line of `path` that starts with `key` ("" if none).
std::string FirstLineWith(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key, 0) == 0) return line;
  return "";
}

TEST(RunDirTest, RecordsConfigSeedAndCommitThenFinishes) {
  const std::string dir = testing::MakeTempDir("thor_run_") + "/nested/run";
  const Json config = {{"env", "CartPole-v1"}, {"iters", 3}};
  RunDir run(dir, config, /*seed=*/42, "thor train --seed 42");
  const Json record = ReadJsonFile(dir + "/config.json");
  EXPECT_EQ(record["config"], config);
  EXPECT_EQ(record["seed"], 42);
  EXPECT_EQ(record["commit"], GitCommit());
  // which arithmetic produced the run: one of the sets VectorIsa names, that of this build
  EXPECT_EQ(record["vector_isa"], VectorIsa());
#if defined(__x86_64__)
  EXPECT_NE(std::string(VectorIsa()), "scalar");  // x86-64 has SSE2 at least
#endif
#if defined(THOR_NATIVE_BUILD) && defined(__x86_64__)
  // built for this machine (and the tests run where they were built): the CPU's own widest set
  std::istringstream words(FirstLineWith("/proc/cpuinfo", "flags"));
  const std::set<std::string> flags{std::istream_iterator<std::string>(words), std::istream_iterator<std::string>()};
  auto has = [&](const char* f) { return flags.count(f) > 0; };
  const std::string expected = has("avx512f") ? "avx512f" : has("avx2") ? (has("fma") ? "avx2+fma" : "avx2") : has("avx") ? "avx" : "sse2";
  EXPECT_EQ(VectorIsa(), expected);
#endif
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
