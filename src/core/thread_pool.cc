#include "thor/core/thread_pool.h"

#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace thor {

// A round is posted under `mutex` by bumping `generation`; every thread, the caller's too, takes the
// next index from `next` until none is left, and the caller waits until every worker has left the round.
struct ThreadPool::Impl {
  std::vector<std::thread> workers;
  std::mutex mutex;
  std::condition_variable work_ready, work_done;
  uint64_t generation = 0;
  bool quit = false;
  int busy = 0;  // workers inside the current round

  const std::function<void(int)>* task = nullptr;
  int n = 0;
  std::atomic<int> next{0};
  std::exception_ptr error;  // the failure of the lowest index in this round
  int error_index = 0;

  void Drain() {
    for (int i = next.fetch_add(1); i < n; i = next.fetch_add(1)) {
      try {
        (*task)(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (error == nullptr || i < error_index) {
          error = std::current_exception();
          error_index = i;
        }
      }
    }
  }

  void WorkerLoop() {
    uint64_t seen = 0;
    while (true) {
      {
        std::unique_lock<std::mutex> lock(mutex);
        work_ready.wait(lock, [&] { return quit || generation != seen; });
        if (quit) return;
        seen = generation;
      }
      Drain();
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (--busy == 0) work_done.notify_one();
      }
    }
  }
};

ThreadPool::ThreadPool(int num_threads) : impl_(std::make_unique<Impl>()) {
  for (int t = 1; t < num_threads; ++t) impl_->workers.emplace_back([m = impl_.get()] { m->WorkerLoop(); });
}

ThreadPool::~ThreadPool() {
  Impl& m = *impl_;
  {
    std::lock_guard<std::mutex> lock(m.mutex);
    m.quit = true;
  }
  m.work_ready.notify_all();
  for (std::thread& worker : m.workers) worker.join();
}

int ThreadPool::num_threads() const { return int(impl_->workers.size()) + 1; }

void ThreadPool::Run(int n, const std::function<void(int)>& task) {
  Impl& m = *impl_;
  if (n <= 0) return;
  m.task = &task;
  m.n = n;
  m.next.store(0);
  m.error = nullptr;
  // one task, or no workers: no thread to wake
  const bool wake = !m.workers.empty() && n > 1;
  if (wake) {
    std::lock_guard<std::mutex> lock(m.mutex);
    m.busy = int(m.workers.size());
    ++m.generation;
  }
  if (wake) m.work_ready.notify_all();
  m.Drain();
  if (wake) {
    std::unique_lock<std::mutex> lock(m.mutex);
    m.work_done.wait(lock, [&] { return m.busy == 0; });
  }
  m.task = nullptr;
  if (m.error != nullptr) std::rethrow_exception(std::exchange(m.error, nullptr));
}

}  // namespace thor
