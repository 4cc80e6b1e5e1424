// The long variant of the kill -9 harness (label slow, not in CI): a kill after every other iteration
// on runs at the reference batch size. ./test.sh -L slow -R KillSlow
#include <gtest/gtest.h>

#include <filesystem>

#include "testing/kill_harness.h"
#include "testing/run_cli.h"

namespace thor {
namespace {

TEST(KillSlowTest, ManyKillPoints) {
  const std::string root = testing::MakeTempDir("thor_kill_slow_");
  testing::ExpectKillsLeaveTheSameRun("--env Acrobot-v1 --algo trpo --iters 20 --batch 5000 --seed 4", root + "/trpo",
                                      /*iterations=*/20, /*kills=*/10);
  testing::ExpectKillsLeaveTheSameRun("--env CartPole-v1 --algo thor --k 5 --iters 30 --batch 5000 --seed 4", root + "/thor",
                                      /*iterations=*/30, /*kills=*/15);
  std::filesystem::remove_all(root);
}

}  // namespace
}  // namespace thor
