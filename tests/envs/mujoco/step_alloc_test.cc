// Step allocates nothing: global operator new is counted while the MuJoCo tasks step.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "mujoco_test_util.h"

namespace {
std::atomic<long> allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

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
    const long before = allocations.load();
    for (int t = 0; t < 100; ++t) {
      const StepResult r = env->Step(actions[t], obs);
      if (r.terminated || r.truncated) env->Reset(obs);
    }
    EXPECT_EQ(allocations.load() - before, 0) << id;
  }
}

}  // namespace
}  // namespace thor::envs
