#include "thor/report/claims.h"

#include <algorithm>
#include <cmath>

#include "thor/core/error.h"
#include "thor/core/format.h"
#include "thor/exp/sweep.h"

namespace thor::report {
namespace {

std::string Describe(const GroupSummary& g, double mean, double std) {
  return Str(g.legend, " ", FormatFixed(mean, 2), " ± ", FormatFixed(std, 2), " (n = ", g.runs, ")");
}

// Why a comparison of `g` with anything cannot rest on it ("" when it can).
std::string FrozenWhy(const GroupSummary& g) {
  if (g.frozen == 0) return "";
  return Str(g.legend, " is frozen on ", g.frozen, " of ", g.runs, " seeds (its policy never changed: largest KL ",
             FormatShort(g.largest_kl, 3), ", below ", FormatShort(kFrozenKl, 3), ")");
}

// Why a comparison of `a` with `b` cannot rest on them: each frozen side's reason ("" when neither is).
std::string FrozenWhy(const GroupSummary& a, const GroupSummary& b) {
  return FrozenWhy(a) + (a.frozen && b.frozen ? "; " : "") + FrozenWhy(b);
}

bool SameConstant(double mean_a, double std_a, double mean_b, double std_b) {
  const double scale = std::max({1.0, std::abs(mean_a), std::abs(mean_b)});
  return std_a <= 1e-12 * scale && std_b <= 1e-12 * scale && std::abs(mean_a - mean_b) <= 1e-12 * scale;
}

void MarkUndecided(Claim* c, std::string why) {
  c->decided = false;
  c->holds = false;
  c->significant = false;
  c->undecided_why = std::move(why);
}

// The claim that `a`'s area (or final reward) exceeds `b`'s.
Claim Compare(std::string id, std::string statement, const GroupSummary* a, const GroupSummary* b, bool auc) {
  Claim c;
  c.id = std::move(id);
  c.statement = std::move(statement);
  if (a == nullptr || b == nullptr || a->runs < 2 || b->runs < 2) return c;
  c.applicable = true;
  c.decided = true;
  const double ma = auc ? a->auc_mean : a->final_mean, sa = auc ? a->auc_std : a->final_std;
  const double mb = auc ? b->auc_mean : b->final_mean, sb = auc ? b->auc_std : b->final_std;
  const double diff = ma - mb, se = DifferenceSe(sa, a->runs, sb, b->runs);
  c.holds = diff > 0;
  c.significant = std::isfinite(se) && std::abs(diff) > 2 * se;
  c.evidence = Str(auc ? "area under curve: " : "final reward: ", Describe(*a, ma, sa), " against ",
                   Describe(*b, mb, sb), "; difference ", FormatFixed(diff, 2), " ± ", FormatFixed(se, 2), " (SE)");
  if (const std::string why = FrozenWhy(*a, *b); !why.empty())
    MarkUndecided(&c, why);
  else if (SameConstant(ma, sa, mb, sb))
    MarkUndecided(&c, Str("both sides are ", FormatShort(ma, 4), " on every seed"));
  return c;
}

// THOR with 1 < k < H over at least 2 seeds: a truncation that a claim across seeds can rest on.
bool Truncated(const GroupSummary& g) { return g.runs >= 2 && g.thor && g.k > 1 && g.k < g.horizon; }

// The truncated THOR configuration with the best final reward among those whose k `in` accepts.
template <typename KInRange>
const GroupSummary* BestFinal(const std::vector<GroupSummary>& groups, KInRange in) {
  const GroupSummary* best = nullptr;
  for (const GroupSummary& g : groups) {
    if (!Truncated(g) || !in(g.k, g.horizon)) continue;
    if (best == nullptr || g.final_mean > best->final_mean) best = &g;
  }
  return best;
}

// No truncated k does both beyond seed noise: each has a significantly smaller area than TRPO-GAE's or
// a significantly lower final reward than AggreVaTeD's.
bool EveryKFallsShort(const std::vector<GroupSummary>& groups, const GroupSummary& trpo,
                      const GroupSummary& aggrevated) {
  for (const GroupSummary& g : groups) {
    if (!Truncated(g)) continue;
    const Claim auc = Compare("", "", &g, &trpo, true), fin = Compare("", "", &g, &aggrevated, false);
    const bool auc_short = auc.decided && auc.significant && !auc.holds;
    const bool fin_short = fin.decided && fin.significant && !fin.holds;
    if (!auc_short && !fin_short) return false;
  }
  return true;
}

}  // namespace

double StandardError(double population_std, int n) {
  return n > 1 ? population_std / std::sqrt(double(n - 1)) : std::nan("");
}

double DifferenceSe(double std_a, int n_a, double std_b, int n_b) {
  return std::hypot(StandardError(std_a, n_a), StandardError(std_b, n_b));
}

std::vector<Claim> EvaluateClaims(const std::vector<GroupSummary>& groups) {
  const GroupSummary *trpo = nullptr, *aggrevated = nullptr, *shaping = nullptr;
  const GroupSummary *best_auc = nullptr, *both = nullptr;
  // a configuration of one seed has no spread: no claim across seeds can rest on it (an interim report
  // has such configurations while its sweep runs)
  for (const GroupSummary& g : groups) {
    if (g.runs < 2) continue;
    if (!g.thor) trpo = &g;
    else if (g.k == 1) aggrevated = &g;
    else if (g.k >= g.horizon) shaping = &g;
  }
  for (const GroupSummary& g : groups) {
    if (!Truncated(g)) continue;
    if (best_auc == nullptr || g.auc_mean > best_auc->auc_mean) best_auc = &g;
    // one k that does both, preferring the larger area when several do
    if (trpo && aggrevated && g.auc_mean > trpo->auc_mean && g.final_mean > aggrevated->final_mean &&
        (both == nullptr || g.auc_mean > both->auc_mean))
      both = &g;
  }
  std::vector<Claim> claims;
  claims.push_back(Compare("truncated_auc_over_trpo",
                           "THOR with some 1 < k < H learns faster than TRPO-GAE (area under the curve)",
                           best_auc, trpo, /*auc=*/true));
  claims.push_back(Compare("truncated_final_over_aggrevated",
                           "THOR with some 1 < k < H ends better than AggreVaTeD (k = 1; final reward)",
                           BestFinal(groups, [](int, int) { return true; }), aggrevated, /*auc=*/false));
  Claim one;
  one.id = "one_k_does_both";
  one.statement = "one truncated k does both: larger area than TRPO-GAE and better final reward than AggreVaTeD";
  one.applicable = best_auc && trpo && aggrevated;
  if (one.applicable) {
    one.decided = true;
    one.holds = both != nullptr;
    const GroupSummary& g = both ? *both : *best_auc;
    const Claim auc = Compare("", "", &g, trpo, true), fin = Compare("", "", &g, aggrevated, false);
    // it fails beyond seed noise only if every truncated k falls significantly short on one of the two
    one.significant = one.holds ? auc.significant && fin.significant : EveryKFallsShort(groups, *trpo, *aggrevated);
    one.evidence = Str(both ? "" : "no k does both; the best area: ", auc.evidence, "; ", fin.evidence);
    if (!auc.decided || !fin.decided)
      MarkUndecided(&one, Str(auc.undecided_why, !auc.decided && !fin.decided ? "; " : "", fin.undecided_why));
  }
  claims.push_back(one);
  claims.push_back(Compare("shaping_final_over_trpo", "shaping alone (THOR k = H) ends better than TRPO-GAE",
                           shaping, trpo, /*auc=*/false));
  // spread: the claim is that truncation lowers it, so the comparison is reversed
  Claim spread;
  spread.id = "truncation_lowers_spread";
  spread.statement = "truncated THOR (the k with the largest area) varies less over seeds than TRPO-GAE (std of the final reward)";
  spread.applicable = best_auc && trpo;
  if (spread.applicable) {
    spread.decided = true;
    spread.holds = best_auc->final_std < trpo->final_std;
    spread.evidence = Str("std of the final reward: ", best_auc->legend, " ", FormatFixed(best_auc->final_std, 3),
                          " against ", trpo->legend, " ", FormatFixed(trpo->final_std, 3));
    // a ratio of variances: no SE reported; significance is not claimed
    const std::string frozen = FrozenWhy(*best_auc, *trpo);
    if (!frozen.empty())
      MarkUndecided(&spread, frozen);
    else if (best_auc->final_std == 0 && trpo->final_std == 0)
      MarkUndecided(&spread, "neither side varies over seeds");
  }
  claims.push_back(spread);
  claims.push_back(Compare("k_20_30_over_smaller_k",
                           "THOR needs k of about 20-30% of H: its best k in [0.2 H, 0.3 H] ends better than its "
                           "best 1 < k < 0.2 H (final reward)",
                           BestFinal(groups, [](int k, int h) { return 5 * k >= h && 10 * k <= 3 * h; }),
                           BestFinal(groups, [](int k, int h) { return 5 * k < h; }), /*auc=*/false));
  return claims;
}

std::string Verdict(const Claim& claim) {
  if (!claim.applicable) return "not applicable";
  if (!claim.decided) return "cannot be decided";
  std::string v = claim.holds ? "holds" : "does not hold";
  if (claim.id != "truncation_lowers_spread") v += claim.significant ? " (significant)" : " (within seed noise)";
  return v;
}

Json ClaimsToJson(const std::vector<Claim>& claims) {
  Json out = Json::array();
  for (const Claim& c : claims)
    out.push_back({{"id", c.id},
                   {"statement", c.statement},
                   {"applicable", c.applicable},
                   {"decided", c.decided},
                   {"undecided_why", c.undecided_why},
                   {"holds", c.holds},
                   {"significant", c.significant},
                   {"verdict", Verdict(c)},
                   {"evidence", c.evidence}});
  return out;
}

ClaimsOverSweeps DecideClaimsOverSweeps(const std::vector<std::string>& dirs) {
  ClaimsOverSweeps over;
  over.dirs = dirs;
  for (const std::string& dir : dirs) {
    over.claims.push_back(EvaluateClaims(SummarizeSweep(exp::SweepDirOf(dir))));
    const std::vector<Claim>& claims = over.claims.back();
    // the claims come in one fixed order, so claim i of every sweep is the same claim
    for (size_t i = over.tallies.size(); i < claims.size(); ++i) over.tallies.push_back({claims[i].statement});
    for (size_t i = 0; i < claims.size(); ++i) {
      const Claim& c = claims[i];
      if (!c.applicable) continue;
      ++(!c.decided ? over.tallies[i].undecided : c.holds ? over.tallies[i].holds : over.tallies[i].fails);
    }
  }
  return over;
}

std::string ClaimsOverSweepsText(const ClaimsOverSweeps& over) {
  std::string out;
  for (size_t d = 0; d < over.dirs.size(); ++d) {
    out += over.dirs[d] + "\n";
    for (const Claim& c : over.claims[d]) {
      if (!c.applicable) continue;
      out += Printf("  %-34s %s\n", Verdict(c).c_str(), c.statement.c_str());
      if (!c.decided) out += "      because " + c.undecided_why + "\n";
      out += "      " + c.evidence + "\n";
    }
  }
  out += Printf("\nover %zu sweeps:\n", over.dirs.size());
  for (const ClaimTally& t : over.tallies)
    out += Printf("  holds in %d, does not hold in %d, cannot be decided in %d: ", t.holds, t.fails, t.undecided) +
           t.statement + "\n";
  return out;
}

}  // namespace thor::report
