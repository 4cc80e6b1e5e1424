#include "thor/exp/claims.h"

#include <gtest/gtest.h>

#include <cmath>

namespace thor::exp {
namespace {

GroupSummary Group(const char* legend, bool thor, int k, double final_mean, double final_std, double auc_mean,
                   double auc_std, int runs = 3) {
  GroupSummary g;
  g.legend = legend;
  g.label = legend;
  g.thor = thor;
  g.k = k;
  g.horizon = 10;
  g.runs = runs;
  g.final_mean = final_mean;
  g.final_std = final_std;
  g.auc_mean = auc_mean;
  g.auc_std = auc_std;
  return g;
}

const Claim& Find(const std::vector<Claim>& claims, const std::string& id) {
  for (const Claim& c : claims)
    if (c.id == id) return c;
  throw std::runtime_error("no claim " + id);
}

// Population std 1 over 3 runs is a standard error of 1/sqrt(2) per mean, so two such groups differ by
// an SE of exactly 1: a difference of 2.5 is significant, one of 1.5 is not.
TEST(ClaimsTest, HandValuesDecideEachClaim) {
  const std::vector<GroupSummary> groups = {
      Group("AggreVaTeD", true, 1, /*final=*/1.0, 1.0, /*auc=*/0.5, 1.0),
      Group("THOR k=3", true, 3, 2.5, 1.0, 2.0, 1.0),
      Group("THOR k=5", true, 5, 2.0, 1.0, 3.5, 1.0),
      Group("THOR k=H", true, 10, 0.5, 1.0, 1.0, 1.0),
      Group("TRPO-GAE", false, 10, 1.0, 2.0, 1.0, 1.0),
  };
  const std::vector<Claim> claims = EvaluateClaims(groups);
  const Claim& auc = Find(claims, "truncated_auc_over_trpo");
  EXPECT_TRUE(auc.applicable);
  EXPECT_TRUE(auc.holds);
  EXPECT_TRUE(auc.significant);  // k=5: 3.5 - 1.0 = 2.5 > 2 SE
  EXPECT_NE(auc.evidence.find("THOR k=5"), std::string::npos);
  const Claim& fin = Find(claims, "truncated_final_over_aggrevated");
  EXPECT_TRUE(fin.holds);
  EXPECT_FALSE(fin.significant);  // k=3: 2.5 - 1.0 = 1.5 < 2 SE
  EXPECT_EQ(Verdict(fin), "holds (within seed noise)");
  const Claim& both = Find(claims, "one_k_does_both");
  EXPECT_TRUE(both.holds);  // k=5: area 3.5 > 1.0 and final 2.0 > 1.0
  EXPECT_NE(both.evidence.find("THOR k=5"), std::string::npos);
  const Claim& shaping = Find(claims, "shaping_final_over_trpo");
  EXPECT_FALSE(shaping.holds);  // 0.5 < 1.0
  EXPECT_EQ(Verdict(shaping).rfind("does not hold", 0), 0u);
  const Claim& spread = Find(claims, "truncation_lowers_spread");
  EXPECT_TRUE(spread.holds);  // k=5's std 1.0 < TRPO-GAE's 2.0
}

// No truncated k both beats TRPO-GAE's area and AggreVaTeD's final reward: the combined claim fails
// even though each part holds for some k.
TEST(ClaimsTest, OneKMustDoBoth) {
  const std::vector<GroupSummary> groups = {
      Group("AggreVaTeD", true, 1, 2.0, 0.0, 0.0, 0.0),
      Group("THOR k=3", true, 3, 3.0, 0.0, 0.5, 0.0),  // ends better, learns slower than TRPO-GAE
      Group("THOR k=5", true, 5, 1.0, 0.0, 2.0, 0.0),  // learns faster, ends worse than AggreVaTeD
      Group("TRPO-GAE", false, 10, 0.0, 0.0, 1.0, 0.0),
  };
  const std::vector<Claim> claims = EvaluateClaims(groups);
  EXPECT_TRUE(Find(claims, "truncated_auc_over_trpo").holds);
  EXPECT_TRUE(Find(claims, "truncated_final_over_aggrevated").holds);
  EXPECT_FALSE(Find(claims, "one_k_does_both").holds);
  EXPECT_FALSE(Find(claims, "shaping_final_over_trpo").applicable);  // no k = H
  EXPECT_EQ(Verdict(Find(claims, "shaping_final_over_trpo")), "not applicable");
}

// An interim sweep's configuration of one seed has no spread: it is never the best k, and a claim
// whose only side is such a configuration is not decided (its SE would be undefined).
TEST(ClaimsTest, ConfigurationsOfOneSeedDecideNothing) {
  const std::vector<GroupSummary> groups = {Group("AggreVaTeD", true, 1, 12.8, 0.04, 19.1, 0.3, 2),
                                            Group("THOR k=5", true, 5, 3059.5, 63.7, 2067.5, 374.7, 2),
                                            Group("THOR k=8", true, 8, 3134.9, 0.0, 2248.8, 0.0, 1)};
  const std::vector<Claim> claims = EvaluateClaims(groups);
  const Claim& final_claim = Find(claims, "truncated_final_over_aggrevated");
  ASSERT_TRUE(final_claim.applicable);
  EXPECT_TRUE(final_claim.significant);
  EXPECT_NE(final_claim.evidence.find("THOR k=5 3059.50"), std::string::npos) << final_claim.evidence;
  EXPECT_EQ(final_claim.evidence.find("nan"), std::string::npos) << final_claim.evidence;
  const std::vector<GroupSummary> only_one = {Group("AggreVaTeD", true, 1, 12.8, 0.04, 19.1, 0.3, 2),
                                              Group("THOR k=8", true, 8, 3134.9, 0.0, 2248.8, 0.0, 1)};
  EXPECT_FALSE(Find(EvaluateClaims(only_one), "truncated_final_over_aggrevated").applicable);
}

TEST(ClaimsTest, JsonCarriesTheVerdicts) {
  const std::vector<GroupSummary> groups = {Group("THOR k=5", true, 5, 2.0, 1.0, 3.5, 1.0),
                                            Group("TRPO-GAE", false, 10, 1.0, 2.0, 1.0, 1.0)};
  const Json j = ClaimsToJson(EvaluateClaims(groups));
  ASSERT_TRUE(j.is_array());
  EXPECT_EQ(j[0]["id"], "truncated_auc_over_trpo");
  EXPECT_EQ(j[0]["verdict"], "holds (significant)");
  EXPECT_EQ(j[1]["applicable"], false);  // no AggreVaTeD
}

}  // namespace
}  // namespace thor::exp
