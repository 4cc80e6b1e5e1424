// Theorem 1's construction (appendix A of thor_paper.tex): a deterministic chain with a top line of
// states (cost 0) and a bottom line (cost 1), two actions, a1 = 0 to the next top state and
// a2 = 1 to the next bottom state, every episode starting at the top state s_0. The oracle is
// V^e = 0.5 + delta on top states and 0.5 - delta on bottom states, so |V^e - V*| = 0.5 + delta = eps
// (V* = 0 on top, 1 on bottom) and Q^e(top, a1) = gamma (0.5 + delta) > Q^e(top, a2) =
// gamma (0.5 - delta): for any delta > 0 the one-step greedy policy picks a2 *strictly* everywhere,
// rides the bottom line and pays gamma / (1 - gamma), while the optimum pays 0.
//
// Finite chain of length H >= 1 (2H + 2 states): top s_0..s_H (indices 0..H), bottom s'_1..s'_H
// (indices H+1..2H; s'_0 would be unreachable from s_0) and an absorbing end state (index 2H+1,
// cost 0, V^e = V* = 0) that s_H and s'_H enter under either action. The greedy policy pays
// gamma (1 - gamma^H) / (1 - gamma).
//
// Infinite chain (H = 0 here): all top states have the same cost, the same successors (the next top
// and bottom state) and the same oracle value, and likewise all bottom states, so the map
// s_i -> top, s'_i -> bottom is an exact lumping (bisimulation): values, Q-values, the greedy and
// lookahead policies (which read only state-local quantities) are identical on every top state, and
// the chain is the 2-state MDP top = 0, bottom = 1 with a1 -> top, a2 -> bottom. The stationary
// k-step search on it ranges over policies that treat all top (and all bottom) states alike; it
// finds a1 everywhere, which is optimal (J = 0), so no policy of the unlumped chain does better.
#ifndef THOR_TABULAR_LOWER_BOUND_CHAIN_H_
#define THOR_TABULAR_LOWER_BOUND_CHAIN_H_

#include "thor/core/types.h"
#include "thor/tabular/finite_mdp.h"

namespace thor::tabular {

// Smallest accepted delta: below ~1e-16, 0.5 + delta and 0.5 - delta round to the same double and
// the greedy choice becomes a tie (broken towards a1, the optimal action).
inline constexpr double kMinDelta = 1e-12;

struct ChainConfig {
  double discount = 0.9;  // gamma in [0, 1)
  double delta = 0.01;    // oracle offset, >= kMinDelta (delta = 0 makes the greedy choice a tie)
  int horizon = 0;        // chain length H; 0 = infinite chain (2 lumped states)

  bool Validate(std::string* error) const;
};

struct LowerBoundChain {
  FiniteMdp mdp;  // initial distribution: all mass on s_0 (index 0)
  Vec oracle;     // V^e
};

// Builds the chain; throws thor::Error if the config is invalid.
LowerBoundChain MakeLowerBoundChain(const ChainConfig& config);

struct LowerBoundReport {
  double epsilon = 0;       // ||V^e - V*||_inf (= 0.5 + delta)
  double j_optimal = 0;     // J(pi*)
  double j_greedy = 0;      // J of the one-step greedy policy of V^e
  double j_lookahead = 0;   // J of the k-step receding-horizon lookahead policy
  double j_stationary = 0;  // J of the stationary k-step policy (uniform nu over all states)
  bool stationary_exact = false;  // exhaustive search (A^S <= 2^16, H <= 7), else local search
  double greedy_gap_formula = 0;  // gamma/(1-gamma) (infinite) or gamma(1-gamma^H)/(1-gamma)
  DeterministicPolicy greedy, lookahead, stationary, optimal;
};

// Solves the chain exactly for the given k >= 1 (thor::Error otherwise).
LowerBoundReport AnalyseLowerBoundChain(const ChainConfig& config, int horizon_k);

}  // namespace thor::tabular

#endif  // THOR_TABULAR_LOWER_BOUND_CHAIN_H_
