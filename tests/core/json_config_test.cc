#include "thor/core/json_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>

#include <cstdint>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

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

// Found by the fuzz harnesses (fuzz/regressions/) or while writing them.

TEST(JsonConfigTest, IntegerKeysRefuseWhatDoesNotFit) {
  // a float out of int's range converted by nlohmann's plain cast is undefined behaviour
  int n = 7;
  for (const char* text : {R"({"n": 1e300})", R"({"n": 2147483648})", R"({"n": -2147483649})", R"({"n": 2.5})"}) {
    try {
      ReadKey(Json::parse(text), "n", &n, "cfg.json");
      ADD_FAILURE() << text << " was read as " << n;
    } catch (const Error& e) {
      EXPECT_THAT(std::string(e.what()), HasSubstr("cfg.json: key 'n' is not an integer in range")) << text;
    }
  }
  ReadKey(Json::parse(R"({"n": 3.0})"), "n", &n, "cfg.json");
  EXPECT_EQ(n, 3);
  ReadKey(Json::parse(R"({"n": -2147483648})"), "n", &n, "cfg.json");
  EXPECT_EQ(n, std::numeric_limits<int>::min());
  std::vector<int> sizes;
  EXPECT_THROW(ReadKey(Json::parse(R"({"s": [64, 1e20]})"), "s", &sizes, "cfg.json"), Error);
  uint64_t seed = 0;
  EXPECT_THROW(ReadKey(Json::parse(R"({"s": -1})"), "s", &seed, "cfg.json"), Error);
  ReadKey(Json::parse(R"({"s": 18446744073709551615})"), "s", &seed, "cfg.json");
  EXPECT_EQ(seed, std::numeric_limits<uint64_t>::max());
  double x = 0;
  ReadKey(Json::parse(R"({"x": 1e300})"), "x", &x, "cfg.json");
  EXPECT_EQ(x, 1e300);
}

TEST(JsonConfigTest, OverrideRefusesTextThatIsNotUtf8) {
  // the error message of the wrong type used to dump the value, which threw from inside ReadKey
  Json j{{"algo", "trpo"}};
  EXPECT_THAT([&] { ApplyOverride(&j, "algo=\xcd"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("not valid UTF-8")));
  EXPECT_EQ(j["algo"], "trpo");
  const Json k{{"n", "\xcd"}};  // e.g. built in code; the error message must not throw
  int n = 0;
  EXPECT_THROW(ReadKey(k, "n", &n, "cfg"), Error);
}

TEST(JsonConfigTest, OverrideIntoAValueThatIsNotAnObject) {
  Json j{{"a", 1}};
  EXPECT_THAT([&] { ApplyOverride(&j, "a.b=2"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("'a' is not an object")));
  EXPECT_THROW(ApplyOverride(&j, "a..b=2"), Error);
  EXPECT_THROW(ApplyOverride(&j, ".a=2"), Error);
  Json array = Json::array();
  EXPECT_THROW(ApplyOverride(&array, "a=2"), Error);
}

// A number too large for a double threw nlohmann's out_of_range past ReadJsonFile (fuzz_regression).
TEST(JsonConfigTest, ReadJsonFileRefusesANumberThatOverflows) {
  const std::string path = Str(THOR_SOURCE_DIR, "/fuzz/regressions/mdp_json_fuzz/number_overflow.json");
  EXPECT_THAT([&] { ReadJsonFile(path); },
              ::testing::ThrowsMessage<Error>(HasSubstr("invalid JSON: [json.exception.out_of_range.406]")));
}

}  // namespace
}  // namespace thor

namespace thor {
namespace {

TEST(EncodeDoublesTest, RoundTripsEveryBitAndRefusesBadText) {
  const std::vector<double> values = {0.0, -0.0, 1.0 / 3.0, -1e-308, std::numeric_limits<double>::infinity(),
                                      std::numeric_limits<double>::quiet_NaN(), 5e-324};
  const std::string hex = EncodeDoubles(values.data(), values.size());
  ASSERT_EQ(hex.size(), 16 * values.size());
  EXPECT_EQ(hex.substr(0, 16), "0000000000000000");
  EXPECT_EQ(hex.substr(16, 16), "0000000000000080");  // -0.0: only the sign bit
  EXPECT_EQ(hex.substr(32, 16), "555555555555d53f");  // 1/3 = 0x3FD5555555555555, little-endian bytes
  const std::vector<double> back = DecodeDoubles(hex, values.size(), "t");
  EXPECT_EQ(std::memcmp(back.data(), values.data(), 8 * values.size()), 0);
  EXPECT_THROW(DecodeDoubles(hex, values.size() + 1, "t"), Error);
  std::string bad = hex;
  bad[3] = 'g';
  try {
    DecodeDoubles(bad, values.size(), "state 'policy'");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "state 'policy': 'g' is not a lowercase hex digit");
  }
}

}  // namespace
}  // namespace thor
