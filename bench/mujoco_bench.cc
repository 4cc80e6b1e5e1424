// MuJoCo tasks: environment steps per second against a bare loop of mj_step on the same model with the
// same frame skip (target: the env adds at most 10%).
//
//   BM_BareMjStep/<task>  ctrl = action, frame_skip × mj_step
//   BM_BareMjStepRne/<task>  the same plus mj_rnePostConstraint (what Gymnasium's do_simulation adds)
//   BM_EnvStepRaw/<task>  Env::StepRaw (defaults): the same physics plus mj_rnePostConstraint, observation,
//                         reward
//   BM_EnvStep/<task>     Env::Step with the time limit and a Reset whenever an episode ends
//   BM_Overhead/<task>    bare and env loops interleaved in blocks of 100 steps (order alternating),
//                         timed with the thread's CPU clock; counter env_over_bare = median over blocks
//                         of env time / bare time. Robust to the load of a shared machine, which drifts
//                         between the separate benchmarks above.
//                         The env runs with its defaults (mj_rnePostConstraint on, as Gymnasium).
//   BM_OverheadNoRne/<task>  the same with set_post_constraint_forces(false)
//
// The first two follow the same trajectory: both start from the env's reset state, apply the same 1000
// pre-drawn actions, and go back to the start state every 1000 steps (bare: mj_resetData, copy, mj_forward;
// env: SetState, which does the same). Run with
//   build-bench/bench/mujoco_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// and compare the medians.
#include <benchmark/benchmark.h>

#include <time.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "thor/core/rng.h"
#include "thor/envs/mujoco/mujoco_env.h"
#include "thor/envs/registry.h"

namespace thor::envs {
namespace {

constexpr int kSegment = 1000;  // steps between returns to the start state

const char* const kTasks[] = {"InvertedPendulum-v5", "InvertedDoublePendulum-v5", "Swimmer-v5", "Hopper-v5"};

struct Fixture {
  std::unique_ptr<Env> env;
  MujocoEnv* mj = nullptr;
  Vec start;
  std::vector<Vec> actions;
  Vec obs;

  explicit Fixture(const std::string& id) : env(MakeEnv(id)) {
    mj = dynamic_cast<MujocoEnv*>(env.get());
    obs.resize(env->obs_dim());
    env->Reset(/*seed=*/0, obs);
    start = env->GetState();
    Rng rng(1);
    for (int t = 0; t < kSegment; ++t) {
      Vec action(env->act_dim());
      for (int i = 0; i < env->act_dim(); ++i)
        action[i] = rng.Uniform(env->action_space().low[i], env->action_space().high[i]);
      actions.push_back(action);
    }
  }
};

void BareLoop(benchmark::State& state, const char* id, bool rne_post_constraint) {
  Fixture f(id);
  const mjModel* m = f.mj->model();
  const int frame_skip = f.mj->frame_skip();
  mjData* d = mj_makeData(m);
  auto to_start = [&] {
    mj_resetData(m, d);
    for (int i = 0; i < m->nq; ++i) d->qpos[i] = f.start[i];
    for (int i = 0; i < m->nv; ++i) d->qvel[i] = f.start[m->nq + i];
    mj_forward(m, d);
  };
  to_start();
  int t = 0;
  for (auto _ : state) {
    const Vec& action = f.actions[t];
    for (int i = 0; i < m->nu; ++i) d->ctrl[i] = action[i];
    for (int k = 0; k < frame_skip; ++k) mj_step(m, d);
    if (rne_post_constraint) mj_rnePostConstraint(m, d);
    benchmark::DoNotOptimize(d->qpos[0]);
    if (++t == kSegment) {
      t = 0;
      to_start();
    }
  }
  state.SetItemsProcessed(state.iterations());
  mj_deleteData(d);
}

void BM_BareMjStep(benchmark::State& state, const char* id) { BareLoop(state, id, false); }
void BM_BareMjStepRne(benchmark::State& state, const char* id) { BareLoop(state, id, true); }

void BM_EnvStepRaw(benchmark::State& state, const char* id) {
  Fixture f(id);
  f.mj->SetState(f.start);
  int t = 0;
  double reward_sum = 0.0;
  for (auto _ : state) {
    reward_sum += f.env->StepRaw(f.actions[t], f.obs).reward;
    benchmark::DoNotOptimize(f.obs.data());
    if (++t == kSegment) {
      t = 0;
      f.mj->SetState(f.start);
    }
  }
  benchmark::DoNotOptimize(reward_sum);
  state.SetItemsProcessed(state.iterations());
}

void BM_EnvStep(benchmark::State& state, const char* id) {
  Fixture f(id);
  int t = 0;
  for (auto _ : state) {
    const StepResult r = f.env->Step(f.actions[t], f.obs);
    benchmark::DoNotOptimize(f.obs.data());
    if (r.terminated || r.truncated) f.env->Reset(f.obs);
    if (++t == kSegment) t = 0;
  }
  state.SetItemsProcessed(state.iterations());
}

double ThreadSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void Overhead(benchmark::State& state, const char* id, bool post_constraint_forces) {
  constexpr int kBlock = 100;  // kSegment is a multiple
  Fixture f(id);
  f.mj->set_post_constraint_forces(post_constraint_forces);
  const mjModel* m = f.mj->model();
  const int frame_skip = f.mj->frame_skip();
  mjData* d = mj_makeData(m);
  auto bare_to_start = [&] {
    mj_resetData(m, d);
    for (int i = 0; i < m->nq; ++i) d->qpos[i] = f.start[i];
    for (int i = 0; i < m->nv; ++i) d->qvel[i] = f.start[m->nq + i];
    mj_forward(m, d);
  };
  bare_to_start();
  f.mj->SetState(f.start);
  int t0 = 0;
  long block = 0;
  std::vector<double> ratios;
  double reward_sum = 0.0;
  for (auto _ : state) {
    double bare_time = 0.0, env_time = 0.0;
    for (int pass = 0; pass < 2; ++pass) {
      const bool bare_pass = (pass == 0) == (block % 2 == 0);
      const double begin = ThreadSeconds();
      if (bare_pass) {
        for (int t = t0; t < t0 + kBlock; ++t) {
          for (int i = 0; i < m->nu; ++i) d->ctrl[i] = f.actions[t][i];
          for (int k = 0; k < frame_skip; ++k) mj_step(m, d);
        }
        bare_time = ThreadSeconds() - begin;
      } else {
        for (int t = t0; t < t0 + kBlock; ++t) reward_sum += f.env->StepRaw(f.actions[t], f.obs).reward;
        env_time = ThreadSeconds() - begin;
      }
    }
    benchmark::DoNotOptimize(d->qpos[0]);
    ratios.push_back(env_time / bare_time);
    ++block;
    t0 += kBlock;
    if (t0 == kSegment) {
      t0 = 0;
      bare_to_start();
      f.mj->SetState(f.start);
    }
  }
  benchmark::DoNotOptimize(reward_sum);
  std::nth_element(ratios.begin(), ratios.begin() + ratios.size() / 2, ratios.end());
  state.counters["env_over_bare"] = ratios[ratios.size() / 2];
  state.SetItemsProcessed(state.iterations() * 2 * kBlock);
  mj_deleteData(d);
}

void BM_Overhead(benchmark::State& state, const char* id) { Overhead(state, id, true); }
void BM_OverheadNoRne(benchmark::State& state, const char* id) { Overhead(state, id, false); }

int RegisterAll() {
  for (const char* id : kTasks) {
    benchmark::RegisterBenchmark((std::string("BM_BareMjStep/") + id).c_str(), BM_BareMjStep, id);
    benchmark::RegisterBenchmark((std::string("BM_BareMjStepRne/") + id).c_str(), BM_BareMjStepRne, id);
    benchmark::RegisterBenchmark((std::string("BM_EnvStepRaw/") + id).c_str(), BM_EnvStepRaw, id);
    benchmark::RegisterBenchmark((std::string("BM_EnvStep/") + id).c_str(), BM_EnvStep, id);
    benchmark::RegisterBenchmark((std::string("BM_Overhead/") + id).c_str(), BM_Overhead, id);
    benchmark::RegisterBenchmark((std::string("BM_OverheadNoRne/") + id).c_str(), BM_OverheadNoRne, id);
  }
  return 0;
}

}  // namespace
}  // namespace thor::envs

int main(int argc, char** argv) {
  thor::envs::RegisterAll();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
