#include "thor/core/file_io.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "testing/run_cli.h"
#include "thor/core/error.h"

namespace thor {
namespace {

TEST(FileIoTest, AtomicWriteReplacesContentAndLeavesNoTemporaryFile) {
  const std::string dir = testing::MakeTempDir("thor_io_");
  const std::string path = dir + "/a.txt";
  WriteFileAtomic(path, "first");
  WriteFileAtomic(path, "second");
  EXPECT_EQ(ReadFile(path), "second");
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1);
  std::filesystem::remove_all(dir);
}

TEST(FileIoTest, ErrorsNameThePath) {
  try {
    WriteFileAtomic("/nonexistent_dir/x.txt", "x");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir/x.txt"), std::string::npos);
  }
  EXPECT_THROW(ReadFile("/nonexistent_dir/y.txt"), Error);
}

}  // namespace
}  // namespace thor
