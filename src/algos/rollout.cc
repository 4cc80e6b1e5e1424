#include "thor/algos/rollout.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "thor/core/check.h"

namespace thor::algos {

namespace {
// Growing storage of one copy's steps, kept from iteration to iteration.
struct CopyBuffer {
  Mat raw, obs, actions, dist;
  Vec rewards;
  IVec t;
  Index size = 0;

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

// One env copy and what it needs to run its episodes alone.
struct CopyRun {
  std::unique_ptr<envs::Env> env;
  CopyBuffer buffer;
  std::vector<Path> paths;
  nn::PolicyWorkspace ws;
  Vec obs;      // the observation to act on
  Mat action;   // action_rows x 1
  nn::ObsFilter stats;  // the observations it acted on in the last Collect
  double env_seconds = 0;
};

// Copy i's share of min_steps: min_steps split into n nearly equal contiguous parts, at least 1.
Index StepBudget(Index min_steps, int n, int i) {
  const Index share = min_steps * (i + 1) / n - min_steps * i / n;
  return std::max<Index>(share, 1);
}

// Filter statistics packed as one column [count; mean; m2] (2 dim + 1 rows), for CopySum::Fold.
void Pack(const nn::ObsFilter& f, Eigen::Ref<Vec> out) {
  const Index d = f.dim();
  out[0] = double(f.count());
  out.segment(1, d) = f.mean();
  out.segment(1 + d, d) = f.m2();
}

nn::ObsFilter Unpack(const Eigen::Ref<const Vec>& packed, double clip) {
  const Index d = (packed.size() - 1) / 2;
  nn::ObsFilter f(int(d), clip);
  f.SetState(int64_t(packed[0]), packed.segment(1, d), packed.segment(1 + d, d));
  return f;
}
}  // namespace

struct RolloutCollector::Impl {
  std::unique_ptr<CopySum> own_split;  // for a collector on its own
  CopySum* split;  // which copies this rank runs, over which threads, and the sums over all copies
  uint64_t seed;
  std::vector<CopyRun> runs;  // this rank's copies
  int obs_dim = 0;
  Index forward_columns = 0;
  double env_seconds = 0;

  void Make(const envs::VectorEnv::Factory& factory) {
    runs.resize(size_t(split->count()));
    for (CopyRun& r : runs) {
      r.env = factory();
      THOR_CHECK(r.env != nullptr);
      THOR_CHECK_EQ(r.env->obs_dim(), runs.front().env->obs_dim());
    }
    obs_dim = runs.front().env->obs_dim();
  }

  // copy c's episodes of this iteration, alone: its own reset and action streams, the frozen filter
  void Run(int c, const nn::Policy& policy, const nn::ObsFilter& filter, bool filter_update, Index min_steps,
           uint64_t iteration, bool deterministic, Batch* out) {
    using Clock = std::chrono::steady_clock;
    CopyRun& r = runs[size_t(c)];
    envs::Env& env = *r.env;
    CopyBuffer& b = r.buffer;
    const int i = split->first() + c;
    const int arows = policy.action_rows(), drows = policy.dist_rows();
    const Index budget = StepBudget(min_steps, split->num_copies(), i);
    b.Reserve(budget + 2 * Index(env.horizon()) + 16, obs_dim, arows, drows);  // in Index: 2 H can exceed int
    b.size = 0;
    r.paths.clear();
    r.env_seconds = 0;
    r.obs.resize(obs_dim);
    r.action.resize(arows, 1);
    Rng rng(DeriveSeed(DeriveSeed(DeriveSeed(seed, "actions"), iteration), uint64_t(i)));
    env.Reset(DeriveSeed(DeriveSeed(DeriveSeed(seed, "reset"), iteration), uint64_t(i)), r.obs);
    Index episode_start = 0;
    int t = 0;
    while (true) {
      if (b.size == b.raw.cols()) b.Reserve(2 * b.size + 16, obs_dim, arows, drows);
      // act on the filtered observation, the policy on this copy's column alone
      b.raw.col(b.size) = r.obs;
      filter.Apply(r.obs, b.obs.col(b.size));
      policy.Forward(b.obs.col(b.size), &r.ws);
      if (deterministic) {
        policy.Mode(r.ws.dist, r.action);
      } else {
        policy.Sample(r.ws.dist, rng, r.action);
      }
      b.actions.col(b.size) = r.action.col(0);
      b.dist.col(b.size) = r.ws.dist.col(0);
      b.t[b.size] = t;
      const Clock::time_point t0 = Clock::now();
      const envs::StepResult step = env.Step(r.action.col(0), r.obs);
      r.env_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
      b.rewards[b.size] = step.reward;
      ++b.size;
      if (!step.terminated && !step.truncated) {
        t = env.elapsed_steps();
        continue;
      }
      r.paths.push_back({episode_start, b.size - episode_start, step.terminated});
      episode_start = b.size;
      // start another episode only while this copy's steps are below its budget
      if (b.size >= budget) break;
      env.Reset(r.obs);
      t = 0;
    }
    // its observations' statistics, for the filter after the rollout
    r.stats = nn::ObsFilter(obs_dim, filter.clip());
    if (filter_update) r.stats.Update(b.raw.leftCols(b.size));
    // its episodes as its batch
    out->raw_obs = b.raw.leftCols(b.size);
    out->obs = b.obs.leftCols(b.size);
    out->actions = b.actions.leftCols(b.size);
    out->dist = b.dist.leftCols(b.size);
    out->rewards = b.rewards.head(b.size);
    out->time_steps = b.t.head(b.size);
    out->path_start.clear();
    out->path_length.clear();
    out->path_terminated.clear();
    out->episode_returns.resize(Index(r.paths.size()));
    for (size_t p = 0; p < r.paths.size(); ++p) {
      const Path& path = r.paths[p];
      out->path_start.push_back(path.start);
      out->path_length.push_back(path.length);
      out->path_terminated.push_back(path.terminated ? 1 : 0);
      out->episode_returns[Index(p)] = out->rewards.segment(path.start, path.length).sum();
    }
    out->env_steps = b.size;
  }
};

RolloutCollector::RolloutCollector(const envs::VectorEnv::Factory& factory, CopySum* copies, uint64_t seed)
    : impl_(std::make_unique<Impl>()) {
  THOR_CHECK(copies != nullptr);
  impl_->split = copies;
  impl_->seed = seed;
  impl_->Make(factory);
}

RolloutCollector::RolloutCollector(const envs::VectorEnv::Factory& factory, int num_envs, int num_threads,
                                   uint64_t seed)
    : impl_(std::make_unique<Impl>()) {
  impl_->own_split = std::make_unique<CopySum>(&SerialComm(), num_envs, num_threads);
  impl_->split = impl_->own_split.get();
  impl_->seed = seed;
  impl_->Make(factory);
}

RolloutCollector::~RolloutCollector() = default;

int RolloutCollector::obs_dim() const { return impl_->obs_dim; }
int RolloutCollector::horizon() const { return impl_->runs.front().env->horizon(); }
Index RolloutCollector::last_forward_columns() const { return impl_->forward_columns; }
double RolloutCollector::last_env_seconds() const { return impl_->env_seconds; }

void RolloutCollector::Collect(const nn::Policy& policy, nn::ObsFilter* filter, bool filter_update,
                               Index min_steps, uint64_t iteration, bool deterministic, Rollout* rollout) {
  Impl& m = *impl_;
  CopySum& split = *m.split;
  const int count = split.count();
  THOR_CHECK_EQ(policy.obs_dim(), m.obs_dim);
  THOR_CHECK_EQ(filter->dim(), m.obs_dim);
  // every copy of this rank to the end of its episodes, on the threads
  rollout->copies.resize(size_t(count));
  const nn::ObsFilter& frozen = *filter;
  split.ForEach([&](int c) {
    m.Run(c, policy, frozen, filter_update, min_steps, iteration, deterministic, &rollout->copies[size_t(c)]);
  });

  // the batch's totals over all copies, in copy order: steps, episodes, the returns' sum and extremes
  Mat partials(5, count);
  m.env_seconds = 0;
  m.forward_columns = 0;
  for (int c = 0; c < count; ++c) {
    const Batch& b = rollout->copies[size_t(c)];
    const Vec& returns = b.episode_returns;
    partials.col(c) << double(b.num_steps()), double(b.num_paths()), returns.sum(), returns.minCoeff(),
        returns.maxCoeff();
    m.env_seconds += m.runs[size_t(c)].env_seconds;
    m.forward_columns += b.num_steps();
  }
  // the copies' stepping ran on the threads side by side: its share of the rollout's wall time is the
  // threads' mean (exact when they are balanced; the imbalance stays in the rest of the rollout)
  m.env_seconds /= split.num_threads();
  Vec totals(5);
  split.Fold(
      partials,
      [](Eigen::Ref<Vec> so_far, const Eigen::Ref<const Vec>& next) {
        so_far.head(3) += next.head(3);
        so_far[3] = std::min(so_far[3], next[3]);
        so_far[4] = std::max(so_far[4], next[4]);
      },
      totals);
  rollout->num_copies = split.num_copies();
  rollout->first_copy = split.first();
  rollout->num_steps = Index(totals[0]);
  rollout->num_paths = int(totals[1]);
  rollout->return_mean = totals[2] / totals[1];
  rollout->return_min = totals[3];
  rollout->return_max = totals[4];
  // the returns' population std: squared deviations from the batch's mean, summed per copy
  Vec squares(count);
  for (int c = 0; c < count; ++c)
    squares[c] = (rollout->copies[size_t(c)].episode_returns.array() - rollout->return_mean).square().sum();
  rollout->return_std = std::sqrt(split.Sum(squares) / totals[1]);

  // the filter learns the rollout's observations: each copy's statistics, merged in copy order
  if (filter_update) {
    Mat stats(2 * m.obs_dim + 1, count);
    for (int c = 0; c < count; ++c) Pack(m.runs[size_t(c)].stats, stats.col(c));
    Vec merged(stats.rows());
    const double clip = filter->clip();
    split.Fold(
        stats,
        [clip](Eigen::Ref<Vec> so_far, const Eigen::Ref<const Vec>& next) {
          nn::ObsFilter f = Unpack(so_far, clip);
          f.Merge(Unpack(next, clip));
          Pack(f, so_far);
        },
        merged);
    filter->Merge(Unpack(merged, clip));
  }
}

void RolloutCollector::Collect(const nn::Policy& policy, nn::ObsFilter* filter, bool filter_update,
                               Index min_steps, uint64_t iteration, bool deterministic, Batch* batch) {
  THOR_CHECK_EQ(impl_->split->comm().size(), 1);
  Rollout rollout;
  Collect(policy, filter, filter_update, min_steps, iteration, deterministic, &rollout);
  // the episodes of every copy, in copy order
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
  batch->episode_returns.resize(rollout.num_paths);
  Index at = 0;
  int path = 0;
  for (const Batch& from : rollout.copies) {
    const Index L = from.num_steps();
    batch->raw_obs.middleCols(at, L) = from.raw_obs;
    batch->obs.middleCols(at, L) = from.obs;
    batch->actions.middleCols(at, L) = from.actions;
    batch->dist.middleCols(at, L) = from.dist;
    batch->rewards.segment(at, L) = from.rewards;
    batch->time_steps.segment(at, L) = from.time_steps;
    for (int p = 0; p < from.num_paths(); ++p) {
      batch->path_start.push_back(at + from.path_start[size_t(p)]);
      batch->path_length.push_back(from.path_length[size_t(p)]);
      batch->path_terminated.push_back(from.path_terminated[size_t(p)]);
      batch->episode_returns[path++] = from.episode_returns[p];
    }
    at += L;
  }
  THOR_CHECK_EQ(at, T);
  batch->env_steps = T;
}

}  // namespace thor::algos
