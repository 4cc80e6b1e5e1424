// A fixed set of worker threads that run the tasks 0, 1, ..., n-1 of a round, each once, on whichever
// thread is free first (the caller's among them). A task writes its results where its index says, so
// what a round computes never depends on the number of threads or on which thread ran which task.
#ifndef THOR_CORE_THREAD_POOL_H_
#define THOR_CORE_THREAD_POOL_H_

#include <functional>
#include <memory>

namespace thor {

class ThreadPool {
 public:
  // `num_threads` <= 1: every task runs in the calling thread, no thread is started.
  explicit ThreadPool(int num_threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int num_threads() const;
  // Runs task(i) for every i in [0, n) and returns when all have finished. A task's exception is
  // rethrown here after the round (the one of the lowest index when several fail). Allocates nothing;
  // not reentrant (a task must not call Run).
  void Run(int n, const std::function<void(int)>& task);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace thor

#endif  // THOR_CORE_THREAD_POOL_H_
