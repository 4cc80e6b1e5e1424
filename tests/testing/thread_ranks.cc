#include "testing/thread_ranks.h"

#include <condition_variable>
#include <cstring>
#include <deque>
#include <exception>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include "thor/core/check.h"

namespace thor::testing {
namespace {

// Messages between the ranks, by (kind, source, destination), in the order they were sent.
class Mailboxes {
 public:
  void Post(int kind, int source, int dest, std::vector<double> data) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      boxes_[{kind, source, dest}].push_back(std::move(data));
    }
    arrived_.notify_all();
  }
  std::vector<double> Take(int kind, int source, int dest) {
    std::unique_lock<std::mutex> lock(mutex_);
    std::deque<std::vector<double>>& box = boxes_[{kind, source, dest}];
    arrived_.wait(lock, [&] { return !box.empty(); });
    std::vector<double> data = std::move(box.front());
    box.pop_front();
    return data;
  }

 private:
  std::mutex mutex_;
  std::condition_variable arrived_;
  std::map<std::tuple<int, int, int>, std::deque<std::vector<double>>> boxes_;
};

enum Kind { kChain, kDoubles, kGather, kText, kBarrier };

class ThreadRank final : public Comm {
 public:
  ThreadRank(int rank, int size, Mailboxes* boxes) : rank_(rank), size_(size), boxes_(boxes) {}
  int rank() const override { return rank_; }
  int size() const override { return size_; }

  void AllGather(const double* mine, const std::vector<int>& counts, double* all) override {
    const std::vector<double> part(mine, mine + counts[size_t(rank_)]);
    for (int r = 0; r < size_; ++r)
      if (r != rank_) boxes_->Post(kGather, rank_, r, part);
    int at = 0;
    for (int r = 0; r < size_; ++r) {
      const std::vector<double> from = r == rank_ ? part : boxes_->Take(kGather, r, rank_);
      THOR_CHECK_EQ(int(from.size()), counts[size_t(r)]);
      if (!from.empty()) std::memcpy(all + at, from.data(), sizeof(double) * from.size());
      at += counts[size_t(r)];
    }
  }
  void Broadcast(std::string* text) override {
    if (rank_ == 0) {
      for (int r = 1; r < size_; ++r) boxes_->Post(kText, 0, r, std::vector<double>(text->begin(), text->end()));
    } else {
      const std::vector<double> from = boxes_->Take(kText, 0, rank_);
      text->assign(from.begin(), from.end());
    }
  }
  void Broadcast(double* data, int n, int root) override {
    if (rank_ == root) {
      for (int r = 0; r < size_; ++r)
        if (r != root) boxes_->Post(kDoubles, root, r, std::vector<double>(data, data + n));
    } else {
      const std::vector<double> from = boxes_->Take(kDoubles, root, rank_);
      THOR_CHECK_EQ(int(from.size()), n);
      std::memcpy(data, from.data(), sizeof(double) * size_t(n));
    }
  }
  void SendDoubles(int dest, const double* data, int n) override {
    boxes_->Post(kChain, rank_, dest, std::vector<double>(data, data + n));
  }
  void ReceiveDoubles(int source, double* data, int n) override {
    const std::vector<double> from = boxes_->Take(kChain, source, rank_);
    THOR_CHECK_EQ(int(from.size()), n);
    std::memcpy(data, from.data(), sizeof(double) * size_t(n));
  }
  void Barrier() override {
    double none = 0;
    Broadcast(&none, 1, 0);
  }
  void Send(int, const std::vector<int64_t>&) override { THOR_CHECK_MSG(false, "not provided by thread ranks"); }
  bool Receive(std::vector<int64_t>*, int*, bool) override { THOR_CHECK_MSG(false, "not provided by thread ranks"); }
  [[noreturn]] void Abort(int code) override { std::exit(code); }

 private:
  int rank_, size_;
  Mailboxes* boxes_;
};

}  // namespace

void RunOnThreadRanks(int size, const std::function<void(Comm& comm)>& body) {
  Mailboxes boxes;
  std::vector<std::unique_ptr<ThreadRank>> ranks;
  for (int r = 0; r < size; ++r) ranks.push_back(std::make_unique<ThreadRank>(r, size, &boxes));
  std::vector<std::exception_ptr> errors(static_cast<size_t>(size));
  std::vector<std::thread> threads;
  for (int r = 0; r < size; ++r)
    threads.emplace_back([&, r] {
      try {
        body(*ranks[size_t(r)]);
      } catch (...) {
        errors[size_t(r)] = std::current_exception();
      }
    });
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : errors)
    if (e != nullptr) std::rethrow_exception(e);
}

}  // namespace thor::testing
