#include "thor/envs/mujoco/bare_stepping.h"

#include <time.h>

#include <memory>
#include <vector>

#include "thor/core/error.h"
#include "thor/core/rng.h"
#include "thor/envs/mujoco/mujoco_env.h"
#include "thor/envs/registry.h"
#include "thor/envs/sparse_reward.h"

namespace thor::envs {
namespace {

constexpr int kSegment = 1000;  // steps between returns to the start state

double ThreadCpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// the MuJoCo env under `env` (null: none)
const MujocoEnv* PhysicsOf(const Env& env) {
  const Env* physics = &env;
  if (const auto* sparse = dynamic_cast<const SparseRewardEnv*>(physics)) physics = &sparse->base();
  return dynamic_cast<const MujocoEnv*>(physics);
}

}  // namespace

bool IsMujocoTask(const std::string& env_id) { return PhysicsOf(*MakeEnv(env_id)) != nullptr; }

BareSteppingResult TimeBareStepping(const std::string& env_id, long long steps, uint64_t seed) {
  Require(steps >= 1, Str("bare stepping needs at least 1 step, got ", steps));
  std::unique_ptr<Env> env = MakeEnv(env_id);
  // a sparse-reward task steps its dense twin's physics
  const MujocoEnv* mj = PhysicsOf(*env);
  Require(mj != nullptr, Str("bare stepping needs a MuJoCo task, got '", env_id, "'"));

  // the env's reset state and a segment of uniform actions
  Vec obs(env->obs_dim());
  env->Reset(seed, obs);
  const Vec start = env->GetState();
  Rng rng(seed);
  const Space& box = env->action_space();
  std::vector<Vec> actions;
  for (int t = 0; t < kSegment; ++t) {
    Vec action(env->act_dim());
    for (int i = 0; i < env->act_dim(); ++i) action[i] = rng.Uniform(box.low[i], box.high[i]);
    actions.push_back(action);
  }

  // the bare loop on a data of its own
  const mjModel* m = mj->model();
  const int frame_skip = mj->frame_skip();
  mjData* d = mj_makeData(m);
  auto to_start = [&] {
    mj_resetData(m, d);
    for (int i = 0; i < m->nq; ++i) d->qpos[i] = start[i];
    for (int i = 0; i < m->nv; ++i) d->qvel[i] = start[m->nq + i];
    mj_forward(m, d);
  };
  to_start();
  const double begin = ThreadCpuSeconds();
  int t = 0;
  for (long long s = 0; s < steps; ++s) {
    const Vec& action = actions[size_t(t)];
    for (int i = 0; i < m->nu; ++i) d->ctrl[i] = action[i];
    for (int k = 0; k < frame_skip; ++k) mj_step(m, d);
    if (++t == kSegment) {
      t = 0;
      to_start();
    }
  }
  BareSteppingResult r;
  r.seconds = ThreadCpuSeconds() - begin;
  mj_deleteData(d);
  r.env = env_id;
  r.steps = steps;
  r.frame_skip = frame_skip;
  return r;
}

}  // namespace thor::envs
