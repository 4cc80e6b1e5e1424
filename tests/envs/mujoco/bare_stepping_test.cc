#include "thor/envs/mujoco/bare_stepping.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "thor/core/error.h"

namespace thor::envs {
namespace {

using ::testing::HasSubstr;

TEST(BareSteppingTest, KnowsWhichTasksAreMujoco) {
  EXPECT_TRUE(IsMujocoTask("Hopper-v4"));
  EXPECT_TRUE(IsMujocoTask("SR-InvertedPendulum"));  // through its dense twin
  EXPECT_FALSE(IsMujocoTask("CartPole-v1"));
  EXPECT_THROW(IsMujocoTask("NoSuchTask-v0"), Error);
}

TEST(BareSteppingTest, StepsTheTaskModelWithItsFrameSkip) {
  // more than one segment, so the loop goes back to the start state once
  const BareSteppingResult r = TimeBareStepping("SR-InvertedDoublePendulum", 1500);
  EXPECT_EQ(r.env, "SR-InvertedDoublePendulum");
  EXPECT_EQ(r.steps, 1500);
  EXPECT_EQ(r.frame_skip, 5);
  EXPECT_GE(r.seconds, 0.0);
  EXPECT_EQ(TimeBareStepping("Hopper-v4", 10).frame_skip, 4);
}

TEST(BareSteppingTest, RefusesOtherTasksAndNoSteps) {
  try {
    TimeBareStepping("CartPole-v1", 10);
    ADD_FAILURE() << "accepted CartPole";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("needs a MuJoCo task, got 'CartPole-v1'"));
  }
  EXPECT_THROW(TimeBareStepping("Hopper-v4", 0), Error);
}

}  // namespace
}  // namespace thor::envs
