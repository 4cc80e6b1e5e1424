#include "thor/exp/oracle_discounts.h"

#include <gtest/gtest.h>

#include "thor/core/error.h"
#include "thor/exp/experiment_config.h"

namespace thor::exp {
namespace {

TEST(OracleDiscountsTest, FilesAreNamedByTheShortestExactDiscount) {
  EXPECT_EQ(DiscountTag(0.999), "0.999");
  EXPECT_EQ(DiscountTag(0.995), "0.995");
  EXPECT_EQ(DiscountTag(1.0), "1");
  EXPECT_EQ(DiscountTag(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(DiscountOracleFile("d", 0.999), "d/oracle_gamma0.999.json");
  EXPECT_EQ(DiscountOracleStamp("d", 0.99), "d/oracle_gamma0.99.stamp.json");
}

TEST(OracleDiscountsTest, ARunTakesTheOracleOfItsOwnDiscountOrNone) {
  const std::vector<DiscountOracle> oracles = {{0.995, "a.json"}, {0.999, "b.json"}};
  EXPECT_EQ(OracleForDiscount(oracles, 0.999, "x").file, "b.json");
  EXPECT_EQ(OracleForDiscount(oracles, 0.995, "x").file, "a.json");
  try {
    OracleForDiscount(oracles, 0.99, "fig");
    FAIL() << "no oracle at 0.99";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("discount 0.99, and no oracle is fitted at it (oracle.discounts: 0.995, 0.999)"),
              std::string::npos)
        << e.what();
  }
  std::string error;
  EXPECT_TRUE(ValidateDiscounts({0.995, 0.999}, &error));
  EXPECT_FALSE(ValidateDiscounts({0.995, 0.995}, &error));
  EXPECT_FALSE(ValidateDiscounts({0.0}, &error));
  EXPECT_FALSE(ValidateDiscounts({1.5}, &error));
}

Json Config() {
  return {{"figure", "t"}, {"env", "SR-CartPole"}, {"horizon", 50}, {"k_values", {1, 5}},
          {"baselines", {"trpo"}}, {"train", {{"discount", 0.999}}}};
}

TEST(OracleDiscountsTest, AnExperimentWhoseRunsDiscountIsNotListedIsRefusedWhenLoaded) {
  Json j = Config();
  j["oracle"]["discounts"] = {0.995, 0.999};
  EXPECT_EQ(ExperimentConfig::FromJson(j, "t.json").oracle.discounts.size(), 2u);
  j["oracle"]["discounts"] = {0.995};
  EXPECT_THROW(ExperimentConfig::FromJson(j, "t.json"), Error);
  j["oracle"]["discounts"] = {0.999, 0.999};
  EXPECT_THROW(ExperimentConfig::FromJson(j, "t.json"), Error);
  // without THOR runs no oracle is needed, whatever the list
  j["oracle"]["discounts"] = {0.995};
  j["k_values"] = Json::array();
  EXPECT_NO_THROW(ExperimentConfig::FromJson(j, "t.json"));
}

TEST(OracleDiscountsTest, CoverageIsOffByDefaultAndValidatedWhenLoaded) {
  Json j = Config();
  EXPECT_FALSE(ExperimentConfig::FromJson(j, "t.json").oracle.coverage.enabled());
  j["oracle"]["coverage"] = {{"fraction", 0.5}};
  EXPECT_THROW(ExperimentConfig::FromJson(j, "t.json"), Error);
  j["oracle"]["coverage"] = {{"fraction", 0.5}, {"epsilon", 0.3}};
  EXPECT_EQ(ExperimentConfig::FromJson(j, "t.json").oracle.coverage.epsilon, 0.3);
  j["oracle"]["coverage"] = {{"fraction", 0.5}, {"epsilon", 0.3}, {"noise", 1}};
  EXPECT_THROW(ExperimentConfig::FromJson(j, "t.json"), Error);
}

}  // namespace
}  // namespace thor::exp
