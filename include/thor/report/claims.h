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

// The claims decided on each of several sweeps (e.g. one figure at several seed offsets) and, per
// claim, on how many of them it holds, fails or cannot be decided.
struct ClaimTally {
  std::string statement;
  int holds = 0, fails = 0, undecided = 0;  // sweeps where it is applicable
};
struct ClaimsOverSweeps {
  std::vector<std::string> dirs;          // as given
  std::vector<std::vector<Claim>> claims;  // per dir, EvaluateClaims of its sweep
  std::vector<ClaimTally> tallies;         // per claim, in EvaluateClaims' order
};
// `dirs` are sweep directories or `thor reproduce` outputs; throws thor::Error naming one that is not.
ClaimsOverSweeps DecideClaimsOverSweeps(const std::vector<std::string>& dirs);
// Each sweep's applicable claims with their verdict and evidence, then the tallies, as `thor claims`
// prints them.
std::string ClaimsOverSweepsText(const ClaimsOverSweeps& over);

}  // namespace thor::report

#endif  // THOR_REPORT_CLAIMS_H_
