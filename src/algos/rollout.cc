#include "thor/algos/rollout.h"

#include <algorithm>
#include <chrono>

#include "thor/algos/copy_sum.h"
#include "thor/core/check.h"

namespace thor::algos {

namespace {
// Growing per-copy storage of the steps of the current iteration.
struct CopyBuffer {
  Mat raw, obs, actions, dist;
  Vec rewards;
  IVec t;
  Index size = 0;
  Index episode_start = 0;

  void Reserve(Index cap, int obs_dim, int action_rows, int dist_rows) {
    if (raw.cols() >= cap && raw.rows() == obs_dim && dist.rows() == dist_rows) return;
    raw.conservativeResize(obs_dim, cap);
    obs.conservativeResize(obs_dim, cap);
    actions.conservativeResize(action_rows, cap);
    dist.conservativeResize(dist_rows, cap);
    rewards.conservativeResize(cap);
    t.conservativeResize(cap);
  }
};

// A finished path of one copy, within that copy's buffer.
struct Path {
  Index start, length;
  bool terminated;
};
}  // namespace

struct RolloutCollector::Impl {
  CopySum split;  // which copies this rank steps, and the exchange of the copies' step results
  envs::VectorEnv vec;
  uint64_t seed;
  Rng action_rng;
  std::vector<CopyBuffer> buffers;   // this rank's copies
  std::vector<std::vector<Path>> paths;
  std::vector<int> episode_copy;     // every copy's episode ends, in order
  std::vector<uint8_t> active;       // every copy
  Mat raw_all;                       // obs_dim x N: every copy's observation to act on
  std::vector<uint8_t> ended_all;    // every copy: its last step ended an episode
  std::vector<uint8_t> terminated_all;
  Mat mine;                          // (obs_dim + 2) x this rank's copies: observation, terminated, truncated
  Mat filtered, one_obs, dist, dist_all, actions, actions_all;
  nn::PolicyWorkspace ws;
  Index forward_columns = 0;
  double env_seconds = 0, comm_seconds = 0;

  Impl(const envs::VectorEnv::Factory& factory, int num_envs, int num_threads, uint64_t s, Comm* comm)
      : split(comm != nullptr ? comm : &SerialComm(), num_envs),
        vec(factory, split.count(), num_threads, split.first()), seed(s), action_rng(DeriveSeed(s, "actions")),
        buffers(size_t(split.count())), paths(size_t(split.count())), active(size_t(num_envs)) {}

  // every copy's current observation and whether its last step ended an episode, from the ranks
  void Exchange() {
    const int obs_dim = vec.obs_dim();
    mine.resize(obs_dim + 2, split.count());
    mine.topRows(obs_dim) = vec.observations();
    for (int c = 0; c < split.count(); ++c) {
      mine(obs_dim, c) = vec.terminated()[size_t(c)];
      mine(obs_dim + 1, c) = vec.truncated()[size_t(c)];
    }
    const Mat& all = split.Gather(mine);
    raw_all = all.topRows(obs_dim);
    const int n = split.num_copies();
    ended_all.resize(size_t(n));
    terminated_all.resize(size_t(n));
    for (int i = 0; i < n; ++i) {
      terminated_all[size_t(i)] = all(obs_dim, i) != 0;
      ended_all[size_t(i)] = all(obs_dim, i) != 0 || all(obs_dim + 1, i) != 0;
    }
  }
};

RolloutCollector::RolloutCollector(const envs::VectorEnv::Factory& factory, int num_envs, int num_threads,
                                   uint64_t seed, Comm* comm)
    : impl_(std::make_unique<Impl>(factory, num_envs, num_threads, seed, comm)) {}

RolloutCollector::~RolloutCollector() = default;

int RolloutCollector::obs_dim() const { return impl_->vec.obs_dim(); }
int RolloutCollector::horizon() const { return impl_->vec.env(0).horizon(); }
Index RolloutCollector::last_forward_columns() const { return impl_->forward_columns; }
double RolloutCollector::last_env_seconds() const { return impl_->env_seconds; }
double RolloutCollector::last_comm_seconds() const { return impl_->comm_seconds; }
std::string RolloutCollector::SaveRngState() const { return impl_->action_rng.SaveState(); }
void RolloutCollector::RestoreRngState(const std::string& state) { impl_->action_rng.RestoreState(state); }

void RolloutCollector::Collect(const nn::Policy& policy, nn::ObsFilter* filter, bool filter_update,
                               Index min_steps, uint64_t iteration, bool deterministic, Rollout* rollout) {
  Impl& m = *impl_;
  const int n = m.split.num_copies();
  const int first = m.split.first(), count = m.split.count();
  const bool one_rank = m.split.comm().size() == 1;
  const int obs_dim = m.vec.obs_dim();
  const int arows = policy.action_rows();
  const int drows = policy.dist_rows();
  THOR_CHECK_EQ(policy.obs_dim(), obs_dim);
  THOR_CHECK_EQ(filter->dim(), obs_dim);
  using Clock = std::chrono::steady_clock;
  const double comm_before = m.split.comm_seconds();
  m.env_seconds = 0;
  m.vec.Reset(DeriveSeed(DeriveSeed(m.seed, "reset"), iteration));
  m.Exchange();
  const Index cap = min_steps / n + 2 * Index(horizon()) + 16;  // in Index: 2 H can exceed int
  for (int c = 0; c < count; ++c) {
    m.buffers[size_t(c)].Reserve(cap, obs_dim, arows, drows);
    m.buffers[size_t(c)].size = 0;
    m.buffers[size_t(c)].episode_start = 0;
    m.paths[size_t(c)].clear();
  }
  m.episode_copy.clear();
  std::fill(m.active.begin(), m.active.end(), 1);
  m.filtered.resize(obs_dim, count);
  m.one_obs.resize(obs_dim, 1);
  m.dist.resize(drows, count);
  m.actions.resize(arows, count);
  if (!one_rank) {
    m.dist_all = Mat::Zero(drows, n);  // the other ranks' columns: any distribution draws as many numbers
    m.actions_all.resize(arows, n);
  }
  Index recorded = 0;
  int num_active = n;
  m.forward_columns = 0;

  while (num_active > 0) {
    // observation filter: update with the copies that act (all ranks' copies, in copy order), then
    // filter this rank's columns
    if (filter_update)
      for (int i = 0; i < n; ++i)
        if (m.active[size_t(i)]) filter->Update(m.raw_all.col(i));
    filter->Apply(m.raw_all.middleCols(first, count), m.filtered);
    // the policy on each copy's column alone; actions drawn for every copy in copy order
    for (int c = 0; c < count; ++c) {
      m.one_obs = m.filtered.col(c);
      policy.Forward(m.one_obs, &m.ws);
      m.dist.col(c) = m.ws.dist.col(0);
    }
    m.forward_columns += count;
    if (deterministic) {
      policy.Mode(m.dist, m.actions);
    } else if (one_rank) {
      policy.Sample(m.dist, m.action_rng, m.actions);
    } else {
      m.dist_all.middleCols(first, count) = m.dist;
      policy.Sample(m.dist_all, m.action_rng, m.actions_all);
      m.actions = m.actions_all.middleCols(first, count);
    }
    const std::vector<int>& t_now = m.vec.time_steps();
    for (int c = 0; c < count; ++c) {
      if (!m.active[size_t(first + c)]) continue;
      CopyBuffer& b = m.buffers[size_t(c)];
      if (b.size == b.raw.cols()) b.Reserve(2 * b.size + 16, obs_dim, arows, drows);
      b.raw.col(b.size) = m.vec.observations().col(c);
      b.obs.col(b.size) = m.filtered.col(c);
      b.actions.col(b.size) = m.actions.col(c);
      b.dist.col(b.size) = m.dist.col(c);
      b.t[b.size] = t_now[size_t(c)];
    }
    const Clock::time_point t0 = Clock::now();
    m.vec.Step(m.actions);
    m.env_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    const Vec& rewards = m.vec.rewards();
    m.Exchange();
    // the stopping rule over every copy, in copy order, identically on every rank
    for (int i = 0; i < n; ++i) {
      if (!m.active[size_t(i)]) continue;
      const int c = i - first;
      const bool mine = c >= 0 && c < count;
      if (mine) {
        CopyBuffer& b = m.buffers[size_t(c)];
        b.rewards[b.size] = rewards[c];
        ++b.size;
      }
      ++recorded;
      if (m.ended_all[size_t(i)]) {
        m.episode_copy.push_back(i);
        if (mine) {
          CopyBuffer& b = m.buffers[size_t(c)];
          m.paths[size_t(c)].push_back({b.episode_start, b.size - b.episode_start, bool(m.terminated_all[size_t(i)])});
          b.episode_start = b.size;
        }
        // start another episode only while the batch is short
        if (recorded >= min_steps) {
          m.active[size_t(i)] = 0;
          --num_active;
        }
      }
    }
  }

  // each copy's episodes as its batch
  rollout->num_copies = n;
  rollout->first_copy = first;
  rollout->num_steps = recorded;
  rollout->episode_copy = m.episode_copy;
  rollout->copies.resize(size_t(count));
  Vec my_returns(Index(m.episode_copy.size()));
  Index num_mine = 0;
  for (int c = 0; c < count; ++c) {
    const CopyBuffer& b = m.buffers[size_t(c)];
    Batch& batch = rollout->copies[size_t(c)];
    batch.raw_obs = b.raw.leftCols(b.size);
    batch.obs = b.obs.leftCols(b.size);
    batch.actions = b.actions.leftCols(b.size);
    batch.dist = b.dist.leftCols(b.size);
    batch.rewards = b.rewards.head(b.size);
    batch.time_steps = b.t.head(b.size);
    batch.path_start.clear();
    batch.path_length.clear();
    batch.path_terminated.clear();
    batch.episode_returns.resize(Index(m.paths[size_t(c)].size()));
    for (size_t p = 0; p < m.paths[size_t(c)].size(); ++p) {
      const Path& path = m.paths[size_t(c)][p];
      batch.path_start.push_back(path.start);
      batch.path_length.push_back(path.length);
      batch.path_terminated.push_back(path.terminated ? 1 : 0);
      batch.episode_returns[Index(p)] = b.rewards.segment(path.start, path.length).sum();
      my_returns[num_mine++] = batch.episode_returns[Index(p)];
    }
    batch.env_steps = b.size;
  }
  // every episode's return, gathered in (copy, path) order, then put in order of completion
  std::vector<Index> paths_of(size_t(n), 0);
  for (int i : m.episode_copy) ++paths_of[size_t(i)];
  std::vector<int> counts(size_t(m.split.comm().size()));
  std::vector<Index> path_begin(size_t(n) + 1, 0);  // copy i's paths start at path_begin[i] of the gather
  for (int i = 0; i < n; ++i) path_begin[size_t(i) + 1] = path_begin[size_t(i)] + paths_of[size_t(i)];
  for (int r = 0; r < m.split.comm().size(); ++r)
    counts[size_t(r)] = int(path_begin[size_t(m.split.FirstOf(r + 1))] - path_begin[size_t(m.split.FirstOf(r))]);
  THOR_CHECK_EQ(counts[size_t(m.split.comm().rank())], num_mine);
  Vec gathered(Index(m.episode_copy.size()));
  m.split.comm().AllGather(my_returns.data(), counts, gathered.data());
  m.comm_seconds = m.split.comm_seconds() - comm_before;
  rollout->episode_returns.resize(Index(m.episode_copy.size()));
  std::vector<Index> seen(size_t(n), 0);
  for (size_t e = 0; e < m.episode_copy.size(); ++e) {
    const int i = m.episode_copy[e];
    rollout->episode_returns[Index(e)] = gathered[path_begin[size_t(i)] + seen[size_t(i)]++];
  }
}

void RolloutCollector::Collect(const nn::Policy& policy, nn::ObsFilter* filter, bool filter_update,
                               Index min_steps, uint64_t iteration, bool deterministic, Batch* batch) {
  THOR_CHECK_EQ(impl_->split.comm().size(), 1);
  Rollout rollout;
  Collect(policy, filter, filter_update, min_steps, iteration, deterministic, &rollout);
  // the episodes of every copy in order of completion
  const Index T = rollout.num_steps;
  const Batch& b0 = rollout.copies[0];
  batch->raw_obs.resize(b0.raw_obs.rows(), T);
  batch->obs.resize(b0.obs.rows(), T);
  batch->actions.resize(b0.actions.rows(), T);
  batch->dist.resize(b0.dist.rows(), T);
  batch->rewards.resize(T);
  batch->time_steps.resize(T);
  batch->path_start.clear();
  batch->path_length.clear();
  batch->path_terminated.clear();
  batch->episode_returns = rollout.episode_returns;
  std::vector<int> seen(rollout.copies.size(), 0);
  Index at = 0;
  for (const int c : rollout.episode_copy) {
    const Batch& from = rollout.copies[size_t(c)];
    const int p = seen[size_t(c)]++;
    const Index s = from.path_start[size_t(p)], L = from.path_length[size_t(p)];
    batch->raw_obs.middleCols(at, L) = from.raw_obs.middleCols(s, L);
    batch->obs.middleCols(at, L) = from.obs.middleCols(s, L);
    batch->actions.middleCols(at, L) = from.actions.middleCols(s, L);
    batch->dist.middleCols(at, L) = from.dist.middleCols(s, L);
    batch->rewards.segment(at, L) = from.rewards.segment(s, L);
    batch->time_steps.segment(at, L) = from.time_steps.segment(s, L);
    batch->path_start.push_back(at);
    batch->path_length.push_back(L);
    batch->path_terminated.push_back(from.path_terminated[size_t(p)]);
    at += L;
  }
  THOR_CHECK_EQ(at, T);
  batch->env_steps = T;
}

}  // namespace thor::algos
