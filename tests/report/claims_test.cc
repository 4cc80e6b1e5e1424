#include "thor/report/claims.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace thor::report {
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

// The combined claim fails beyond seed noise only when every truncated k falls significantly short on
// one part (Figure 2d at 25 seeds: each k's area is 4-7 SE below TRPO-GAE's). SE of each difference: 1.
TEST(ClaimsTest, OneKFailsSignificantlyOnlyWhenEveryKFallsShortBeyondNoise) {
  std::vector<GroupSummary> groups = {
      Group("AggreVaTeD", true, 1, /*final=*/2.0, 1.0, /*auc=*/0.0, 1.0),
      Group("THOR k=3", true, 3, 5.0, 1.0, -2.0, 1.0),  // area 3 below TRPO-GAE's
      Group("THOR k=5", true, 5, -1.0, 1.0, 4.0, 1.0),  // final 3 below AggreVaTeD's
      Group("TRPO-GAE", false, 10, 0.0, 1.0, 1.0, 1.0),
  };
  const Claim both = Find(EvaluateClaims(groups), "one_k_does_both");
  EXPECT_FALSE(both.holds);
  EXPECT_EQ(Verdict(both), "does not hold (significant)");
  groups[1].auc_mean = 0.0;  // k=3's area now 1 below TRPO-GAE's: within noise
  EXPECT_EQ(Verdict(Find(EvaluateClaims(groups), "one_k_does_both")), "does not hold (within seed noise)");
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

// Figure 2's k values on H = 1000: k = 200 and 300 are the 20-30% window, k = 100 the shorter
// truncation; k = 1 and k = H belong to neither, however well they do.
TEST(ClaimsTest, KOfTwentyToThirtyPercentAgainstShorterTruncations) {
  auto at_h = [](GroupSummary g) {
    g.horizon = 1000;
    return g;
  };
  std::vector<GroupSummary> groups = {
      at_h(Group("AggreVaTeD", true, 1, 9.0, 1.0, 0.0, 1.0)),
      at_h(Group("THOR k=100", true, 100, 2.0, 1.0, 0.0, 1.0)),
      at_h(Group("THOR k=199", true, 199, 8.0, 1.0, 0.0, 1.0)),  // just below 0.2 H: a shorter truncation
      at_h(Group("THOR k=200", true, 200, 3.0, 1.0, 0.0, 1.0)),
      at_h(Group("THOR k=300", true, 300, 10.5, 1.0, 0.0, 1.0)),
      at_h(Group("THOR k=301", true, 301, 20.0, 1.0, 0.0, 1.0)),  // just above 0.3 H: in neither
      at_h(Group("THOR k=H", true, 1000, 30.0, 1.0, 0.0, 1.0)),
  };
  const Claim claim = Find(EvaluateClaims(groups), "k_20_30_over_smaller_k");
  EXPECT_TRUE(claim.applicable);
  EXPECT_TRUE(claim.holds);  // k=300's 10.5 against k=199's 8.0: 2.5 > 2 SE of 1
  EXPECT_TRUE(claim.significant);
  EXPECT_EQ(claim.evidence.rfind("final reward: THOR k=300 10.50 ± 1.00 (n = 3) against THOR k=199 8.00", 0), 0u)
      << claim.evidence;
  groups[4].final_mean = 7.0;  // k=300 now below k=199, and k=200 is lower still
  const Claim below = Find(EvaluateClaims(groups), "k_20_30_over_smaller_k");
  EXPECT_FALSE(below.holds);
  EXPECT_EQ(Verdict(below), "does not hold (within seed noise)");
  groups.erase(groups.begin() + 1, groups.begin() + 3);  // no truncation shorter than 0.2 H is left
  EXPECT_FALSE(Find(EvaluateClaims(groups), "k_20_30_over_smaller_k").applicable);
}

// Figure 1's k values (1, 2, 3, 10 on H = 200): none is in 20-30% of H, so Figure 1 decides nothing.
TEST(ClaimsTest, KOfTwentyToThirtyPercentIsNotApplicableToFigureOne) {
  std::vector<GroupSummary> groups;
  for (int k : {1, 2, 3, 10}) {
    groups.push_back(Group("THOR", true, k, /*final=*/k, 1.0, 0.0, 1.0));
    groups.back().horizon = 200;
  }
  EXPECT_FALSE(Find(EvaluateClaims(groups), "k_20_30_over_smaller_k").applicable);
  groups.push_back(Group("THOR k=40", true, 40, 50.0, 1.0, 0.0, 1.0));  // 0.2 H: now it applies
  groups.back().horizon = 200;
  EXPECT_TRUE(Find(EvaluateClaims(groups), "k_20_30_over_smaller_k").applicable);
}

// A baseline that never moved decides nothing against it: the claims comparing with TRPO-GAE cannot
// be decided (not "hold"), while the claims that leave it out are decided as before.
TEST(ClaimsTest, AFrozenSideDecidesNothing) {
  std::vector<GroupSummary> groups = {
      Group("AggreVaTeD", true, 1, /*final=*/0.1, 0.1, /*auc=*/0.1, 0.1),
      Group("THOR k=5", true, 5, 0.9, 0.1, 0.6, 0.1),
      Group("THOR k=H", true, 10, 0.8, 0.1, 0.5, 0.1),
      Group("TRPO-GAE", false, 10, 0.0, 0.0, 0.0, 0.0),
  };
  groups[3].frozen = 3;
  groups[3].largest_kl = 1.2e-16;
  const std::vector<Claim> claims = EvaluateClaims(groups);
  for (const char* id : {"truncated_auc_over_trpo", "one_k_does_both", "shaping_final_over_trpo",
                         "truncation_lowers_spread"}) {
    const Claim& c = Find(claims, id);
    EXPECT_TRUE(c.applicable) << id;
    EXPECT_FALSE(c.decided) << id;
    EXPECT_FALSE(c.holds) << id;
    EXPECT_EQ(Verdict(c), "cannot be decided") << id;
    EXPECT_THAT(c.undecided_why, ::testing::HasSubstr("TRPO-GAE is frozen on 3 of 3 seeds")) << id;
  }
  const Claim& fin = Find(claims, "truncated_final_over_aggrevated");
  EXPECT_TRUE(fin.decided);
  EXPECT_EQ(Verdict(fin), "holds (significant)");  // 0.9 - 0.1 = 0.8 > 2 SE of 0.1
  groups[3].frozen = 0;  // the same numbers from a baseline that moved are a loss, and decided
  EXPECT_EQ(Verdict(Find(EvaluateClaims(groups), "truncated_auc_over_trpo")), "holds (significant)");
}

// Two sides that are the same constant on every seed cannot be told apart: neither holds nor fails.
TEST(ClaimsTest, TheSameConstantOnBothSidesDecidesNothing) {
  const std::vector<GroupSummary> groups = {
      Group("AggreVaTeD", true, 1, 0.0, 0.0, 0.0, 0.0), Group("THOR k=5", true, 5, 0.0, 0.0, 0.0, 0.0),
      Group("THOR k=H", true, 10, 0.0, 0.0, 0.0, 0.0), Group("TRPO-GAE", false, 10, 0.0, 0.0, 0.0, 0.0)};
  const std::vector<Claim> claims = EvaluateClaims(groups);
  for (const Claim& c : claims) {
    if (!c.applicable) continue;
    EXPECT_EQ(Verdict(c), "cannot be decided") << c.id;
    EXPECT_FALSE(c.undecided_why.empty()) << c.id;
  }
  EXPECT_EQ(Find(claims, "truncated_auc_over_trpo").undecided_why, "both sides are 0 on every seed");
  EXPECT_EQ(Find(claims, "truncation_lowers_spread").undecided_why, "neither side varies over seeds");
  // one side constant and the other not: decided
  std::vector<GroupSummary> moved = groups;
  moved[1] = Group("THOR k=5", true, 5, 0.5, 0.1, 0.4, 0.1);
  EXPECT_EQ(Verdict(Find(EvaluateClaims(moved), "truncated_auc_over_trpo")), "holds (significant)");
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
}  // namespace thor::report
