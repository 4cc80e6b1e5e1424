// Step allocates nothing: global operator new is counted while the MuJoCo tasks step.
#include <gtest/gtest.h>

#include "testing/allocation_counter.h"

#include "mujoco_test_util.h"

namespace thor::envs {
namespace {

TEST(MujocoStepAllocationTest, StepAllocatesNothing) {
  for (const std::string& id : testing::MujocoIds()) {
    std::unique_ptr<Env> env = testing::MujocoRegistry().Make(id);
    Vec obs(env->obs_dim());
    env->Reset(0, obs);
    Rng rng(1);
    std::vector<Vec> actions;
    for (int t = 0; t < 100; ++t) actions.push_back(testing::RandomAction(*env, rng));
    const long before = thor::testing::AllocationCount();
    for (int t = 0; t < 100; ++t) {
      const StepResult r = env->Step(actions[t], obs);
      if (r.terminated || r.truncated) env->Reset(obs);
    }
    EXPECT_EQ(thor::testing::AllocationCount() - before, 0) << id;
  }
}

}  // namespace
}  // namespace thor::envs
