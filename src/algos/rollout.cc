#include "thor/algos/rollout.h"

#include <algorithm>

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

struct Episode {
  int copy;
  Index start, length;
  bool terminated;
};
}  // namespace

struct RolloutCollector::Impl {
  envs::VectorEnv vec;
  uint64_t seed;
  Rng action_rng;
  std::vector<CopyBuffer> buffers;
  std::vector<Episode> episodes;
  std::vector<uint8_t> active;
  Mat filtered, actions;
  nn::PolicyWorkspace ws;
  Index forward_columns = 0;

  Impl(const envs::VectorEnv::Factory& factory, int num_envs, int num_threads, uint64_t s)
      : vec(factory, num_envs, num_threads), seed(s), action_rng(DeriveSeed(s, "actions")),
        buffers(num_envs), active(num_envs) {}
};

RolloutCollector::RolloutCollector(const envs::VectorEnv::Factory& factory, int num_envs, int num_threads,
                                   uint64_t seed)
    : impl_(std::make_unique<Impl>(factory, num_envs, num_threads, seed)) {}

RolloutCollector::~RolloutCollector() = default;

int RolloutCollector::obs_dim() const { return impl_->vec.obs_dim(); }
int RolloutCollector::horizon() const { return impl_->vec.env(0).horizon(); }
Index RolloutCollector::last_forward_columns() const { return impl_->forward_columns; }
std::string RolloutCollector::SaveRngState() const { return impl_->action_rng.SaveState(); }
void RolloutCollector::RestoreRngState(const std::string& state) { impl_->action_rng.RestoreState(state); }

void RolloutCollector::Collect(const nn::Policy& policy, nn::ObsFilter* filter, bool filter_update,
                               Index min_steps, uint64_t iteration, bool deterministic, Batch* batch) {
  Impl& m = *impl_;
  const int n = m.vec.num_envs();
  const int obs_dim = m.vec.obs_dim();
  const int arows = policy.action_rows();
  const int drows = policy.dist_rows();
  THOR_CHECK_EQ(policy.obs_dim(), obs_dim);
  THOR_CHECK_EQ(filter->dim(), obs_dim);
  m.vec.Reset(DeriveSeed(DeriveSeed(m.seed, "reset"), iteration));
  const Index cap = min_steps / n + 2 * horizon() + 16;
  for (CopyBuffer& b : m.buffers) {
    b.Reserve(cap, obs_dim, arows, drows);
    b.size = 0;
    b.episode_start = 0;
  }
  m.episodes.clear();
  std::fill(m.active.begin(), m.active.end(), 1);
  m.filtered.resize(obs_dim, n);
  m.actions.resize(arows, n);
  Index recorded = 0;
  int num_active = n;
  m.forward_columns = 0;

  while (num_active > 0) {
    const Mat& raw = m.vec.observations();
    // observation filter: update with the copies that act, then filter every column
    if (filter_update)
      for (int i = 0; i < n; ++i)
        if (m.active[i]) filter->Update(raw.col(i));
    filter->Apply(raw, m.filtered);
    // one batched forward pass for all copies, actions drawn in copy order
    policy.Forward(m.filtered, &m.ws);
    m.forward_columns += n;
    if (deterministic)
      policy.Mode(m.ws.dist, m.actions);
    else
      policy.Sample(m.ws.dist, m.action_rng, m.actions);
    const std::vector<int>& t_now = m.vec.time_steps();
    for (int i = 0; i < n; ++i) {
      if (!m.active[i]) continue;
      CopyBuffer& b = m.buffers[i];
      if (b.size == b.raw.cols()) b.Reserve(2 * b.size + 16, obs_dim, arows, drows);
      b.raw.col(b.size) = raw.col(i);
      b.obs.col(b.size) = m.filtered.col(i);
      b.actions.col(b.size) = m.actions.col(i);
      b.dist.col(b.size) = m.ws.dist.col(i);
      b.t[b.size] = t_now[i];
    }
    m.vec.Step(m.actions);
    const Vec& rewards = m.vec.rewards();
    for (int i = 0; i < n; ++i) {
      if (!m.active[i]) continue;
      CopyBuffer& b = m.buffers[i];
      b.rewards[b.size] = rewards[i];
      ++b.size;
      ++recorded;
      if (m.vec.terminated()[i] || m.vec.truncated()[i]) {
        m.episodes.push_back({i, b.episode_start, b.size - b.episode_start, bool(m.vec.terminated()[i])});
        b.episode_start = b.size;
        // start another episode only while the batch is short
        if (recorded >= min_steps) {
          m.active[i] = 0;
          --num_active;
        }
      }
    }
  }

  // gather the episodes into the batch, in order of completion
  batch->raw_obs.resize(obs_dim, recorded);
  batch->obs.resize(obs_dim, recorded);
  batch->actions.resize(arows, recorded);
  batch->dist.resize(drows, recorded);
  batch->rewards.resize(recorded);
  batch->time_steps.resize(recorded);
  batch->path_start.clear();
  batch->path_length.clear();
  batch->path_terminated.clear();
  batch->episode_returns.resize(Index(m.episodes.size()));
  Index at = 0;
  for (size_t e = 0; e < m.episodes.size(); ++e) {
    const Episode& ep = m.episodes[e];
    const CopyBuffer& b = m.buffers[ep.copy];
    batch->raw_obs.middleCols(at, ep.length) = b.raw.middleCols(ep.start, ep.length);
    batch->obs.middleCols(at, ep.length) = b.obs.middleCols(ep.start, ep.length);
    batch->actions.middleCols(at, ep.length) = b.actions.middleCols(ep.start, ep.length);
    batch->dist.middleCols(at, ep.length) = b.dist.middleCols(ep.start, ep.length);
    batch->rewards.segment(at, ep.length) = b.rewards.segment(ep.start, ep.length);
    batch->time_steps.segment(at, ep.length) = b.t.segment(ep.start, ep.length);
    batch->path_start.push_back(at);
    batch->path_length.push_back(ep.length);
    batch->path_terminated.push_back(ep.terminated ? 1 : 0);
    batch->episode_returns[Index(e)] = b.rewards.segment(ep.start, ep.length).sum();
    at += ep.length;
  }
  THOR_CHECK_EQ(at, recorded);
  batch->env_steps = recorded;
}

}  // namespace thor::algos
