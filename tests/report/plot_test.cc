#include "thor/report/plot.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "exp/sweep_fixture.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"

namespace thor::report {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing::MakeSweep;

// Big-endian 32-bit integer at `at` of `bytes`.
uint32_t BigEndian32(const std::string& bytes, size_t at) {
  uint32_t v = 0;
  for (size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
  return v;
}

TEST(PlotTest, DataFilesHoldMeanAndMeanPlusStdPerIteration) {
  const std::string dir = MakeSweep();
  PlotSweep(dir);
  // G0: seeds (1, 2, 3) and (3, 4, 5): mean 2, 3, 4, population std 1; G1: (0, 0, 0) and (0, 0, 6)
  EXPECT_EQ(ReadFile(dir + "/plot/g0.dat"), "# iteration mean mean+std (2 seeds)\n0 2 3\n1 3 4\n2 4 5\n");
  EXPECT_EQ(ReadFile(dir + "/plot/g1.dat"), "# iteration mean mean+std (2 seeds)\n0 0 0\n1 0 0\n2 3 6\n");
  // the script draws each group's mean solid and its mean + std dotted in the same colour
  const std::string script = ReadFile(dir + "/plot/figure.gp");
  EXPECT_THAT(script, HasSubstr("set label 1 \"test sweep\" at screen 0.5, screen 0.96 center"));
  EXPECT_THAT(script, HasSubstr("g0.dat\" using 1:2 with lines lw 2 lc rgb \"#0072B2\" title \"G0 (2 seeds)\""));
  EXPECT_THAT(script, HasSubstr("g0.dat\" using 1:3 with lines lw 1.5 dt 3 lc rgb \"#0072B2\" notitle"));
  EXPECT_THAT(script, HasSubstr("g1.dat\" using 1:2 with lines lw 2 lc rgb \"#D55E00\" title \"G1 (2 seeds)\""));
  EXPECT_THAT(script, HasSubstr("g1.dat\" using 1:3 with lines lw 1.5 dt 3 lc rgb \"#D55E00\" notitle"));
  std::filesystem::remove_all(dir);
}

TEST(PlotTest, PngAndSvgShowTheFigure) {
  const std::string dir = MakeSweep();
  const FigurePaths paths = PlotSweep(dir);
  EXPECT_EQ(paths.png, dir + "/figure.png");
  EXPECT_EQ(paths.svg, dir + "/figure.svg");
  // a PNG of 1100 x 600 (signature, then the IHDR chunk's width and height)
  const std::string png = ReadFile(paths.png);
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  EXPECT_EQ(BigEndian32(png, 16), 1100u);
  EXPECT_EQ(BigEndian32(png, 20), 600u);
  // the SVG carries the title, the axis labels and one legend entry per group
  const std::string svg = ReadFile(paths.svg);
  EXPECT_THAT(svg, HasSubstr("<svg"));
  EXPECT_THAT(svg, HasSubstr("test sweep"));
  EXPECT_THAT(svg, HasSubstr("iteration"));
  EXPECT_THAT(svg, HasSubstr("undiscounted episode reward"));
  EXPECT_THAT(svg, HasSubstr("G0 (2 seeds)"));
  EXPECT_THAT(svg, HasSubstr("G1 (2 seeds)"));
  // no temporary images are left behind
  EXPECT_FALSE(std::filesystem::exists(paths.png + ".tmp"));
  EXPECT_FALSE(std::filesystem::exists(paths.svg + ".tmp"));
  std::filesystem::remove_all(dir);
}

TEST(PlotTest, ASweepWithoutFinishedRunsIsRefused) {
  const std::string dir = MakeSweep();
  for (const char* run : {"g0_s0", "g0_s1", "g1_s0", "g1_s1"})
    std::filesystem::remove(dir + "/runs/" + run + "/summary.json");
  try {
    PlotSweep(dir);
    ADD_FAILURE() << "no throw";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(dir + ": no finished run to plot"));
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/figure.png"));
  std::filesystem::remove_all(dir);
}

TEST(PlotTest, ReportTablesEveryConfigurationAndLinksTheFigure) {
  const std::string dir = MakeSweep();
  // before the figure exists the report does not link it
  EXPECT_THAT(ReadFile(WriteReport(dir)), Not(HasSubstr("figure.png")));
  PlotSweep(dir);
  const std::string report = ReadFile(WriteReport(dir));
  EXPECT_EQ(WriteReport(dir), dir + "/report.md");
  EXPECT_THAT(report, HasSubstr("# test sweep\n"));
  EXPECT_THAT(report, HasSubstr("Task `X`, horizon H = 5 (0 = the task's default), 10 steps per iteration, "
                                "3 iterations, 3 seeds planned (1 runs not finished: left out below)."));
  EXPECT_THAT(report, HasSubstr("![learning curves](figure.png)"));
  // final reward: mean over seeds of the mean of the last 10 (here all 3) iterations; area: the mean
  // over iterations. G0: (2 + 4) / 2 = 3, std 1; G1: (0 + 2) / 2 = 1, std 1
  EXPECT_THAT(report, HasSubstr("| G0 | 2 | 3.00 ± 1.00 | 3.00 ± 1.00 |"));
  EXPECT_THAT(report, HasSubstr("| G1 | 2 | 1.00 ± 1.00 | 1.00 ± 1.00 |"));
  EXPECT_THAT(report, Not(HasSubstr("Sparse-reward task")));
  EXPECT_THAT(report, Not(HasSubstr("## Oracle")));
  // an oracle accuracy file gets its own table
  WriteFileAtomic(dir + "/oracle_accuracy.json", R"({"mc_rmse": 0.5})");
  EXPECT_THAT(ReadFile(WriteReport(dir)), HasSubstr("## Oracle\n\n| quantity | value |\n|---|---|\n| mc_rmse | 0.5 |"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace thor::report
