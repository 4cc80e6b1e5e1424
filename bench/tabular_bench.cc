// Policy evaluation and value iteration on dense finite MDPs (include/thor/tabular/).
//   cmake -S . -B build-bench -G Ninja -DTHOR_BUILD_BENCH=ON && cmake --build build-bench -j2
//   build-bench/bench/tabular_bench
// MDPs are Garnet(S, A = 4, B = 10, gamma = 0.9), seed 1.
#include <benchmark/benchmark.h>

#include "thor/tabular/finite_mdp.h"
#include "thor/tabular/garnet.h"
#include "thor/tabular/k_step.h"

namespace thor::tabular {
namespace {

constexpr int kActions = 4;
constexpr int kBranching = 10;

FiniteMdp BenchMdp(int states) {
  GarnetConfig config;
  config.num_states = states;
  config.num_actions = kActions;
  config.branching = kBranching;
  config.discount = 0.9;
  return MakeGarnet(config, /*seed=*/1);
}

// Exact evaluation of a deterministic policy: build P_pi, LU-solve (I - gamma P_pi) V = c_pi.
void BM_PolicyEvaluation(benchmark::State& state) {
  const FiniteMdp mdp = BenchMdp(static_cast<int>(state.range(0)));
  DeterministicPolicy policy(static_cast<size_t>(mdp.num_states()));
  for (size_t s = 0; s < policy.size(); ++s) policy[s] = static_cast<int>(s % kActions);
  for (auto _ : state) {
    Vec v = EvaluatePolicy(mdp, policy);
    benchmark::DoNotOptimize(v.data());
  }
}
BENCHMARK(BM_PolicyEvaluation)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);

// Value iteration from V = 0 to an a-posteriori error bound of 1e-8.
void BM_ValueIteration(benchmark::State& state) {
  const FiniteMdp mdp = BenchMdp(static_cast<int>(state.range(0)));
  int iterations = 0;
  for (auto _ : state) {
    const ValueIterationResult vi = ValueIteration(mdp, /*tolerance=*/1e-8);
    iterations = vi.iterations;
    benchmark::DoNotOptimize(vi.values.data());
  }
  state.counters["backups"] = iterations;
}
BENCHMARK(BM_ValueIteration)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);

// One Bellman backup (Q = c + gamma P V for every action).
void BM_BellmanBackup(benchmark::State& state) {
  const FiniteMdp mdp = BenchMdp(static_cast<int>(state.range(0)));
  const Vec v = Vec::Ones(mdp.num_states());
  for (auto _ : state) {
    Mat q = QValues(mdp, v);
    benchmark::DoNotOptimize(q.data());
  }
}
BENCHMARK(BM_BellmanBackup)->Arg(1000)->Unit(benchmark::kMicrosecond);

// Exact optimum by policy iteration.
void BM_SolveOptimal(benchmark::State& state) {
  const FiniteMdp mdp = BenchMdp(static_cast<int>(state.range(0)));
  int sweeps = 0;
  for (auto _ : state) {
    const OptimalSolution opt = SolveOptimal(mdp);
    sweeps = opt.iterations;
    benchmark::DoNotOptimize(opt.values.data());
  }
  state.counters["sweeps"] = sweeps;
}
BENCHMARK(BM_SolveOptimal)->Arg(1000)->Unit(benchmark::kMillisecond);

// Receding-horizon k-step lookahead policy with k = 8.
void BM_LookaheadK8(benchmark::State& state) {
  const FiniteMdp mdp = BenchMdp(static_cast<int>(state.range(0)));
  const Vec oracle = Vec::Zero(mdp.num_states());
  for (auto _ : state) {
    DeterministicPolicy p = LookaheadPolicy(mdp, oracle, /*horizon_k=*/8);
    benchmark::DoNotOptimize(p.data());
  }
}
BENCHMARK(BM_LookaheadK8)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace thor::tabular

BENCHMARK_MAIN();
