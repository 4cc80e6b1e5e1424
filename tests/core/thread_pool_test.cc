#include "thor/core/thread_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace thor {
namespace {

TEST(ThreadPoolTest, RunsEveryTaskOnceOnSeveralThreads) {
  ThreadPool pool(3);
  EXPECT_EQ(pool.num_threads(), 3);
  for (int round = 0; round < 50; ++round) {
    std::vector<std::atomic<int>> runs(17);
    pool.Run(17, [&](int i) { ++runs[size_t(i)]; });
    for (int i = 0; i < 17; ++i) ASSERT_EQ(runs[size_t(i)], 1) << "round " << round << " task " << i;
  }
  // tasks that wait for each other finish only if they run at once, on different threads
  std::atomic<int> arrived{0};
  pool.Run(2, [&](int) {
    ++arrived;
    while (arrived < 2) std::this_thread::yield();
  });
  EXPECT_EQ(arrived, 2);
}

TEST(ThreadPoolTest, OneThreadRunsInTheCallerInOrder) {
  ThreadPool pool(1);
  std::vector<int> order;
  const std::thread::id caller = std::this_thread::get_id();
  pool.Run(4, [&](int i) {
    EXPECT_EQ(std::this_thread::get_id(), caller);
    order.push_back(i);
  });
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3}));
  pool.Run(0, [&](int) { FAIL(); });
}

TEST(ThreadPoolTest, TheLowestFailingTaskIsRethrownAfterTheRound) {
  ThreadPool pool(2);
  std::atomic<int> done{0};
  try {
    pool.Run(8, [&](int i) {
      ++done;
      if (i == 3 || i == 6) throw std::runtime_error(std::to_string(i));
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "3");
  }
  EXPECT_EQ(done, 8);
  // the pool works on after a failure
  std::atomic<int> again{0};
  pool.Run(5, [&](int) { ++again; });
  EXPECT_EQ(again, 5);
}

}  // namespace
}  // namespace thor
