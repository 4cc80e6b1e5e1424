// `thor theory ...`: the finite-MDP theory of section 3 and the appendix (include/thor/tabular/).
//   thor theory lower-bound --gamma G --delta D --k K [--horizon H] [--json]
//   thor theory sweep --states S --actions A --branching B --seeds N --k 1,2,4,8 --eps E
//                     --noise uniform|sign|adversarial --gamma G [--seed X] [--max-policies M]
//                     [--out FILE.csv]
//   thor theory solve --mdp FILE.json [--k K] [--json]
//   thor theory report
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
#include "thor/tabular/k_step.h"
#include "thor/tabular/lower_bound_chain.h"
#include "thor/tabular/mdp_json.h"
#include "thor/tabular/sweep.h"
#include "thor/tabular/theory_report.h"

namespace thor::cli {
namespace {

void RequireDiscount(double gamma) {
  Require(gamma >= 0.0 && gamma < 1.0, Str("--gamma must be in [0, 1), got ", FormatShort(gamma, 10)));
}

void RequireHorizonK(int k) { Require(k >= 1, Str("--k must be >= 1, got ", k)); }

// The J and epsilon keys of `lower-bound --json` and `solve --json` (LowerBoundReport, SolveReport).
template <typename Report>
void PutPerformance(const Report& r, Json* out) {
  (*out)["J_optimal"] = r.j_optimal;
  (*out)["J_greedy"] = r.j_greedy;
  (*out)["J_lookahead"] = r.j_lookahead;
  (*out)["J_stationary"] = r.j_stationary;
  (*out)["epsilon"] = r.epsilon;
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
  out += Str("  policies by state (1 = a1 top, 2 = a2 bottom): optimal ", tabular::FormatPolicy(r.optimal),
             ", greedy ", tabular::FormatPolicy(r.greedy), ", lookahead ", tabular::FormatPolicy(r.lookahead),
             ", stationary ", tabular::FormatPolicy(r.stationary), "\n");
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
  PutPerformance(r, &out);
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
  const tabular::SolveReport r = tabular::SolveMdpWithOracle(in, args.k);
  if (!args.json) {
    std::fputs(tabular::FormatSolveReport(r, in.mdp, args.mdp).c_str(), stdout);
    return;
  }
  Json out;
  const Vec& v = r.optimal_values;
  out["V_optimal"] = std::vector<double>(v.data(), v.data() + v.size());
  out["pi_optimal"] = r.optimal;
  out["pi_greedy"] = r.greedy;
  out["pi_lookahead"] = r.lookahead;
  out["pi_stationary"] = r.stationary;
  out["stationary_exact"] = r.stationary_exact;
  PutPerformance(r, &out);
  std::printf("%s\n", out.dump().c_str());
}

// ---- report ------------------------------------------------------------------------------------

void RunReport() {
  const auto start = std::chrono::steady_clock::now();
  const tabular::TheoryReport report = tabular::ComputeTheoryReport();
  std::fputs(tabular::FormatTheoryReport(report).c_str(), stdout);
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
