// Steps per second of the classic tasks: one env stepped with its time limit and reset when an
// episode ends (what a rollout does), and the vectorised runner over 1 and 2 threads. Actions are
// uniformly random, drawn before timing. Report medians over repetitions, e.g.
//   build-bench/bench/envs_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Targets (100x Gymnasium's Python on this machine): CartPole > 17 M/s, Acrobot > 2.2 M/s per core.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "thor/core/rng.h"
#include "thor/envs/registry.h"
#include "thor/envs/vector_env.h"

namespace thor::envs {
namespace {

constexpr int kNumActionSets = 1024;  // a power of two

void BM_EnvStep(benchmark::State& state, const std::string& id) {
  std::unique_ptr<Env> env = MakeEnv(id);
  Rng rng(/*seed=*/1);
  std::vector<Vec> actions(kNumActionSets, Vec(1));
  for (Vec& a : actions) a[0] = static_cast<double>(rng.UniformInt(env->action_space().n));
  Vec obs(env->obs_dim());
  env->Reset(/*seed=*/2, obs);
  int64_t t = 0, episodes = 0;
  for (auto _ : state) {
    const StepResult r = env->Step(actions[t & (kNumActionSets - 1)], obs);
    if (r.terminated || r.truncated) {
      env->Reset(obs);
      ++episodes;
    }
    benchmark::DoNotOptimize(obs.data());
    ++t;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["steps_per_episode"] = static_cast<double>(t) / static_cast<double>(episodes + 1);
}

void BM_VectorStep(benchmark::State& state, const std::string& id) {
  const int num_envs = static_cast<int>(state.range(0));
  const int num_threads = static_cast<int>(state.range(1));
  VectorEnv venv([&id] { return MakeEnv(id); }, num_envs, num_threads);
  Rng rng(/*seed=*/1);
  std::vector<Mat> actions(16, Mat(1, num_envs));
  for (Mat& a : actions)
    for (int i = 0; i < num_envs; ++i)
      a(0, i) = static_cast<double>(rng.UniformInt(venv.env(0).action_space().n));
  venv.Reset(/*seed=*/2);
  int t = 0;
  for (auto _ : state) {
    venv.Step(actions[t++ & 15]);
    benchmark::DoNotOptimize(venv.observations().data());
  }
  state.SetItemsProcessed(state.iterations() * num_envs);
}

// One thread: rates from CPU time, as for BM_EnvStep (robust to other processes on the machine).
void VectorArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"envs", "threads"})->Args({64, 1})->Args({1024, 1});
}
// Two threads: rates from wall-clock time (the calling thread's CPU time would flatter them).
void VectorThreadArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"envs", "threads"})->Args({64, 2})->Args({1024, 2})->UseRealTime();
}

BENCHMARK_CAPTURE(BM_EnvStep, CartPole, std::string("CartPole-v1"));
BENCHMARK_CAPTURE(BM_EnvStep, MountainCar, std::string("MountainCar-v0"));
BENCHMARK_CAPTURE(BM_EnvStep, Acrobot, std::string("Acrobot-v1"));
BENCHMARK_CAPTURE(BM_EnvStep, SRCartPole, std::string("SR-CartPole"));
BENCHMARK_CAPTURE(BM_VectorStep, CartPole, std::string("CartPole-v1"))->Apply(VectorArgs);
BENCHMARK_CAPTURE(BM_VectorStep, MountainCar, std::string("MountainCar-v0"))->Apply(VectorArgs);
BENCHMARK_CAPTURE(BM_VectorStep, Acrobot, std::string("Acrobot-v1"))->Apply(VectorArgs);
BENCHMARK_CAPTURE(BM_VectorStep, CartPole, std::string("CartPole-v1"))->Apply(VectorThreadArgs);
BENCHMARK_CAPTURE(BM_VectorStep, Acrobot, std::string("Acrobot-v1"))->Apply(VectorThreadArgs);

}  // namespace
}  // namespace thor::envs

BENCHMARK_MAIN();
