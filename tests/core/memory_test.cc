// The resident-set readings: the current size follows memory as it is touched, and the sampler's peak
// keeps a block that was freed before the peak was read.
#include "thor/core/memory.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <thread>

namespace thor {
namespace {

constexpr size_t kBlock = size_t(64) << 20;  // 64 MiB

// AddressSanitizer's allocator keeps freed blocks in quarantine, resident, to catch uses after free:
// there a freed block does not leave the resident set, and only glibc's return of it can be checked.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kFreedBlocksLeave = false;
#else
constexpr bool kFreedBlocksLeave = true;
#endif

// A block of kBlock bytes, every page written (so it is resident).
std::unique_ptr<char[]> TouchedBlock() {
  std::unique_ptr<char[]> block(new char[kBlock]);
  std::memset(block.get(), 1, kBlock);
  return block;
}

TEST(MemoryTest, ResidentBytesFollowsTouchedMemory) {
  const double before = ResidentBytes();
  ASSERT_TRUE(std::isfinite(before));
  EXPECT_GT(before, 0);
  std::unique_ptr<char[]> block = TouchedBlock();
  const double with = ResidentBytes();
  EXPECT_GE(with - before, 0.9 * double(kBlock));
  EXPECT_GE(PeakResidentBytes(), with);
  block.reset();  // glibc hands a block this large back to the kernel at once
  if (kFreedBlocksLeave) {
    EXPECT_LT(ResidentBytes() - before, 0.5 * double(kBlock));
  }
}

TEST(MemoryTest, ThePeakKeepsAFreedBlock) {
  // a peak of the whole process far above the block, as after other work: the kernel's peak does not
  // move, and only the samples can see the block
  std::unique_ptr<char[]> earlier[3] = {TouchedBlock(), TouchedBlock(), TouchedBlock()};
  for (auto& b : earlier) b.reset();
  const double base = ResidentBytes();
  PeakResidentSampler sampler(std::chrono::milliseconds(5));
  {
    std::unique_ptr<char[]> block = TouchedBlock();
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (kFreedBlocksLeave) {
    EXPECT_LT(ResidentBytes() - base, 0.5 * double(kBlock));
  }
  EXPECT_GE(sampler.PeakBytes() - base, 0.9 * double(kBlock));
}

TEST(MemoryTest, AWorkThatRaisesTheKernelsPeakGetsItExactly) {
  PeakResidentSampler sampler(std::chrono::hours(1));  // no sample in between
  const double base = ResidentBytes();
  {
    std::unique_ptr<char[]> blocks[6];
    for (auto& b : blocks) b = TouchedBlock();  // beyond the process's peak so far
  }
  EXPECT_GE(sampler.PeakBytes() - base, 0.9 * 6 * double(kBlock));
}

}  // namespace
}  // namespace thor
