#include "thor/core/progress.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "testing/run_cli.h"

namespace thor {
namespace {

// Runs `body` with stderr redirected to a file and returns what it wrote there.
template <typename F>
std::string CaptureStderr(F body) {
  const std::string path = testing::MakeTempDir("thor_progress_") + "/err";
  std::fflush(stderr);
  const int saved = ::dup(STDERR_FILENO);
  FILE* file = std::fopen(path.c_str(), "w");
  ::dup2(::fileno(file), STDERR_FILENO);
  body();
  std::fflush(stderr);
  ::dup2(saved, STDERR_FILENO);
  ::close(saved);
  std::fclose(file);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(FormatDurationTest, HandValues) {
  EXPECT_EQ(FormatDuration(0), "0s");
  EXPECT_EQ(FormatDuration(59.4), "59s");
  EXPECT_EQ(FormatDuration(59.6), "1m00s");  // rounded to the second
  EXPECT_EQ(FormatDuration(185), "3m05s");
  EXPECT_EQ(FormatDuration(3599.4), "59m59s");
  EXPECT_EQ(FormatDuration(3720), "1h02m");
  EXPECT_EQ(FormatDuration(36 * 3600 + 59), "36h00m");
  EXPECT_EQ(FormatDuration(-1), "?");
}

TEST(ProgressLineTest, EstimatesTheTimeLeftFromTheMeanPace) {
  ProgressLine line(/*total=*/5, /*enabled=*/false);
  EXPECT_LT(line.SecondsLeft(0), 0.0);  // unknown before any unit is done
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const double before = line.ElapsedSeconds();
  const double left = line.SecondsLeft(1);  // 4 units left at the pace of the first
  const double after = line.ElapsedSeconds();
  EXPECT_GE(before, 0.02);
  EXPECT_GE(left, 4 * before);
  EXPECT_LE(left, 4 * after);
  EXPECT_EQ(line.SecondsLeft(5), 0.0);
}

TEST(ProgressLineTest, DisabledWritesNothing) {
  const std::string err = CaptureStderr([] {
    ProgressLine line(3, /*enabled=*/false);
    line.Update(1, "a");
    line.Update(3, "b");
    line.Finish();
  });
  EXPECT_EQ(err, "");
}

TEST(ProgressLineTest, RedrawsInPlaceAtMostEvery200MsAndClearsAtTheEnd) {
  double between = 0;  // seconds between the first two updates (the skip needs < 0.2 s)
  const std::string err = CaptureStderr([&between] {
    ProgressLine line(3, /*enabled=*/true);
    const auto start = std::chrono::steady_clock::now();
    line.Update(1, "first");
    line.Update(2, "too soon");  // within 0.2 s of the last draw: skipped
    between = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    line.Update(3, "done");      // the last unit is always drawn
  });                            // the destructor clears the line
  const std::string clear = "\r\033[K";
  EXPECT_EQ(err.rfind(clear + "[1/3] first  elapsed 0s  left ", 0), 0u) << err;
  if (between < 0.2) {
    EXPECT_EQ(err.find("too soon"), std::string::npos) << err;
  }
  EXPECT_NE(err.find(clear + "[3/3] done  elapsed 0s  left 0s"), std::string::npos) << err;
  EXPECT_EQ(err.substr(err.size() - clear.size()), clear);
  // Finish only clears a drawn line, once
  const std::string twice = CaptureStderr([] {
    ProgressLine line(2, /*enabled=*/true);
    line.Finish();
    line.Update(1, "x");
    line.Finish();
    line.Finish();
  });
  EXPECT_EQ(twice, clear + "[1/2] x  elapsed 0s  left 0s" + clear);
}

}  // namespace
}  // namespace thor
