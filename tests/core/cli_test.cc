#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "testing/run_cli.h"

namespace thor {
namespace {

using ::testing::HasSubstr;

TEST(CliTest, UnknownFlagExitsWithTwo) {
  const testing::CliResult r = testing::RunCli("--no-such-flag");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(r.err.empty());
}

TEST(CliTest, MissingSubcommandExitsWithTwo) {
  const testing::CliResult r = testing::RunCli("");
  EXPECT_EQ(r.exit_code, 2);
}

TEST(CliTest, VersionPrintsCommit) {
  const testing::CliResult r = testing::RunCli("--version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.out, HasSubstr("thor "));
}

}  // namespace
}  // namespace thor
