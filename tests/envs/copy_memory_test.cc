// The measured memory of env copies: a task that holds a known block per copy is measured at that block,
// and memory a copy first touches while stepping counts once the copies have stepped.
#include "thor/envs/copy_memory.h"

#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <vector>

#include "thor/core/error.h"

namespace thor::envs {
namespace {

constexpr size_t kBlock = size_t(1) << 20;  // 1 MiB per copy

// A one-dimensional task holding kBlock bytes per copy, written at construction or at its first step.
class BlockEnv final : public Env {
 public:
  explicit BlockEnv(bool touch_on_step)
      : Env(Spec(), Space::Box(Vec::Zero(1), Vec::Ones(1)),
            Space::Box(Vec::Constant(1, -1.0), Vec::Ones(1))),
        touch_on_step_(touch_on_step),
        block_(new char[kBlock]) {
    if (!touch_on_step_) std::memset(block_.get(), 1, kBlock);
  }
  int state_dim() const override { return 1; }
  Vec GetState() const override { return Vec::Zero(1); }
  void SetState(const Eigen::Ref<const Vec>&) override {}
  void Observe(Eigen::Ref<Vec> obs) const override { obs.setZero(); }

 protected:
  void DoReset(Rng&) override {}
  StepResult DoStep(const Eigen::Ref<const Vec>&) override {
    if (touch_on_step_ && !touched_) std::memset(block_.get(), 1, kBlock);
    touched_ = true;
    return {};
  }

 private:
  static EnvSpec Spec() {
    EnvSpec spec;
    spec.id = "Block-v0";
    spec.max_episode_steps = 1000;
    return spec;
  }

  bool touch_on_step_;
  bool touched_ = false;
  std::unique_ptr<char[]> block_;
};

TEST(CopyMemoryTest, MeasuresTheBlockEachCopyHolds) {
  const CopyMemory m = MeasureCopyMemory([] { return std::make_unique<BlockEnv>(/*touch_on_step=*/false); },
                                         /*copies=*/64, /*steps_per_copy=*/3);
  EXPECT_EQ(m.env, "Block-v0");
  EXPECT_EQ(m.copies, 64);
  EXPECT_EQ(m.steps, 64 * 3);
  EXPECT_GE(m.MadePerCopy(), 0.95 * double(kBlock));
  EXPECT_LE(m.PerCopy(), 1.2 * double(kBlock));
}

TEST(CopyMemoryTest, MemoryTouchedWhileSteppingCountsOnceStepped) {
  const CopyMemory m = MeasureCopyMemory([] { return std::make_unique<BlockEnv>(/*touch_on_step=*/true); },
                                         /*copies=*/64, /*steps_per_copy=*/2);
  EXPECT_LT(m.MadePerCopy(), 0.5 * double(kBlock));  // allocated but not yet resident
  EXPECT_GE(m.PerCopy(), 0.95 * double(kBlock));
}

TEST(CopyMemoryTest, RefusesNoCopiesAndNegativeSteps) {
  const VectorEnv::Factory make = [] { return std::make_unique<BlockEnv>(false); };
  EXPECT_THROW(MeasureCopyMemory(make, 0, 1), Error);
  EXPECT_THROW(MeasureCopyMemory(make, 1, -1), Error);
}

}  // namespace
}  // namespace thor::envs
