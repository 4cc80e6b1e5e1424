#include "thor/tabular/sweep.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "thor/core/error.h"
#include "thor/core/format.h"
#include "thor/core/rng.h"
#include "thor/tabular/k_step.h"

namespace thor::tabular {
namespace {

// Whether A^S <= limit, without overflow.
bool PolicyCountAtMost(int num_actions, int num_states, uint64_t limit) {
  uint64_t count = 1;
  for (int s = 0; s < num_states; ++s) {
    if (count > limit / static_cast<uint64_t>(num_actions)) return false;
    count *= static_cast<uint64_t>(num_actions);
  }
  return true;
}

}  // namespace

bool SweepConfig::Validate(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (!garnet.Validate(error)) return false;
  if (num_seeds < 1) return fail(Str("sweep: number of seeds must be >= 1, got ", num_seeds));
  if (horizons.empty()) return fail("sweep: need at least one k");
  for (const int k : horizons)
    if (k < 1) return fail(Str("sweep: every k must be >= 1, got ", k));
  if (!(eps >= 0.0 && std::isfinite(eps)))
    return fail(Str("sweep: eps must be finite and >= 0, got ", eps));
  return true;
}

SweepResult RunSweep(const SweepConfig& config) {
  std::string error;
  if (!config.Validate(&error)) throw Error(error);
  const int n = config.garnet.num_states;
  const double gamma = config.garnet.discount;
  SweepResult result;
  result.config = config;
  result.stationary_exact = PolicyCountAtMost(config.garnet.num_actions, n, config.max_policies);
  StationaryOptions options;
  options.max_policies = config.max_policies;
  options.method =
      result.stationary_exact ? StationaryMethod::kExhaustive : StationaryMethod::kLocalSearch;
  const Vec weights = Vec::Constant(n, 1.0 / n);

  result.rows.resize(config.horizons.size());
  for (size_t i = 0; i < config.horizons.size(); ++i) result.rows[i].horizon_k = config.horizons[i];

  for (int seed = 0; seed < config.num_seeds; ++seed) {
    // one random MDP and one oracle per seed, shared by every k
    const uint64_t mdp_seed = DeriveSeed(config.base_seed, static_cast<uint64_t>(seed));
    const FiniteMdp mdp = MakeGarnet(config.garnet, mdp_seed);
    const OptimalSolution opt = SolveOptimal(mdp);
    Rng oracle_rng(DeriveSeed(mdp_seed, "oracle"));
    const Vec oracle = NoisyOracle(opt.values, config.eps, config.noise, &oracle_rng);
    const double eps_s = MaxAbsDiff(oracle, opt.values);
    const double j_star = Performance(mdp, opt.values);
    const Vec v_greedy = EvaluatePolicy(mdp, GreedyPolicy(mdp, oracle));
    result.gap_greedy_mean += (Performance(mdp, v_greedy) - j_star) / config.num_seeds;

    for (SweepRow& row : result.rows) {
      const int k = row.horizon_k;
      const double bound_k = StationaryBound(gamma, k, eps_s);
      const double bound_1 = LookaheadBound(gamma, k, eps_s);
      row.eps_mean += eps_s / config.num_seeds;
      row.bound_stationary_mean += bound_k / config.num_seeds;
      row.bound_lookahead_mean += bound_1 / config.num_seeds;

      // (a) receding-horizon lookahead
      const Vec v_look = EvaluatePolicy(mdp, LookaheadPolicy(mdp, oracle, k));
      const double gap_look = Performance(mdp, v_look) - j_star;
      const double sup_look = (v_look - opt.values).maxCoeff();
      row.gap_lookahead_mean += gap_look / config.num_seeds;
      row.gap_lookahead_max = std::max(row.gap_lookahead_max, gap_look);
      row.lookahead_over_stationary_bound += sup_look > bound_k + kBoundSlack;
      row.lookahead_over_lookahead_bound += sup_look > bound_1 + kBoundSlack;
      row.lookahead_optimal += gap_look <= 1e-9;

      // (b) stationary k-step policy
      const StationaryResult stat = StationaryKStepPolicy(mdp, oracle, k, weights, options);
      const Vec v_stat = EvaluatePolicy(mdp, stat.policy);
      const double gap_stat = Performance(mdp, v_stat) - j_star;
      const double sup_stat = (v_stat - opt.values).maxCoeff();
      row.gap_stationary_mean += gap_stat / config.num_seeds;
      row.gap_stationary_max = std::max(row.gap_stationary_max, gap_stat);
      row.stationary_over_stationary_bound += sup_stat > bound_k + kBoundSlack;
      row.stationary_over_lookahead_bound += sup_stat > bound_1 + kBoundSlack;
      row.stationary_optimal += gap_stat <= 1e-9;
      const bool condition =
          BeatsInKStepObjective(mdp, stat.policy, opt.policy, oracle, k, /*tolerance=*/1e-10);
      row.theorem2_condition += condition;
      row.theorem2_violations += condition && sup_stat > bound_k + kBoundSlack;

      // tightness: how close the sup-norm gaps come to Theorem 2's bound
      if (bound_k > 0.0) {
        row.ratio_lookahead_max = std::max(row.ratio_lookahead_max, sup_look / bound_k);
        row.ratio_stationary_max = std::max(row.ratio_stationary_max, sup_stat / bound_k);
      }
    }
  }
  return result;
}

std::string SweepLegend() {
  return "gap = J(pi_k) - J(pi*) (uniform start); bound_k = 2g^k e/(1-g^k), bound_1 = 2g^k e/(1-g) "
         "with e = ||Ve - V*||_inf measured per seed;\nL>bk etc. = seeds whose sup-norm gap of the "
         "Lookahead / Stationary policy exceeds bound_k / bound_1;\nthm2 = seeds whose stationary "
         "policy beats pi* in W_k at every state (Theorem 2's premise), T2viol = those over bound_k\n";
}

std::string FormatSweepTable(const SweepResult& result, bool legend) {
  const SweepConfig& c = result.config;
  std::string out = Str("k-sweep on Garnet MDPs: S=", c.garnet.num_states,
                        " A=", c.garnet.num_actions, " B=", c.garnet.branching,
                        " gamma=", Printf("%.10g", c.garnet.discount), " eps=",
                        Printf("%.10g", c.eps), " noise=",
                        OracleNoiseName(c.noise), " seeds=", c.num_seeds, "\n");
  out += Str("stationary policy: ",
             result.stationary_exact ? "exhaustive search (exact over deterministic policies)"
                                     : "local search (NOT exact)",
             "; one-step greedy gap (mean) = ", Printf("%.6f", result.gap_greedy_mean), "\n");
  if (legend) out += SweepLegend();
  char line[512];
  std::snprintf(line, sizeof(line), "%4s %10s | %10s %10s %10s %10s | %10s %10s | %5s %5s %5s %5s | %5s %5s\n",
                "k", "eps", "look_mean", "look_max", "stat_mean", "stat_max", "bound_k", "bound_1",
                "L>bk", "L>b1", "S>bk", "S>b1", "thm2", "T2viol");
  out += line;
  for (const SweepRow& r : result.rows) {
    std::snprintf(line, sizeof(line),
                  "%4d %10.6f | %10.6f %10.6f %10.6f %10.6f | %10.6f %10.6f | %5d %5d %5d %5d | "
                  "%5d %5d\n",
                  r.horizon_k, r.eps_mean, r.gap_lookahead_mean, r.gap_lookahead_max,
                  r.gap_stationary_mean, r.gap_stationary_max, r.bound_stationary_mean,
                  r.bound_lookahead_mean, r.lookahead_over_stationary_bound,
                  r.lookahead_over_lookahead_bound, r.stationary_over_stationary_bound,
                  r.stationary_over_lookahead_bound, r.theorem2_condition, r.theorem2_violations);
    out += line;
  }
  return out;
}

std::string SweepToCsv(const SweepResult& result) {
  const SweepConfig& c = result.config;
  std::string out =
      "states,actions,branching,gamma,eps,noise,seeds,stationary_exact,k,eps_measured_mean,"
      "gap_lookahead_mean,gap_lookahead_max,gap_stationary_mean,gap_stationary_max,"
      "bound_stationary_mean,bound_lookahead_mean,ratio_lookahead_max,ratio_stationary_max,"
      "lookahead_over_bound_k,lookahead_over_bound_1,stationary_over_bound_k,"
      "stationary_over_bound_1,theorem2_condition,theorem2_violations,lookahead_optimal,"
      "stationary_optimal\n";
  for (const SweepRow& r : result.rows) {
    out += Str(c.garnet.num_states, ",", c.garnet.num_actions, ",", c.garnet.branching, ",",
               Printf("%.10g", c.garnet.discount), ",", Printf("%.10g", c.eps), ",", OracleNoiseName(c.noise), ",", c.num_seeds, ",",
               result.stationary_exact ? 1 : 0, ",", r.horizon_k, ",", r.eps_mean, ",",
               r.gap_lookahead_mean, ",", r.gap_lookahead_max, ",", r.gap_stationary_mean, ",",
               r.gap_stationary_max, ",", r.bound_stationary_mean, ",", r.bound_lookahead_mean,
               ",", r.ratio_lookahead_max, ",", r.ratio_stationary_max, ",",
               r.lookahead_over_stationary_bound, ",", r.lookahead_over_lookahead_bound, ",",
               r.stationary_over_stationary_bound, ",", r.stationary_over_lookahead_bound, ",",
               r.theorem2_condition, ",", r.theorem2_violations, ",", r.lookahead_optimal, ",",
               r.stationary_optimal, "\n");
  }
  return out;
}

}  // namespace thor::tabular
