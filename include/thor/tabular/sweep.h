// The k-sweep of Theorem 2 on random MDPs: for each seed a Garnet MDP and an oracle
// V^e = V* + eps * noise; for each k the receding-horizon lookahead policy and the stationary
// k-step policy (uniform state weighting), their gaps J(pi_k) - J(pi*) (uniform initial
// distribution) and the two bounds 2 gamma^k eps / (1 - gamma^k) and 2 gamma^k eps / (1 - gamma).
//
// The bounds are evaluated with the measured eps_s = ||V^e - V*||_inf of each seed (<= the nominal
// eps, so the check is at least as strict), and a violation is counted when the *sup-norm* gap
// max_s (V^pi_k(s) - V*(s)), which bounds the J gap, exceeds a bound by more than 1e-9.
// The stationary policy is found by exhaustive search when A^S <= max_policies (exact over
// deterministic policies), else by local search (not exact); `stationary_exact` says which.
#ifndef THOR_TABULAR_SWEEP_H_
#define THOR_TABULAR_SWEEP_H_

#include <cstdint>
#include <string>
#include <vector>

#include "thor/tabular/garnet.h"

namespace thor::tabular {

// Slack on violation counts, for rounding in exact solves.
inline constexpr double kBoundSlack = 1e-9;

struct SweepConfig {
  GarnetConfig garnet;                       // the random MDP family
  int num_seeds = 20;                        // seeds 0..N-1, each hashed with base_seed
  uint64_t base_seed = 0;                    // run seed
  std::vector<int> horizons = {1, 2, 4, 8};  // the k values, each >= 1
  double eps = 0.1;                          // nominal oracle error, >= 0
  OracleNoise noise = OracleNoise::kUniform; // noise model
  uint64_t max_policies = uint64_t{1} << 16; // exhaustive search limit on A^S

  bool Validate(std::string* error) const;
};

struct SweepRow {
  int horizon_k = 0;
  double eps_mean = 0;                                // mean measured ||V^e - V*||_inf
  double gap_lookahead_mean = 0, gap_lookahead_max = 0;    // J(pi_look) - J(pi*)
  double gap_stationary_mean = 0, gap_stationary_max = 0;  // J(pi_stat) - J(pi*)
  double bound_stationary_mean = 0;   // mean over seeds of 2 gamma^k eps_s / (1 - gamma^k)
  double bound_lookahead_mean = 0;    // mean over seeds of 2 gamma^k eps_s / (1 - gamma)
  double ratio_lookahead_max = 0;     // max over seeds of sup-gap / (2 gamma^k eps_s / (1-gamma^k))
  double ratio_stationary_max = 0;    // same for the stationary policy
  int lookahead_over_stationary_bound = 0;   // seeds with sup-gap(look) > 2g^k e/(1-g^k)
  int lookahead_over_lookahead_bound = 0;    // seeds with sup-gap(look) > 2g^k e/(1-g)
  int stationary_over_stationary_bound = 0;  // seeds with sup-gap(stat) > 2g^k e/(1-g^k)
  int stationary_over_lookahead_bound = 0;   // seeds with sup-gap(stat) > 2g^k e/(1-g)
  int theorem2_condition = 0;  // seeds whose stationary policy beats pi* in W_k at every state
  int theorem2_violations = 0; // seeds meeting the condition yet over 2g^k e/(1-g^k) (must be 0)
  int lookahead_optimal = 0;   // seeds where the lookahead policy's J equals J(pi*) (1e-9)
  int stationary_optimal = 0;  // same for the stationary policy
};

struct SweepResult {
  SweepConfig config;
  bool stationary_exact = false;
  double gap_greedy_mean = 0;  // k = 1 reference: one-step greedy (= lookahead at k = 1)
  std::vector<SweepRow> rows;  // one per k, in config order
};

// Runs the sweep; throws thor::Error if the config is invalid.
SweepResult RunSweep(const SweepConfig& config);

// A fixed-width table for the terminal (with a legend of the columns unless `legend` is false), and
// the same numbers as CSV (header + one line per k).
std::string FormatSweepTable(const SweepResult& result, bool legend = true);
std::string SweepLegend();
std::string SweepToCsv(const SweepResult& result);

}  // namespace thor::tabular

#endif  // THOR_TABULAR_SWEEP_H_
