// One TRPO-GAE iteration on CartPole-v1 at 5000 steps, split into rollout, advantage, critic fit and
// policy step, for 32-32 and 64-64 policy and critic networks, float64 and float32 arithmetic, with
// one env copy (the default: batches of about 5000 steps) or 8 and 16 (whole episodes of every copy,
// so batches of about 7500), on one thread.
//
// Reports per iteration (mean over the benchmark's iterations): the time of each phase, the training
// throughput in env steps per second of training, the FLOPs of the network work (2 per multiply-add;
// matrix products only: forward, backward, Jacobian-vector products; elementwise tanh/exp not counted)
// and the fraction of 50 GFLOP/s, the double-precision rate one core reaches on these shapes (with
// float32 networks, --set precision=float32, the vector units do twice that).
//
//   cmake -S . -B build-bench -G Ninja -DTHOR_BUILD_BENCH=ON && cmake --build build-bench -j2 --target trpo_bench
//   ./build-bench/bench/trpo_bench
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <vector>

#include "thor/algos/policy_search.h"
#include "thor/core/logger.h"
#include "thor/envs/registry.h"
#include "thor/nn/mlp.h"

namespace {

// Multiply-adds per sample of a forward pass, a backward pass (weight gradients of every layer plus
// input gradients of every layer but the first) and a JVP (the same shape as the backward).
struct NetCost {
  double fwd = 0, bwd = 0, jvp = 0;
  explicit NetCost(const std::vector<int>& s) {
    for (size_t l = 0; l + 1 < s.size(); ++l) fwd += double(s[l]) * s[l + 1];
    const double first = double(s[0]) * s[1];
    bwd = 2 * fwd - first;
    jvp = 2 * fwd - first;
  }
};

void BM_TrpoIteration(benchmark::State& state) {
  const int h = int(state.range(0));
  thor::algos::PolicySearchConfig c;
  c.env = "CartPole-v1";
  c.algo = thor::algos::Algo::kTrpo;
  c.seed = 1;
  c.policy_hidden = c.critic_hidden = {h, h};
  c.timesteps_per_batch = 5000;
  c.num_envs = int(state.range(1));
  c.precision = state.range(2) != 0 ? thor::nn::Precision::kFloat32 : thor::nn::Precision::kFloat64;
  thor::algos::PolicySearch search(c, thor::algos::BuiltinEnvFactory(c), nullptr);
  const NetCost pc(search.policy_sizes()), cc(search.critic_sizes());
  // warm up a few iterations so that episodes have a realistic length
  int it = 0;
  for (; it < 3; ++it) search.Iterate(it);
  double rollout = 0, adv = 0, critic = 0, policy = 0, steps = 0, macs = 0, critic_evals = 0, critic_grads = 0;
  for (auto _ : state) {
    const thor::algos::IterationStats r = search.Iterate(it++);
    rollout += r.rollout_s;
    adv += r.advantage_s;
    critic += r.critic_s;
    policy += r.policy_s;
    steps += double(r.steps);
    critic_evals += double(r.critic_evals);
    critic_grads += double(r.critic_gradients);
    const double T = double(r.steps);
    macs += double(r.policy_columns) * pc.fwd;                   // rollout forward passes
    macs += 2 * T * cc.fwd;                                      // critic predictions (old values, warm start)
    macs += double(r.critic_evals) * T * cc.fwd;                 // L-BFGS values
    macs += double(r.critic_gradients) * T * cc.bwd;             // and gradients (accepted steps only)
    macs += T * (pc.fwd + pc.bwd);                               // surrogate gradient
    macs += double(r.cg_iterations + 1) * T * (pc.jvp + pc.bwd); // FVPs (CG + the step scale)
    macs += double(r.line_search_evals + 1) * T * pc.fwd;        // line search + KL/entropy pass
  }
  const double n = double(state.iterations());
  const double total = rollout + adv + critic + policy;
  state.counters["rollout_ms"] = 1e3 * rollout / n;
  state.counters["advantage_ms"] = 1e3 * adv / n;
  state.counters["critic_ms"] = 1e3 * critic / n;
  state.counters["policy_ms"] = 1e3 * policy / n;
  state.counters["steps_per_iter"] = steps / n;
  state.counters["critic_evals"] = critic_evals / n;
  state.counters["critic_grads"] = critic_grads / n;
  state.counters["train_steps_per_s"] = steps / total;
  state.counters["GFLOP_per_iter"] = 2 * macs / n * 1e-9;
  state.counters["GFLOP_per_s"] = 2 * macs / total * 1e-9;
  state.counters["frac_of_50GFLOPs"] = 2 * macs / total * 1e-9 / 50.0;
}

// One evaluation of the critic's loss gradient as L-BFGS does it, without the rest of an iteration:
// a forward and a backward pass of a 5-h-h-1 tanh network on 5000 columns. Shorter and steadier
// than BM_TrpoIteration, for comparing kernel changes.
void BM_CriticPasses(benchmark::State& state) {
  const int h = int(state.range(0));
  thor::nn::Mlp net(5, {h, h}, 1, thor::nn::Activation::kTanh);
  net.set_precision(state.range(1) != 0 ? thor::nn::Precision::kFloat32 : thor::nn::Precision::kFloat64);
  thor::Rng rng(1);
  net.InitGlorot(rng, 1.0);
  thor::Mat x(5, 5000), grad_out(1, 5000);
  for (thor::Index i = 0; i < x.size(); ++i) x.data()[i] = rng.Normal();
  for (thor::Index i = 0; i < grad_out.size(); ++i) grad_out.data()[i] = rng.Normal();
  thor::Vec grad(net.num_params());
  thor::nn::MlpWorkspace ws;
  for (auto _ : state) {
    net.Forward(x, &ws);
    net.Backward(x, &ws, grad_out, grad);
    benchmark::DoNotOptimize(grad.data());
  }
}
BENCHMARK(BM_CriticPasses)->ArgNames({"hidden", "float32"})->ArgsProduct({{32, 64}, {0, 1}})->Unit(benchmark::kMicrosecond);

// The run state written after every iteration (state_every = 1) for resuming, for the default run
// (5000 steps, one copy) of CartPole-v1 (task 0) or Hopper-v4 (task 1). The benchmark's time is a whole
// save as one thread does it: the fsync of the progress files the state points into, SaveState, the
// JSON dump with its checksum and the atomic write (fsync of the file and of its directory included).
// The run itself builds the text between two iterations (text_ms, the part the loop waits for) and
// leaves the write and its syncs to a thread of their own, which overlaps the next iteration. Counters:
// the wall time of one iteration of that run (mean of 3, timed first), and both as a share of it in %.
void BM_RunStateSave(benchmark::State& state) {
  const char* env = state.range(0) == 0 ? "CartPole-v1" : "Hopper-v4";
  if (!thor::envs::BuiltinRegistry().Contains(env)) {
    state.SkipWithError("this build has no MuJoCo tasks");
    return;
  }
  const int h = int(state.range(1));
  thor::algos::PolicySearchConfig c;
  c.env = env;
  c.seed = 1;
  c.policy_hidden = c.critic_hidden = {h, h};
  thor::algos::PolicySearch search(c, thor::algos::BuiltinEnvFactory(c), nullptr);
  const std::string dir = std::filesystem::temp_directory_path().string() + "/thor_bench_state";
  std::filesystem::create_directories(dir);
  thor::Logger logger(dir + "/progress.csv", dir + "/progress.jsonl");
  using Clock = std::chrono::steady_clock;
  auto seconds_since = [](Clock::time_point from) {
    return std::chrono::duration<double>(Clock::now() - from).count();
  };
  constexpr int kIterations = 3, kTexts = 20;
  Clock::time_point t0 = Clock::now();
  for (int it = 0; it < kIterations; ++it) {
    thor::algos::RecordMetrics(search.Iterate(it), &logger);
    logger.Dump();
  }
  const double iteration_s = seconds_since(t0) / kIterations;
  t0 = Clock::now();
  size_t bytes = 0;
  for (int i = 0; i < kTexts; ++i)
    bytes += thor::algos::RunStateText(search, kIterations, /*wall_s=*/0.0, logger.offsets()).size();
  const double text_s = seconds_since(t0) / kTexts;
  const std::string path = dir + "/state.json";
  t0 = Clock::now();
  int64_t saves = 0;
  for (auto _ : state) {
    logger.Sync();
    thor::algos::SaveRunState(path, search, kIterations, /*wall_s=*/0.0, logger.offsets());
    ++saves;
  }
  const double save_s = seconds_since(t0) / double(std::max<int64_t>(saves, 1));
  state.counters["bytes"] = double(bytes) / kTexts;
  state.counters["iteration_ms"] = 1e3 * iteration_s;
  state.counters["text_ms"] = 1e3 * text_s;
  state.counters["loop_%"] = 100.0 * text_s / iteration_s;
  state.counters["save_%"] = 100.0 * save_s / iteration_s;
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_RunStateSave)
    ->ArgNames({"task", "hidden"})
    ->Args({0, 32})
    ->Args({0, 64})
    ->Args({1, 64})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK(BM_TrpoIteration)
    ->ArgNames({"hidden", "num_envs", "float32"})
    ->Args({32, 1, 0})
    ->Args({64, 1, 0})
    ->Args({32, 8, 0})
    ->Args({64, 8, 0})
    ->Args({32, 16, 0})
    ->Args({32, 1, 1})
    ->Args({64, 1, 1})
    ->Args({32, 8, 1})
    ->Args({64, 8, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
