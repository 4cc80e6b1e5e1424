#include "thor/envs/registry.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "envs/identity_env.h"
#include "envs/lqr_env.h"
#include "thor/core/error.h"

namespace thor::envs {
namespace {

using ::testing::HasSubstr;

// A registry with a user's own tasks, made without touching the built-in list.
Registry ToyRegistry() {
  Registry registry;
  registry.Add(testing::IdentityEnv().spec(), [] { return std::make_unique<testing::IdentityEnv>(); });
  registry.Add(testing::LqrEnv().spec(), [] { return std::make_unique<testing::LqrEnv>(); });
  return registry;
}

TEST(RegistryTest, MakesRegisteredTasksWithTheirSpecs) {
  Registry registry;
  EXPECT_TRUE(registry.Ids().empty());
  testing::IdentityEnv prototype;
  registry.Add(prototype.spec(), [] { return std::make_unique<testing::IdentityEnv>(); });
  EXPECT_TRUE(registry.Contains("Identity-toy"));
  EXPECT_FALSE(registry.Contains("identity-toy"));  // ids are exact
  EXPECT_EQ(registry.Ids(), std::vector<std::string>{"Identity-toy"});
  EXPECT_EQ(registry.Spec("Identity-toy").max_episode_steps, 10);
  std::unique_ptr<Env> env = registry.Make("Identity-toy");
  ASSERT_NE(env, nullptr);
  EXPECT_EQ(env->id(), "Identity-toy");
  EXPECT_EQ(env->horizon(), 10);
  EXPECT_EQ(env->act_dim(), 1);
}

TEST(RegistryTest, HorizonOverrideAndFreshCopies) {
  Registry registry;
  testing::IdentityEnv prototype;
  registry.Add(prototype.spec(), [] { return std::make_unique<testing::IdentityEnv>(); });
  EXPECT_EQ(registry.Make("Identity-toy", EnvOptions{/*horizon=*/3})->horizon(), 3);
  EXPECT_EQ(registry.Make("Identity-toy", EnvOptions{})->horizon(), 10);  // 0 keeps the default
  // every Make builds an independent env
  std::unique_ptr<Env> a = registry.Make("Identity-toy"), b = registry.Make("Identity-toy");
  a->SetState(Vec::Constant(1, 1.0));
  b->SetState(Vec::Constant(1, 0.0));
  EXPECT_EQ(a->GetState()[0], 1.0);
  EXPECT_NE(a.get(), b.get());
}

TEST(RegistryTest, UnknownIdsAreRefusedListingTheKnownOnes) {
  const Registry registry = ToyRegistry();
  EXPECT_EQ(registry.Ids(), (std::vector<std::string>{"Identity-toy", "LQR-toy"}));  // in order of Add
  EXPECT_EQ(registry.Make("LQR-toy")->id(), "LQR-toy");
  try {
    registry.Make("Pong-v5");
    ADD_FAILURE() << "no throw";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown env id 'Pong-v5' (known: Identity-toy, LQR-toy)"));
  }
  EXPECT_THROW(registry.Spec(""), Error);
}

TEST(RegistryDeathTest, DuplicateIdsAreABug) {
  Registry registry;
  testing::IdentityEnv prototype;
  registry.Add(prototype.spec(), [] { return std::make_unique<testing::IdentityEnv>(); });
  EXPECT_DEATH(registry.Add(prototype.spec(), [] { return std::make_unique<testing::IdentityEnv>(); }),
               "duplicate env id Identity-toy");
}

TEST(BuiltinRegistryTest, EveryIdMakesItsTask) {
  const Registry& builtin = BuiltinRegistry();
  for (const char* id : {"CartPole-v1", "MountainCar-v0", "Acrobot-v1", "SR-CartPole"})
    EXPECT_TRUE(builtin.Contains(id)) << id;
  for (const std::string& id : builtin.Ids()) {
    SCOPED_TRACE(id);
    std::unique_ptr<Env> env = MakeEnv(id);
    EXPECT_EQ(env->id(), id);
    EXPECT_EQ(env->horizon(), FindSpec(id).max_episode_steps);
    EXPECT_GT(env->horizon(), 0);
    EXPECT_EQ(&FindSpec(id), &builtin.Spec(id));
  }
}

}  // namespace
}  // namespace thor::envs
