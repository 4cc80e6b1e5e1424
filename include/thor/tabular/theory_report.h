// The finite-MDP theory of section 3 and the appendix, as numbers: the report behind
// `thor theory report` and the solver behind `thor theory solve`.
//
// ComputeTheoryReport runs, with fixed settings,
//   1. Theorem 1's chain (lower_bound_chain.h), gamma = 0.9, delta = 0.01, infinite for k = 1, 2, 4
//      and H = 5 for k = 1, 2, 8;
//   2. the Theorem 2 k-sweep (sweep.h) on Garnet MDPs (S = 8, A = 2, branching 3, 100 seeds,
//      k = 1, 2, 4, 8, eps = 0.5, gamma = 0.9) for each noise model: uniform, sign, adversarial;
//   3. the delayed-cost register MDP (delayed_cost_mdp.h, defaults) for k = 2, 3, 4;
//   4. a verdict: the violation counts and largest bound ratios summed over the sweeps of 2.
// SolveMdpWithOracle computes the optimal, greedy, k-step lookahead and stationary k-step policies
// of any finite MDP with an oracle V^e, and their J (costs throughout, as in the paper).
// Both return structs; the Format* functions turn them into the CLI's text.
#ifndef THOR_TABULAR_THEORY_REPORT_H_
#define THOR_TABULAR_THEORY_REPORT_H_

#include <string>
#include <vector>

#include "thor/core/types.h"
#include "thor/tabular/finite_mdp.h"
#include "thor/tabular/lower_bound_chain.h"
#include "thor/tabular/mdp_json.h"
#include "thor/tabular/sweep.h"

namespace thor::tabular {

// One Theorem 1 chain solved for one k.
struct ChainCase {
  int chain_horizon = 0;  // H; 0 = infinite chain
  int horizon_k = 1;
  LowerBoundReport result;
};

// One delayed-cost register MDP: the lookahead policy's gap beside both bounds.
struct DelayedCostRow {
  int horizon_k = 0;
  int num_states = 0;
  double gap_lookahead = 0;       // J(pi_look) - J(pi*)
  double bound_stationary = 0;    // 2 gamma^k eps / (1 - gamma^k) (Theorem 2)
  double bound_lookahead = 0;     // 2 gamma^k eps / (1 - gamma)
  double sup_gap_stationary = 0;  // max_s V^pi_stat(s) - V*(s)
  bool premise = false;  // the stationary policy beats pi* in the k-step objective at every state
};

// Counts summed over every row of every sweep.
struct TheoryVerdict {
  int over_lookahead_bound = 0;  // seeds over 2g^k e/(1-g), lookahead and stationary together
  int lookahead_over_stationary_bound = 0;   // seeds over 2g^k e/(1-g^k), lookahead policy
  int stationary_over_stationary_bound = 0;  // same, stationary policy
  int theorem2_violations = 0;  // of those, seeds meeting Theorem 2's premise (must be 0)
  double ratio_lookahead_max = 0;   // largest sup-gap / (2g^k e/(1-g^k)), lookahead policy
  double ratio_stationary_max = 0;  // same, stationary policy
};

struct TheoryReport {
  std::vector<ChainCase> chain;               // part 1, in the order listed above
  std::vector<SweepResult> sweeps;            // part 2: uniform, sign, adversarial
  std::vector<DelayedCostRow> delayed_cost;   // part 3: k = 2, 3, 4
  TheoryVerdict verdict;                      // part 4
};

// Computes the whole report.
TheoryReport ComputeTheoryReport();

// The report as text, without a timing line.
std::string FormatTheoryReport(const TheoryReport& report);

struct SolveReport {
  int horizon_k = 0;
  double epsilon = 0;  // ||V^e - V*||_inf
  Vec optimal_values;  // V*
  DeterministicPolicy optimal, greedy, lookahead, stationary;
  double j_optimal = 0, j_greedy = 0, j_lookahead = 0, j_stationary = 0;
  bool stationary_exact = false;  // exhaustive search (A^S <= 2^20), else local search
};

// Solves `in` exactly and finds its greedy, k-step lookahead and stationary k-step policies
// (uniform state weighting); throws thor::Error if horizon_k < 1.
SolveReport SolveMdpWithOracle(const MdpWithOracle& in, int horizon_k);

// The solve result as text; `name` labels the MDP (its file).
std::string FormatSolveReport(const SolveReport& report, const FiniteMdp& mdp,
                              const std::string& name);

// A policy as one character per state, actions 1-based: [0, 1, 0] -> "121".
std::string FormatPolicy(const DeterministicPolicy& policy);

}  // namespace thor::tabular

#endif  // THOR_TABULAR_THEORY_REPORT_H_
