#include "thor/core/logger.h"
#include "thor/core/format.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "testing/run_cli.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"

namespace thor {
namespace {

TEST(FormatDoubleTest, RoundTripsExactly) {
  for (double x : {0.1, 1.0 / 3.0, -2.5e-300, 123456789.123456789, 0.20943951023931953}) {
    EXPECT_EQ(std::strtod(FormatDouble(x).c_str(), nullptr), x) << FormatDouble(x);
  }
  EXPECT_EQ(FormatDouble(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(FormatDouble(-std::numeric_limits<double>::infinity()), "-inf");
}

TEST(LoggerTest, WritesHeaderOnceAndRowsInColumnOrder) {
  const std::string dir = testing::MakeTempDir("thor_log_");
  {
    Logger logger(dir + "/progress.csv", dir + "/progress.jsonl");
    logger.Record("iteration", 0);
    logger.Record("rollout/ep_reward_mean", 1.5);
    logger.Dump();
    logger.Record("rollout/ep_reward_mean", std::numeric_limits<double>::quiet_NaN());
    logger.Record("iteration", 1);
    logger.Dump();
  }
  EXPECT_EQ(ReadFile(dir + "/progress.csv"),
            "iteration,rollout/ep_reward_mean\n0,1.5\n1,nan\n");
  EXPECT_EQ(ReadFile(dir + "/progress.jsonl"),
            "{\"iteration\":0,\"rollout/ep_reward_mean\":1.5}\n"
            "{\"rollout/ep_reward_mean\":null,\"iteration\":1}\n");
  std::filesystem::remove_all(dir);
}

TEST(LoggerTest, RecordOverwritesWithinARow) {
  Logger logger;
  logger.Record("a", 1);
  logger.Record("a", 2);
  EXPECT_EQ(logger.Get("a"), 2);
  EXPECT_TRUE(std::isnan(logger.Get("b")));
}

TEST(CsvTableTest, ReadsTheColumnsALoggerWrote) {
  const std::string dir = testing::MakeTempDir("thor_csv_table_");
  {
    Logger logger(dir + "/p.csv", "");
    logger.Record("time/iteration", 0);
    logger.Record("train/kl", 0.1);
    logger.Dump();
    logger.Record("time/iteration", 1);
    logger.Record("train/kl", std::numeric_limits<double>::quiet_NaN());
    logger.Dump();
  }
  const CsvTable table = ReadCsvTable(dir + "/p.csv");
  ASSERT_EQ(table.header, (std::vector<std::string>{"time/iteration", "train/kl"}));
  ASSERT_EQ(table.rows(), 2u);
  EXPECT_EQ(*table.Find("time/iteration"), (std::vector<double>{0, 1}));
  EXPECT_EQ((*table.Find("train/kl"))[0], 0.1);
  EXPECT_TRUE(std::isnan((*table.Find("train/kl"))[1]));
  EXPECT_EQ(table.Find("rollout/ep_reward_mean"), nullptr);
  // an empty file is an empty table; a row of another width names the file and the row
  WriteFileAtomic(dir + "/empty.csv", "");
  EXPECT_EQ(ReadCsvTable(dir + "/empty.csv").rows(), 0u);
  WriteFileAtomic(dir + "/bad.csv", "a,b\n1,2\n3\n");
  try {
    ReadCsvTable(dir + "/bad.csv");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv: row 3"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace thor
