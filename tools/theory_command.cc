// `thor theory ...`: the finite-MDP theory of section 3 and the appendix (include/thor/tabular/).
//   thor theory lower-bound --gamma G --delta D --k K [--horizon H] [--json]
//   thor theory sweep --states S --actions A --branching B --seeds N --k 1,2,4,8 --eps E
//                     --noise uniform|sign|adversarial --gamma G [--seed X] [--max-policies M]
//                     [--out FILE.csv]
//   thor theory solve --mdp FILE.json [--k K] [--json]
//   thor theory report
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "thor/core/format.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/json_config.h"
#include "thor/tabular/delayed_cost_mdp.h"
#include "thor/tabular/k_step.h"
#include "thor/tabular/lower_bound_chain.h"
#include "thor/tabular/mdp_json.h"
#include "thor/tabular/sweep.h"

namespace thor::cli {
namespace {

using tabular::DeterministicPolicy;

void RequireDiscount(double gamma) {
  Require(gamma >= 0.0 && gamma < 1.0, Str("--gamma must be in [0, 1), got ", FormatShort(gamma, 10)));
}

void RequireHorizonK(int k) { Require(k >= 1, Str("--k must be >= 1, got ", k)); }

std::string PolicyString(const DeterministicPolicy& policy) {
  std::string out;
  for (const int a : policy) out += static_cast<char>('1' + a);
  return out;
}

std::string VecString(const Vec& v) {
  std::string out = "[";
  for (Index i = 0; i < v.size(); ++i) out += Str(i ? ", " : "", FormatShort(v(i), 10));
  return out + "]";
}

// ---- lower-bound -------------------------------------------------------------------------------

struct LowerBoundArgs {
  double gamma = 0.9;
  double delta = 0.01;
  int k = 2;
  int horizon = 0;
  bool json = false;
};

std::string LowerBoundText(const LowerBoundArgs& args) {
  tabular::ChainConfig config;
  config.discount = args.gamma;
  config.delta = args.delta;
  config.horizon = args.horizon;
  const tabular::LowerBoundReport r = tabular::AnalyseLowerBoundChain(config, args.k);
  std::string out;
  out += Str("Theorem 1 chain: ",
             args.horizon == 0 ? std::string("infinite (lumped to top/bottom, 2 states)")
                               : Str("finite, H = ", args.horizon, " (", 2 * args.horizon + 2,
                                     " states)"),
             ", gamma = ", FormatShort(args.gamma, 10), ", delta = ", FormatShort(args.delta, 10), ", k = ", args.k,
             "\n");
  char line[256];
  auto row = [&](const char* name, double value, const std::string& note) {
    std::snprintf(line, sizeof(line), "  %-30s %14.10f  %s\n", name, value, note.c_str());
    out += line;
  };
  row("epsilon = ||Ve - V*||_inf", r.epsilon, "(0.5 + delta)");
  row("J(pi*)", r.j_optimal, "");
  row("J(one-step greedy on Ve)", r.j_greedy,
      Str("(formula ", FormatShort(r.greedy_gap_formula, 10), args.horizon == 0 ? " = gamma/(1-gamma))" : ")"));
  row("J(k-step lookahead)", r.j_lookahead, "");
  row("J(stationary k-step)", r.j_stationary,
      r.stationary_exact ? "(exhaustive search)" : "(local search, not exact)");
  row("bound 2g^k e/(1-g^k)", tabular::StationaryBound(args.gamma, args.k, r.epsilon),
      "(Theorem 2)");
  row("bound 2g^k e/(1-g)", tabular::LookaheadBound(args.gamma, args.k, r.epsilon),
      "(lookahead)");
  out += Str("  policies by state (1 = a1 top, 2 = a2 bottom): optimal ", PolicyString(r.optimal),
             ", greedy ", PolicyString(r.greedy), ", lookahead ", PolicyString(r.lookahead),
             ", stationary ", PolicyString(r.stationary), "\n");
  return out;
}

void RunLowerBound(const LowerBoundArgs& args) {
  RequireDiscount(args.gamma);
  RequireHorizonK(args.k);
  Require(args.delta >= tabular::kMinDelta && std::isfinite(args.delta),
          Str("--delta must be finite and >= ", FormatShort(tabular::kMinDelta, 10),
              " (smaller offsets round to a tie in double precision), got ", FormatShort(args.delta, 10)));
  Require(args.horizon >= 0,
          Str("--horizon must be >= 0 (0 = infinite chain), got ", args.horizon));
  if (!args.json) {
    std::fputs(LowerBoundText(args).c_str(), stdout);
    return;
  }
  tabular::ChainConfig config;
  config.discount = args.gamma;
  config.delta = args.delta;
  config.horizon = args.horizon;
  const tabular::LowerBoundReport r = tabular::AnalyseLowerBoundChain(config, args.k);
  Json out;
  out["J_optimal"] = r.j_optimal;
  out["J_greedy"] = r.j_greedy;
  out["J_lookahead"] = r.j_lookahead;
  out["J_stationary"] = r.j_stationary;
  out["epsilon"] = r.epsilon;
  std::printf("%s\n", out.dump().c_str());
}

// ---- sweep -------------------------------------------------------------------------------------

struct SweepArgs {
  int states = 8;
  int actions = 2;
  int branching = 2;
  int seeds = 20;
  uint64_t seed = 0;
  std::vector<int> ks = {1, 2, 4, 8};
  double eps = 0.1;
  std::string noise = "uniform";
  double gamma = 0.9;
  uint64_t max_policies = uint64_t{1} << 16;
  std::string out;
};

tabular::SweepConfig ToSweepConfig(const SweepArgs& args) {
  Require(args.states >= 1, Str("--states must be >= 1, got ", args.states));
  Require(args.actions >= 1, Str("--actions must be >= 1, got ", args.actions));
  Require(args.branching >= 1 && args.branching <= args.states,
          Str("--branching must be in [1, --states = ", args.states, "], got ", args.branching));
  Require(args.seeds >= 1, Str("--seeds must be >= 1, got ", args.seeds));
  Require(!args.ks.empty(), "--k needs at least one value");
  for (const int k : args.ks) RequireHorizonK(k);
  Require(args.eps >= 0.0 && std::isfinite(args.eps),
          Str("--eps must be finite and >= 0, got ", FormatShort(args.eps, 10)));
  RequireDiscount(args.gamma);
  tabular::SweepConfig config;
  config.garnet.num_states = args.states;
  config.garnet.num_actions = args.actions;
  config.garnet.branching = args.branching;
  config.garnet.discount = args.gamma;
  config.num_seeds = args.seeds;
  config.base_seed = args.seed;
  config.horizons = args.ks;
  config.eps = args.eps;
  config.noise = tabular::ParseOracleNoise(args.noise);
  config.max_policies = args.max_policies;
  return config;
}

void RunSweepCommand(const SweepArgs& args) {
  const tabular::SweepConfig config = ToSweepConfig(args);
  const tabular::SweepResult result = tabular::RunSweep(config);
  std::fputs(tabular::FormatSweepTable(result).c_str(), stdout);
  if (!args.out.empty()) {
    WriteFileAtomic(args.out, tabular::SweepToCsv(result));
    std::printf("wrote %s\n", args.out.c_str());
  }
}

// ---- solve -------------------------------------------------------------------------------------

struct SolveArgs {
  std::string mdp;
  int k = 2;
  bool json = false;
};

void RunSolve(const SolveArgs& args) {
  RequireHorizonK(args.k);
  const tabular::MdpWithOracle in = tabular::ReadMdpFile(args.mdp);
  const tabular::FiniteMdp& mdp = in.mdp;
  const tabular::OptimalSolution opt = tabular::SolveOptimal(mdp);
  const DeterministicPolicy greedy = tabular::GreedyPolicy(mdp, in.oracle);
  const DeterministicPolicy look = tabular::LookaheadPolicy(mdp, in.oracle, args.k);
  const Vec weights = Vec::Constant(mdp.num_states(), 1.0 / mdp.num_states());
  tabular::StationaryOptions options;
  options.max_policies = uint64_t{1} << 20;
  // exhaustive search when A^S fits the limit, else local search
  double count = std::pow(static_cast<double>(mdp.num_actions()), mdp.num_states());
  if (count > static_cast<double>(options.max_policies))
    options.method = tabular::StationaryMethod::kLocalSearch;
  const tabular::StationaryResult stat =
      tabular::StationaryKStepPolicy(mdp, in.oracle, args.k, weights, options);
  const Vec v_greedy = tabular::EvaluatePolicy(mdp, greedy);
  const Vec v_look = tabular::EvaluatePolicy(mdp, look);
  const Vec v_stat = tabular::EvaluatePolicy(mdp, stat.policy);
  const double eps = tabular::MaxAbsDiff(in.oracle, opt.values);
  if (args.json) {
    Json out;
    out["V_optimal"] = std::vector<double>(opt.values.data(), opt.values.data() + opt.values.size());
    out["pi_optimal"] = opt.policy;
    out["pi_greedy"] = greedy;
    out["pi_lookahead"] = look;
    out["pi_stationary"] = stat.policy;
    out["stationary_exact"] = stat.exact;
    out["J_optimal"] = tabular::Performance(mdp, opt.values);
    out["J_greedy"] = tabular::Performance(mdp, v_greedy);
    out["J_lookahead"] = tabular::Performance(mdp, v_look);
    out["J_stationary"] = tabular::Performance(mdp, v_stat);
    out["epsilon"] = eps;
    std::printf("%s\n", out.dump().c_str());
    return;
  }
  std::printf("MDP %s: S = %d, A = %d, gamma = %g, k = %d, eps = ||Ve - V*||_inf = %.10g\n",
              args.mdp.c_str(), mdp.num_states(), mdp.num_actions(), mdp.discount, args.k, eps);
  std::printf("  V*            %s\n", VecString(opt.values).c_str());
  std::printf("  %-13s %-12s %s\n", "policy", "actions", "J");
  std::printf("  %-13s %-12s %.10g\n", "optimal", PolicyString(opt.policy).c_str(),
              tabular::Performance(mdp, opt.values));
  std::printf("  %-13s %-12s %.10g\n", "greedy", PolicyString(greedy).c_str(),
              tabular::Performance(mdp, v_greedy));
  std::printf("  %-13s %-12s %.10g\n", "lookahead", PolicyString(look).c_str(),
              tabular::Performance(mdp, v_look));
  std::printf("  %-13s %-12s %.10g%s\n", "stationary", PolicyString(stat.policy).c_str(),
              tabular::Performance(mdp, v_stat), stat.exact ? "" : "  (local search, not exact)");
  std::printf("  (actions are printed 1-based, one character per state)\n");
}

// ---- report ------------------------------------------------------------------------------------

void RunReport() {
  const auto start = std::chrono::steady_clock::now();
  std::printf("THOR theory report: finite MDPs in costs (section 3 and appendix of the paper)\n\n");

  // Theorem 1: the chain, for a few k and both chain kinds
  std::printf("1. Theorem 1 chain, gamma = 0.9, delta = 0.01 (Ve = 0.5 +- delta on top/bottom, "
              "eps = 0.51).\n   The one-step greedy policy pays gamma/(1-gamma) = 9 on the "
              "infinite chain (98%% of its bound\n   2 gamma eps/(1-gamma) = 9.18); both k-step "
              "policies recover the optimum for k >= 2.\n");
  std::printf("   %-10s %3s %9s %9s %11s %12s %13s %11s\n", "chain", "k", "epsilon", "J(pi*)",
              "J(greedy)", "J(lookahead)", "J(stationary)", "greedy_fml");
  struct Case {
    int horizon, k;
  };
  for (const Case c : {Case{0, 1}, Case{0, 2}, Case{0, 4}, Case{5, 1}, Case{5, 2}, Case{5, 8}}) {
    tabular::ChainConfig config;
    config.horizon = c.horizon;
    const tabular::LowerBoundReport r = tabular::AnalyseLowerBoundChain(config, c.k);
    const std::string chain = c.horizon == 0 ? "infinite" : Str("H=", c.horizon);
    std::printf("   %-10s %3d %9.4f %9.4f %11.6f %12.6f %13.6f %11.6f\n", chain.c_str(), c.k,
                r.epsilon, r.j_optimal, r.j_greedy, r.j_lookahead, r.j_stationary,
                r.greedy_gap_formula);
  }

  // Theorem 2: the k-sweep for each noise model
  std::printf("\n2. Theorem 2 on random Garnet MDPs: both k-step policies beside both bounds.\n");
  std::fputs(tabular::SweepLegend().c_str(), stdout);
  int violations_k_look = 0, violations_1 = 0, violations_t2 = 0, violations_k_stat = 0;
  double ratio_look = 0.0, ratio_stat = 0.0;
  for (const char* noise : {"uniform", "sign", "adversarial"}) {
    SweepArgs args;
    args.states = 8;
    args.actions = 2;
    args.branching = 3;
    args.seeds = 100;
    args.eps = 0.5;
    args.noise = noise;
    const tabular::SweepResult result = tabular::RunSweep(ToSweepConfig(args));
    std::printf("\n");
    std::fputs(tabular::FormatSweepTable(result, /*legend=*/false).c_str(), stdout);
    for (const tabular::SweepRow& row : result.rows) {
      violations_k_look += row.lookahead_over_stationary_bound;
      violations_k_stat += row.stationary_over_stationary_bound;
      violations_1 += row.lookahead_over_lookahead_bound + row.stationary_over_lookahead_bound;
      violations_t2 += row.theorem2_violations;
      ratio_look = std::max(ratio_look, row.ratio_lookahead_max);
      ratio_stat = std::max(ratio_stat, row.ratio_stationary_max);
    }
  }

  // the delayed-cost register MDP: the lookahead policy attains its own bound
  std::printf("\n3. Delayed-cost register MDP (delayed_cost_mdp.h), gamma = 0.9, eps = 0.5, "
              "delta = 1e-3:\n   the lookahead policy pays 2g^k e/(1-g) - O(delta), above Theorem "
              "2's bound;\n   the stationary minimiser meets Theorem 2's premise and stays "
              "below it.\n");
  std::printf("   %3s %7s %13s %11s %11s %17s %8s\n", "k", "states", "gap(lookah.)", "bound_k",
              "bound_1", "sup-gap(station.)", "premise");
  for (const int k : {2, 3, 4}) {
    tabular::DelayedCostConfig config;
    config.horizon_k = k;
    const tabular::DelayedCostMdp d = tabular::MakeDelayedCostMdp(config);
    const tabular::OptimalSolution opt = tabular::SolveOptimal(d.mdp);
    const int n = d.mdp.num_states();
    const Vec v_look =
        tabular::EvaluatePolicy(d.mdp, tabular::LookaheadPolicy(d.mdp, d.oracle, k));
    const tabular::StationaryResult stat =
        tabular::StationaryKStepPolicy(d.mdp, d.oracle, k, Vec::Constant(n, 1.0 / n));
    const Vec v_stat = tabular::EvaluatePolicy(d.mdp, stat.policy);
    const bool premise =
        tabular::BeatsInKStepObjective(d.mdp, stat.policy, opt.policy, d.oracle, k);
    std::printf("   %3d %7d %13.6f %11.6f %11.6f %17.6f %8s\n", k, n,
                tabular::Performance(d.mdp, v_look) - tabular::Performance(d.mdp, opt.values),
                tabular::StationaryBound(0.9, k, config.eps),
                tabular::LookaheadBound(0.9, k, config.eps), (v_stat - opt.values).maxCoeff(),
                premise ? "yes" : "no");
  }

  // verdict
  std::printf("\n4. Verdict on the random MDPs of section 2 (3 noise models x 100 seeds x 4 k):\n");
  std::printf("   seeds over 2g^k e/(1-g): %d (lookahead and stationary)\n", violations_1);
  std::printf("   seeds over 2g^k e/(1-g^k): lookahead %d, stationary %d, of which with "
              "Theorem 2's premise %d\n",
              violations_k_look, violations_k_stat, violations_t2);
  std::printf("   largest sup-gap / (2g^k e/(1-g^k)): lookahead %.3f, stationary %.3f\n", ratio_look,
              ratio_stat);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("(report took %.2f s; thor theory sweep --help for other settings)\n", seconds);
}

}  // namespace

void AddTheoryCommands(CLI::App& app) {
  CLI::App* theory = app.add_subcommand("theory", "Finite-MDP theory: Theorems 1 and 2 of the paper");
  theory->require_subcommand(1);

  auto lb = std::make_shared<LowerBoundArgs>();
  CLI::App* lower = theory->add_subcommand(
      "lower-bound", "Theorem 1's chain: J of the optimal, greedy and both k-step policies");
  lower->add_option("--gamma", lb->gamma, "discount in [0, 1)")->capture_default_str();
  lower->add_option("--delta", lb->delta, "oracle offset >= 1e-12 (Ve = 0.5 +- delta)")
      ->capture_default_str();
  lower->add_option("--k", lb->k, "k-step horizon >= 1")->capture_default_str();
  lower->add_option("--horizon", lb->horizon, "chain length H (0 = infinite)")
      ->capture_default_str();
  lower->add_flag("--json", lb->json, "print one JSON object");
  lower->callback([lb] { RunLowerBound(*lb); });

  auto sw = std::make_shared<SweepArgs>();
  CLI::App* sweep = theory->add_subcommand("sweep", "k-sweep of Theorem 2 on random Garnet MDPs");
  sweep->add_option("--states", sw->states, "number of states S")->capture_default_str();
  sweep->add_option("--actions", sw->actions, "number of actions A")->capture_default_str();
  sweep->add_option("--branching", sw->branching, "successors per (s, a)")->capture_default_str();
  sweep->add_option("--seeds", sw->seeds, "number of random MDPs")->capture_default_str();
  sweep->add_option("--seed", sw->seed, "base seed")->capture_default_str();
  sweep->add_option("--k", sw->ks, "comma-separated k values")->delimiter(',')->capture_default_str();
  sweep->add_option("--eps", sw->eps, "oracle error eps >= 0")->capture_default_str();
  sweep->add_option("--noise", sw->noise, "uniform|sign|adversarial")->capture_default_str();
  sweep->add_option("--gamma", sw->gamma, "discount in [0, 1)")->capture_default_str();
  sweep->add_option("--max-policies", sw->max_policies,
                    "exhaustive stationary search up to this many A^S policies, else local search")
      ->capture_default_str();
  sweep->add_option("--out", sw->out, "CSV file to write (atomically)");
  sweep->callback([sw] { RunSweepCommand(*sw); });

  auto so = std::make_shared<SolveArgs>();
  CLI::App* solve = theory->add_subcommand("solve", "Solve an MDP given as JSON (see mdp_json.h)");
  solve->add_option("--mdp", so->mdp, "JSON file")->required();
  solve->add_option("--k", so->k, "k-step horizon >= 1")->capture_default_str();
  solve->add_flag("--json", so->json, "print one JSON object");
  solve->callback([so] { RunSolve(*so); });

  CLI::App* report = theory->add_subcommand("report", "Short report: Theorem 1 and a small sweep");
  report->callback([] { RunReport(); });
}

}  // namespace thor::cli
