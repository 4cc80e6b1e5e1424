#include "thor/core/json_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "testing/run_cli.h"

namespace thor {
namespace {

using ::testing::HasSubstr;

TEST(JsonConfigTest, ReadKeyKeepsDefaultWhenAbsentAndReadsWhenPresent) {
  const Json obj = {{"iters", 7}};
  int iters = 1, batch = 5000;
  ReadKey(obj, "iters", &iters, "cfg.json");
  ReadKey(obj, "batch", &batch, "cfg.json");
  EXPECT_EQ(iters, 7);
  EXPECT_EQ(batch, 5000);
}

TEST(JsonConfigTest, WrongTypeNamesFileKeyAndValue) {
  const Json obj = {{"iters", "many"}};
  int iters = 1;
  try {
    ReadKey(obj, "iters", &iters, "cfg.json");
    FAIL() << "expected thor::Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("cfg.json"));
    EXPECT_THAT(e.what(), HasSubstr("'iters'"));
    EXPECT_THAT(e.what(), HasSubstr("\"many\""));
  }
}

TEST(JsonConfigTest, UnknownKeyIsRejectedAndKnownKeysListed) {
  const Json obj = {{"iters", 1}, {"itres", 2}};
  try {
    RejectUnknownKeys(obj, {"iters", "batch"}, "train");
    FAIL() << "expected thor::Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown key 'itres'"));
    EXPECT_THAT(e.what(), HasSubstr("iters, batch"));
  }
  EXPECT_NO_THROW(RejectUnknownKeys(Json{{"batch", 3}}, {"iters", "batch"}, "train"));
}

TEST(JsonConfigTest, OverrideParsesJsonValuesAndNestedKeys) {
  Json obj = Json::object();
  ApplyOverride(&obj, "horizon_k=20");
  ApplyOverride(&obj, "trpo.max_kl=0.02");
  ApplyOverride(&obj, "env=CartPole-v1");
  ApplyOverride(&obj, "hidden=[32,32]");
  EXPECT_EQ(obj["horizon_k"], 20);
  EXPECT_DOUBLE_EQ(obj["trpo"]["max_kl"].get<double>(), 0.02);
  EXPECT_EQ(obj["env"], "CartPole-v1");
  EXPECT_EQ(obj["hidden"], Json::array({32, 32}));
  EXPECT_THROW(ApplyOverride(&obj, "novalue"), Error);
  EXPECT_THROW(ApplyOverride(&obj, "=3"), Error);
}

TEST(JsonConfigTest, ReadJsonFileReportsPathOnMissingOrBrokenFile) {
  try {
    ReadJsonFile("/nonexistent/x.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/x.json"));
  }
  // a file that is not JSON: the message names the file and the parser's line and column
  const std::string path = testing::MakeTempDir("thor_json_") + "/broken.json";
  std::ofstream(path) << "{\"a\": 1,\n \"b\": }\n";
  try {
    ReadJsonFile(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path + ": invalid JSON"));
    EXPECT_THAT(e.what(), HasSubstr("line 2, column 7"));
  }
}

}  // namespace
}  // namespace thor
