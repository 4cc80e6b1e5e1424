#include "thor/envs/vector_env.h"

#include <algorithm>

#include "thor/core/check.h"
#include "thor/core/rng.h"
#include "thor/core/thread_pool.h"

namespace thor::envs {

// Copies are split into contiguous blocks, one per thread of the pool. Each copy owns its state and
// RNG stream, so the split changes nothing in the results.
struct VectorEnv::Impl {
  enum class Job { kNone, kReset, kStep };

  std::vector<std::unique_ptr<Env>> envs;
  Mat observations, final_observations;
  Vec rewards;
  std::vector<uint8_t> terminated, truncated;
  std::vector<int> time_steps;
  std::vector<uint8_t> ended;  // the copy's last step ended it and no reset followed
  std::vector<Info> final_infos;
  AutoresetMode mode = AutoresetMode::kSameStep;
  bool keep_final_infos = false;
  bool was_reset = false;
  int first_copy = 0;

  // the job of the current round, read by the workers
  Job job = Job::kNone;
  uint64_t reset_seed = 0;
  const std::vector<std::optional<uint64_t>>* reset_seeds = nullptr;  // per copy, for ResetCopies
  const std::vector<uint8_t>* reset_mask = nullptr;
  const Eigen::Ref<const Mat>* actions = nullptr;

  std::unique_ptr<ThreadPool> pool;
  std::vector<int> block_begin;  // block b covers copies [block_begin[b], block_begin[b + 1])

  void RunBlock(int block) {
    for (int i = block_begin[block]; i < block_begin[block + 1]; ++i) {
      if (job == Job::kReset) {
        ResetCopy(i);
      } else {
        StepCopy(i);
      }
    }
  }

  void ResetCopy(int i) {
    if (reset_seeds != nullptr) {
      if (!reset_mask->empty() && (*reset_mask)[i] == 0) return;
      const std::optional<uint64_t>& seed = (*reset_seeds)[i];
      if (seed.has_value()) {
        envs[i]->Reset(*seed, observations.col(i));
      } else {
        envs[i]->Reset(observations.col(i));
      }
    } else {
      envs[i]->Reset(DeriveSeed(reset_seed, static_cast<uint64_t>(first_copy + i)), observations.col(i));
    }
    final_observations.col(i) = observations.col(i);
    rewards[i] = 0.0;
    terminated[i] = 0;
    truncated[i] = 0;
    time_steps[i] = 0;
    ended[i] = 0;
  }

  void StepCopy(int i) {
    Env& env = *envs[i];
    if (mode == AutoresetMode::kNextStep && ended[i] != 0) {
      // next-step autoreset: this step resets the copy that ended at the last one; its action is unused
      env.Reset(observations.col(i));
      rewards[i] = 0.0;
      terminated[i] = 0;
      truncated[i] = 0;
      time_steps[i] = 0;
      ended[i] = 0;
      return;
    }
    if (mode != AutoresetMode::kSameStep) {
      const StepResult result = env.Step(actions->col(i), observations.col(i));
      rewards[i] = result.reward;
      terminated[i] = result.terminated;
      truncated[i] = result.truncated;
      ended[i] = result.terminated || result.truncated;
      time_steps[i] = env.elapsed_steps();
      return;
    }
    const StepResult result = env.Step(actions->col(i), final_observations.col(i));
    rewards[i] = result.reward;
    terminated[i] = result.terminated;
    truncated[i] = result.truncated;
    if (result.terminated || result.truncated) {
      // same-step autoreset: keep the last step's info, continue the copy's own reset stream
      if (keep_final_infos) final_infos[i] = env.info();
      env.Reset(observations.col(i));
      time_steps[i] = 0;
    } else {
      observations.col(i) = final_observations.col(i);
      time_steps[i] = env.elapsed_steps();
    }
  }

  // runs the posted job over every block and waits for all of them; the pool rethrows a failure in
  // the caller's thread after the round
  void RunRound() {
    pool->Run(static_cast<int>(block_begin.size()) - 1, [this](int block) { RunBlock(block); });
  }
};

VectorEnv::VectorEnv(const Factory& factory, int num_envs, int num_threads, int first_copy)
    : impl_(std::make_unique<Impl>()) {
  THOR_CHECK_GT(num_envs, 0);
  THOR_CHECK_GE(first_copy, 0);
  Impl& m = *impl_;
  m.first_copy = first_copy;
  for (int i = 0; i < num_envs; ++i) {
    m.envs.push_back(factory());
    THOR_CHECK(m.envs.back() != nullptr);
    THOR_CHECK_EQ(m.envs.back()->obs_dim(), m.envs.front()->obs_dim());
    THOR_CHECK_EQ(m.envs.back()->act_dim(), m.envs.front()->act_dim());
  }
  const int obs_dim = m.envs.front()->obs_dim();
  m.observations = Mat::Zero(obs_dim, num_envs);
  m.final_observations = Mat::Zero(obs_dim, num_envs);
  m.rewards = Vec::Zero(num_envs);
  m.terminated.assign(num_envs, 0);
  m.truncated.assign(num_envs, 0);
  m.time_steps.assign(num_envs, 0);
  m.ended.assign(num_envs, 0);
  m.final_infos.resize(num_envs);

  // contiguous blocks of nearly equal size
  const int num_blocks = std::clamp(num_threads, 1, num_envs);
  for (int b = 0; b <= num_blocks; ++b)
    m.block_begin.push_back(static_cast<int>(static_cast<int64_t>(num_envs) * b / num_blocks));
  m.pool = std::make_unique<ThreadPool>(num_blocks);
}

VectorEnv::~VectorEnv() = default;

void VectorEnv::Reset(uint64_t seed) {
  Impl& m = *impl_;
  m.job = Impl::Job::kReset;
  m.reset_seed = seed;
  m.reset_seeds = nullptr;
  m.RunRound();
  m.was_reset = true;
}

void VectorEnv::ResetCopies(const std::vector<std::optional<uint64_t>>& seeds, const std::vector<uint8_t>& mask) {
  Impl& m = *impl_;
  THOR_CHECK_EQ(seeds.size(), m.envs.size());
  THOR_CHECK(mask.empty() || mask.size() == m.envs.size());
  THOR_CHECK_MSG(m.was_reset || mask.empty() || std::all_of(mask.begin(), mask.end(), [](uint8_t x) { return x != 0; }),
                 "VectorEnv: the first reset resets every copy");
  m.job = Impl::Job::kReset;
  m.reset_seeds = &seeds;
  m.reset_mask = &mask;
  struct Clear {
    Impl& m;
    ~Clear() {
      m.reset_seeds = nullptr;
      m.reset_mask = nullptr;
    }
  } clear{m};
  m.RunRound();
  m.was_reset = true;
}

void VectorEnv::Step(const Eigen::Ref<const Mat>& actions) {
  Impl& m = *impl_;
  THOR_CHECK_MSG(m.was_reset, "VectorEnv::Step before Reset");
  THOR_CHECK_EQ(actions.rows(), act_dim());
  THOR_CHECK_EQ(actions.cols(), num_envs());
  if (m.mode == AutoresetMode::kDisabled)
    for (int i = 0; i < num_envs(); ++i) THOR_CHECK_MSG(m.ended[i] == 0, "VectorEnv: copy " << i << " ended; reset it first");
  m.job = Impl::Job::kStep;
  m.actions = &actions;
  struct Clear {
    Impl& m;
    ~Clear() { m.actions = nullptr; }
  } clear{m};
  m.RunRound();
}

void VectorEnv::set_autoreset_mode(AutoresetMode mode) { impl_->mode = mode; }
void VectorEnv::set_keep_final_infos(bool keep) { impl_->keep_final_infos = keep; }
AutoresetMode VectorEnv::autoreset_mode() const { return impl_->mode; }
const Info& VectorEnv::final_info(int i) const { return impl_->final_infos.at(i); }
const std::vector<uint8_t>& VectorEnv::ended() const { return impl_->ended; }

int VectorEnv::num_envs() const { return static_cast<int>(impl_->envs.size()); }
int VectorEnv::obs_dim() const { return impl_->envs.front()->obs_dim(); }
int VectorEnv::act_dim() const { return impl_->envs.front()->act_dim(); }
Env& VectorEnv::env(int i) { return *impl_->envs.at(i); }
const Env& VectorEnv::env(int i) const { return *impl_->envs.at(i); }
const Mat& VectorEnv::observations() const { return impl_->observations; }
const Mat& VectorEnv::final_observations() const { return impl_->final_observations; }
const Vec& VectorEnv::rewards() const { return impl_->rewards; }
const std::vector<uint8_t>& VectorEnv::terminated() const { return impl_->terminated; }
const std::vector<uint8_t>& VectorEnv::truncated() const { return impl_->truncated; }
const std::vector<int>& VectorEnv::time_steps() const { return impl_->time_steps; }

}  // namespace thor::envs
