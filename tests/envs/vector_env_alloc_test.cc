// VectorEnv::Step and Env::Step allocate nothing (counted through a replaced operator new).
#include <gtest/gtest.h>

#include "testing/allocation_counter.h"

#include "thor/envs/registry.h"
#include "thor/envs/vector_env.h"

namespace thor::envs {
namespace {

TEST(NoAllocationTest, StepsAllocateNothing) {
  for (const std::string id : {"CartPole-v1", "MountainCar-v0", "Acrobot-v1", "SR-CartPole"}) {
    for (int threads : {1, 2}) {
      SCOPED_TRACE(id + " threads " + std::to_string(threads));
      VectorEnv venv([&id] { return MakeEnv(id, EnvOptions{.horizon = 20}); }, /*num_envs=*/8,
                     threads);
      venv.Reset(/*seed=*/1);
      const Mat actions = Mat::Ones(1, 8);
      venv.Step(actions);
      const long before = thor::testing::AllocationCount();
      for (int t = 0; t < 100; ++t) venv.Step(actions);  // crosses several autoresets
      EXPECT_EQ(thor::testing::AllocationCount() - before, 0);

      std::unique_ptr<Env> env = MakeEnv(id);
      Vec obs(env->obs_dim()), action = Vec::Ones(1);
      env->Reset(/*seed=*/2, obs);
      const long single = thor::testing::AllocationCount();
      for (int t = 0; t < 100; ++t) {
        const StepResult r = env->Step(action, obs);
        if (r.terminated || r.truncated) env->Reset(obs);
      }
      EXPECT_EQ(thor::testing::AllocationCount() - single, 0);
    }
  }
}

}  // namespace
}  // namespace thor::envs
