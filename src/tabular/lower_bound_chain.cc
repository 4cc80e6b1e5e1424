#include "thor/tabular/lower_bound_chain.h"

#include <cmath>

#include "thor/core/error.h"
#include "thor/tabular/k_step.h"

namespace thor::tabular {
namespace {

constexpr int kA1 = 0;  // to the next top state
constexpr int kA2 = 1;  // to the next bottom state
constexpr int kExhaustiveLimitLog2 = 16;

}  // namespace

bool ChainConfig::Validate(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (!(discount >= 0.0 && discount < 1.0))
    return fail(Str("chain: gamma must be in [0, 1), got ", discount));
  if (!(delta >= kMinDelta && std::isfinite(delta)))
    return fail(Str("chain: delta must be finite and >= ", kMinDelta,
                    " (smaller offsets round Q^e to a tie in double precision), got ", delta));
  if (horizon < 0) return fail(Str("chain: horizon H must be >= 0 (0 = infinite), got ", horizon));
  return true;
}

LowerBoundChain MakeLowerBoundChain(const ChainConfig& config) {
  std::string error;
  if (!config.Validate(&error)) throw Error(error);
  LowerBoundChain chain;
  FiniteMdp& mdp = chain.mdp;
  mdp.discount = config.discount;
  const double top_oracle = 0.5 + config.delta, bottom_oracle = 0.5 - config.delta;

  if (config.horizon == 0) {
    // infinite chain lumped to top (0) and bottom (1)
    const int n = 2;
    mdp.transitions.assign(2, Mat::Zero(n, n));
    mdp.transitions[kA1].col(0).setOnes();
    mdp.transitions[kA2].col(1).setOnes();
    mdp.costs.resize(n, 2);
    mdp.costs.row(0).setConstant(0.0);
    mdp.costs.row(1).setConstant(1.0);
    chain.oracle.resize(n);
    chain.oracle << top_oracle, bottom_oracle;
  } else {
    // top s_i = i (i = 0..H), bottom s'_i = H + i (i = 1..H), end = 2H + 1
    const int h = config.horizon, n = 2 * h + 2, end = 2 * h + 1;
    auto top = [](int i) { return i; };
    auto bottom = [h](int i) { return h + i; };
    mdp.transitions.assign(2, Mat::Zero(n, n));
    mdp.costs = Mat::Zero(n, 2);
    chain.oracle = Vec::Zero(n);
    for (int i = 0; i <= h; ++i) chain.oracle(top(i)) = top_oracle;
    for (int i = 1; i <= h; ++i) {
      chain.oracle(bottom(i)) = bottom_oracle;
      mdp.costs.row(bottom(i)).setConstant(1.0);
    }
    for (int i = 0; i < h; ++i) {
      for (const int from : {top(i), bottom(i)}) {
        if (i == 0 && from == bottom(0)) continue;  // s'_0 does not exist
        mdp.transitions[kA1](from, top(i + 1)) = 1.0;
        mdp.transitions[kA2](from, bottom(i + 1)) = 1.0;
      }
    }
    for (const int from : {top(h), bottom(h), end}) {
      mdp.transitions[kA1](from, end) = 1.0;
      mdp.transitions[kA2](from, end) = 1.0;
    }
  }
  mdp.initial = Vec::Zero(mdp.num_states());
  mdp.initial(0) = 1.0;
  RequireValid(mdp);
  return chain;
}

LowerBoundReport AnalyseLowerBoundChain(const ChainConfig& config, int horizon_k) {
  Require(horizon_k >= 1, Str("k-step horizon k must be >= 1, got ", horizon_k));
  const LowerBoundChain chain = MakeLowerBoundChain(config);
  const FiniteMdp& mdp = chain.mdp;
  LowerBoundReport report;
  const OptimalSolution opt = SolveOptimal(mdp);
  report.optimal = opt.policy;
  report.epsilon = MaxAbsDiff(chain.oracle, opt.values);
  report.j_optimal = Performance(mdp, opt.values);

  // one-step greedy policy of V^e (AggreVaTe's limit)
  report.greedy = GreedyPolicy(mdp, chain.oracle);
  report.j_greedy = Performance(mdp, EvaluatePolicy(mdp, report.greedy));
  const double gamma = config.discount;
  report.greedy_gap_formula = config.horizon == 0
                                  ? gamma / (1.0 - gamma)
                                  : gamma * (1.0 - std::pow(gamma, config.horizon)) / (1.0 - gamma);

  // (a) receding-horizon lookahead
  report.lookahead = LookaheadPolicy(mdp, chain.oracle, horizon_k);
  report.j_lookahead = Performance(mdp, EvaluatePolicy(mdp, report.lookahead));

  // (b) stationary k-step policy, uniform weighting over all states
  const int n = mdp.num_states();
  const Vec weights = Vec::Constant(n, 1.0 / n);
  StationaryOptions options;
  options.max_policies = uint64_t{1} << kExhaustiveLimitLog2;
  options.method = n <= kExhaustiveLimitLog2 ? StationaryMethod::kExhaustive
                                             : StationaryMethod::kLocalSearch;
  const StationaryResult stationary =
      StationaryKStepPolicy(mdp, chain.oracle, horizon_k, weights, options);
  report.stationary = stationary.policy;
  report.stationary_exact = stationary.exact;
  report.j_stationary = Performance(mdp, EvaluatePolicy(mdp, report.stationary));
  return report;
}

}  // namespace thor::tabular
