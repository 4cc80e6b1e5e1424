// The paper's claims about a sweep, each decided from its numbers (final reward and area under the
// curve over seeds): truncated THOR (1 < k < H) against TRPO-GAE and AggreVaTeD, shaping alone (k = H)
// against TRPO-GAE, the spread over seeds, and Figure 2's "k of 20-30% of H" (its best such k against
// the shorter truncations; not applicable without both, as in Figure 1's k values). A claim holds
// when the means are ordered as claimed;
// it is also marked significant when the difference exceeds twice its standard error (Welch's SE of
// the difference of two means), so that a 3-seed ordering is not read as more than it is. A claim
// cannot be decided when a side it compares never moved (a run whose largest KL step is below
// kFrozenKl: its ending says nothing about its method) or when both sides are the same constant on
// every seed (nothing separates them); such a claim neither holds nor fails.
#ifndef THOR_REPORT_CLAIMS_H_
#define THOR_REPORT_CLAIMS_H_

#include <string>
#include <vector>

#include "thor/core/json_config.h"
#include "thor/report/curves.h"

namespace thor::report {

struct Claim {
  std::string id;         // "truncated_auc_over_trpo", ...
  std::string statement;  // what the paper claims, in words
  bool applicable = false;  // the sweep has the configurations the claim compares
  bool decided = false;       // applicable, and neither side is frozen or both the same constant
  std::string undecided_why;  // why an applicable claim cannot be decided
  bool holds = false;         // decided, and the ordering is as claimed
  bool significant = false;   // decided, and |difference| > 2 standard errors
  std::string evidence;      // the numbers that decided it
};

// Standard error of a group's mean from its population std over `n` runs (sample variance inside;
// NaN for one run).
double StandardError(double population_std, int n);
// Welch's standard error of mean(a) - mean(b), from population stds.
double DifferenceSe(double std_a, int n_a, double std_b, int n_b);

// The claims of the paper that `groups` (one sweep's SummarizeSweep) can decide, in a fixed order.
std::vector<Claim> EvaluateClaims(const std::vector<GroupSummary>& groups);

// "holds" / "does not hold", with " (significant)" or " (within seed noise)"; "cannot be decided";
// "not applicable".
std::string Verdict(const Claim& claim);
Json ClaimsToJson(const std::vector<Claim>& claims);

}  // namespace thor::report

#endif  // THOR_REPORT_CLAIMS_H_
