#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "testing/run_cli.h"

namespace thor {
namespace {

using ::testing::HasSubstr;

TEST(CliTest, UnknownFlagExitsWithTwo) {
  const testing::CliResult r = testing::RunCli("--no-such-flag");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(r.err.empty());
}

// The first line `command` prints, without the newline; "" if it fails.
std::string FirstLineOf(const std::string& command) {
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return "";
  char buffer[256] = "";
  const bool read = std::fgets(buffer, sizeof(buffer), pipe) != nullptr;
  const int status = ::pclose(pipe);
  if (!read || status != 0) return "";
  std::string line = buffer;
  if (!line.empty() && line.back() == '\n') line.pop_back();
  return line;
}

TEST(CliTest, MissingSubcommandExitsWithTwo) {
  const testing::CliResult r = testing::RunCli("");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("A subcommand is required"));
  EXPECT_THAT(r.err, HasSubstr("--help"));
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(CliTest, VersionPrintsCommit) {
  const testing::CliResult r = testing::RunCli("--version");
  EXPECT_EQ(r.exit_code, 0);
  // the commit of the source tree the binary was built from, as git reports it (the build writes it at
  // every build); "unknown" only when the tree is not a git checkout
  const std::string head = FirstLineOf("git -C '" THOR_SOURCE_DIR "' rev-parse HEAD 2>/dev/null");
  if (head.empty()) {
    EXPECT_EQ(r.out, "thor unknown\n");
    return;
  }
  ASSERT_EQ(head.size(), 40u) << head;
  EXPECT_THAT(r.out, ::testing::AnyOf("thor " + head + "\n", "thor " + head + "-dirty\n"));
}

}  // namespace
}  // namespace thor
