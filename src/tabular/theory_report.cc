#include "thor/tabular/theory_report.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "thor/core/error.h"
#include "thor/core/format.h"
#include "thor/tabular/delayed_cost_mdp.h"
#include "thor/tabular/k_step.h"

namespace thor::tabular {
namespace {

// the report's settings (see the header)
constexpr double kReportDiscount = 0.9;
constexpr int kReportSeeds = 100;
constexpr double kReportSweepEps = 0.5;
// exhaustive stationary search for `thor theory solve` up to this many A^S policies
constexpr uint64_t kSolveMaxPolicies = uint64_t{1} << 20;

SweepConfig ReportSweepConfig(OracleNoise noise) {
  SweepConfig config;
  config.garnet.num_states = 8;
  config.garnet.num_actions = 2;
  config.garnet.branching = 3;
  config.garnet.discount = kReportDiscount;
  config.num_seeds = kReportSeeds;
  config.base_seed = 0;
  config.horizons = {1, 2, 4, 8};
  config.eps = kReportSweepEps;
  config.noise = noise;
  config.max_policies = uint64_t{1} << 16;
  return config;
}

DelayedCostRow AnalyseDelayedCost(int k) {
  DelayedCostConfig config;
  config.horizon_k = k;
  const DelayedCostMdp d = MakeDelayedCostMdp(config);
  const OptimalSolution opt = SolveOptimal(d.mdp);
  const int n = d.mdp.num_states();
  const Vec v_look = EvaluatePolicy(d.mdp, LookaheadPolicy(d.mdp, d.oracle, k));
  const StationaryResult stat =
      StationaryKStepPolicy(d.mdp, d.oracle, k, Vec::Constant(n, 1.0 / n));
  const Vec v_stat = EvaluatePolicy(d.mdp, stat.policy);
  DelayedCostRow row;
  row.horizon_k = k;
  row.num_states = n;
  row.gap_lookahead = Performance(d.mdp, v_look) - Performance(d.mdp, opt.values);
  row.bound_stationary = StationaryBound(config.discount, k, config.eps);
  row.bound_lookahead = LookaheadBound(config.discount, k, config.eps);
  row.sup_gap_stationary = (v_stat - opt.values).maxCoeff();
  row.premise = BeatsInKStepObjective(d.mdp, stat.policy, opt.policy, d.oracle, k);
  return row;
}

void AddToVerdict(const SweepResult& result, TheoryVerdict* verdict) {
  for (const SweepRow& row : result.rows) {
    verdict->lookahead_over_stationary_bound += row.lookahead_over_stationary_bound;
    verdict->stationary_over_stationary_bound += row.stationary_over_stationary_bound;
    verdict->over_lookahead_bound +=
        row.lookahead_over_lookahead_bound + row.stationary_over_lookahead_bound;
    verdict->theorem2_violations += row.theorem2_violations;
    verdict->ratio_lookahead_max = std::max(verdict->ratio_lookahead_max, row.ratio_lookahead_max);
    verdict->ratio_stationary_max =
        std::max(verdict->ratio_stationary_max, row.ratio_stationary_max);
  }
}

std::string FormatValues(const Vec& v) {
  std::string out = "[";
  for (Index i = 0; i < v.size(); ++i) out += Str(i ? ", " : "", FormatShort(v(i), 10));
  return out + "]";
}

}  // namespace

TheoryReport ComputeTheoryReport() {
  TheoryReport report;
  // 1. Theorem 1: the chain, for a few k and both chain kinds
  struct Case {
    int horizon, k;
  };
  for (const Case c : {Case{0, 1}, Case{0, 2}, Case{0, 4}, Case{5, 1}, Case{5, 2}, Case{5, 8}}) {
    ChainConfig config;
    config.discount = kReportDiscount;
    config.horizon = c.horizon;
    report.chain.push_back({c.horizon, c.k, AnalyseLowerBoundChain(config, c.k)});
  }
  // 2. Theorem 2: the k-sweep for each noise model, 4. summed into the verdict
  for (const OracleNoise noise :
       {OracleNoise::kUniform, OracleNoise::kSign, OracleNoise::kAdversarial}) {
    report.sweeps.push_back(RunSweep(ReportSweepConfig(noise)));
    AddToVerdict(report.sweeps.back(), &report.verdict);
  }
  // 3. the delayed-cost register MDP: the lookahead policy attains its own bound
  for (const int k : {2, 3, 4}) report.delayed_cost.push_back(AnalyseDelayedCost(k));
  return report;
}

std::string FormatTheoryReport(const TheoryReport& report) {
  std::string out =
      "THOR theory report: finite MDPs in costs (section 3 and appendix of the paper)\n\n";
  // 1. the chain table
  out += "1. Theorem 1 chain, gamma = 0.9, delta = 0.01 (Ve = 0.5 +- delta on top/bottom, "
         "eps = 0.51).\n   The one-step greedy policy pays gamma/(1-gamma) = 9 on the "
         "infinite chain (98% of its bound\n   2 gamma eps/(1-gamma) = 9.18); both k-step "
         "policies recover the optimum for k >= 2.\n";
  out += Printf("   %-10s %3s %9s %9s %11s %12s %13s %11s\n", "chain", "k", "epsilon", "J(pi*)",
                "J(greedy)", "J(lookahead)", "J(stationary)", "greedy_fml");
  for (const ChainCase& c : report.chain) {
    const LowerBoundReport& r = c.result;
    const std::string chain = c.chain_horizon == 0 ? "infinite" : Str("H=", c.chain_horizon);
    out += Printf("   %-10s %3d %9.4f %9.4f %11.6f %12.6f %13.6f %11.6f\n", chain.c_str(),
                  c.horizon_k, r.epsilon, r.j_optimal, r.j_greedy, r.j_lookahead, r.j_stationary,
                  r.greedy_gap_formula);
  }
  // 2. one sweep table per noise model
  out += "\n2. Theorem 2 on random Garnet MDPs: both k-step policies beside both bounds.\n";
  out += SweepLegend();
  for (const SweepResult& result : report.sweeps) {
    out += '\n';  // (not "\n" + ...: g++ 12 reports a false -Wrestrict on it)
    out += FormatSweepTable(result, /*legend=*/false);
  }
  // 3. the delayed-cost table
  out += "\n3. Delayed-cost register MDP (delayed_cost_mdp.h), gamma = 0.9, eps = 0.5, "
         "delta = 1e-3:\n   the lookahead policy pays 2g^k e/(1-g) - O(delta), above Theorem "
         "2's bound;\n   the stationary minimiser meets Theorem 2's premise and stays "
         "below it.\n";
  out += Printf("   %3s %7s %13s %11s %11s %17s %8s\n", "k", "states", "gap(lookah.)", "bound_k",
                "bound_1", "sup-gap(station.)", "premise");
  for (const DelayedCostRow& d : report.delayed_cost)
    out += Printf("   %3d %7d %13.6f %11.6f %11.6f %17.6f %8s\n", d.horizon_k, d.num_states,
                  d.gap_lookahead, d.bound_stationary, d.bound_lookahead, d.sup_gap_stationary,
                  d.premise ? "yes" : "no");
  // 4. the verdict
  const TheoryVerdict& v = report.verdict;
  out += "\n4. Verdict on the random MDPs of section 2 (3 noise models x 100 seeds x 4 k):\n";
  out += Printf("   seeds over 2g^k e/(1-g): %d (lookahead and stationary)\n",
                v.over_lookahead_bound);
  out += Printf("   seeds over 2g^k e/(1-g^k): lookahead %d, stationary %d, of which with "
                "Theorem 2's premise %d\n",
                v.lookahead_over_stationary_bound, v.stationary_over_stationary_bound,
                v.theorem2_violations);
  out += Printf("   largest sup-gap / (2g^k e/(1-g^k)): lookahead %.3f, stationary %.3f\n",
                v.ratio_lookahead_max, v.ratio_stationary_max);
  return out;
}

SolveReport SolveMdpWithOracle(const MdpWithOracle& in, int horizon_k) {
  Require(horizon_k >= 1, Str("k must be >= 1, got ", horizon_k));
  const FiniteMdp& mdp = in.mdp;
  SolveReport r;
  r.horizon_k = horizon_k;
  // the optimum and the one-step greedy and k-step lookahead policies of V^e
  const OptimalSolution opt = SolveOptimal(mdp);
  r.optimal_values = opt.values;
  r.optimal = opt.policy;
  r.greedy = GreedyPolicy(mdp, in.oracle);
  r.lookahead = LookaheadPolicy(mdp, in.oracle, horizon_k);
  // the stationary k-step policy: exhaustive search when A^S fits the limit, else local search
  StationaryOptions options;
  options.max_policies = kSolveMaxPolicies;
  const double count = std::pow(static_cast<double>(mdp.num_actions()), mdp.num_states());
  if (count > static_cast<double>(options.max_policies))
    options.method = StationaryMethod::kLocalSearch;
  const Vec weights = Vec::Constant(mdp.num_states(), 1.0 / mdp.num_states());
  const StationaryResult stat = StationaryKStepPolicy(mdp, in.oracle, horizon_k, weights, options);
  r.stationary = stat.policy;
  r.stationary_exact = stat.exact;
  // J of each policy and the oracle's error
  r.j_optimal = Performance(mdp, opt.values);
  r.j_greedy = Performance(mdp, EvaluatePolicy(mdp, r.greedy));
  r.j_lookahead = Performance(mdp, EvaluatePolicy(mdp, r.lookahead));
  r.j_stationary = Performance(mdp, EvaluatePolicy(mdp, r.stationary));
  r.epsilon = MaxAbsDiff(in.oracle, opt.values);
  return r;
}

std::string FormatSolveReport(const SolveReport& r, const FiniteMdp& mdp,
                              const std::string& name) {
  std::string out =
      Printf("MDP %s: S = %d, A = %d, gamma = %g, k = %d, eps = ||Ve - V*||_inf = %.10g\n",
             name.c_str(), mdp.num_states(), mdp.num_actions(), mdp.discount, r.horizon_k,
             r.epsilon);
  out += Printf("  V*            %s\n", FormatValues(r.optimal_values).c_str());
  out += Printf("  %-13s %-12s %s\n", "policy", "actions", "J");
  auto row = [&](const char* policy_name, const DeterministicPolicy& policy, double j,
                 const char* note) {
    out += Printf("  %-13s %-12s %.10g%s\n", policy_name, FormatPolicy(policy).c_str(), j, note);
  };
  row("optimal", r.optimal, r.j_optimal, "");
  row("greedy", r.greedy, r.j_greedy, "");
  row("lookahead", r.lookahead, r.j_lookahead, "");
  row("stationary", r.stationary, r.j_stationary,
      r.stationary_exact ? "" : "  (local search, not exact)");
  out += "  (actions are printed 1-based, one character per state)\n";
  return out;
}

std::string FormatPolicy(const DeterministicPolicy& policy) {
  std::string out;
  for (const int a : policy) out += static_cast<char>('1' + a);
  return out;
}

}  // namespace thor::tabular
