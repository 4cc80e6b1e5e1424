#include "thor/envs/env.h"

#include <cmath>
#include <sstream>

#include "thor/core/check.h"
#include "thor/core/error.h"

namespace thor::envs {

Space Space::Discrete(int n) {
  THOR_CHECK_GT(n, 0);
  Space space;
  space.kind = SpaceKind::kDiscrete;
  space.n = n;
  return space;
}

Space Space::Box(Vec low, Vec high) {
  THOR_CHECK_EQ(low.size(), high.size());
  Space space;
  space.kind = SpaceKind::kBox;
  space.low = std::move(low);
  space.high = std::move(high);
  return space;
}

bool Space::Contains(const Eigen::Ref<const Vec>& x) const {
  if (x.size() != dim()) return false;
  if (kind == SpaceKind::kDiscrete) return x[0] == std::floor(x[0]) && x[0] >= 0 && x[0] < n;
  for (Index i = 0; i < x.size(); ++i)
    if (!(x[i] >= low[i] && x[i] <= high[i])) return false;
  return true;
}

std::string Space::ToString() const {
  std::ostringstream out;
  out.precision(9);
  if (kind == SpaceKind::kDiscrete) {
    out << "Discrete(" << n << ")";
    return out.str();
  }
  auto list = [&out](const Vec& v) {
    out << "[";
    for (Index i = 0; i < v.size(); ++i) out << (i ? ", " : "") << v[i];
    out << "]";
  };
  out << "Box(" << low.size() << ", low=";
  list(low);
  out << ", high=";
  list(high);
  out << ")";
  return out.str();
}

Env::Env(EnvSpec spec, Space observation_space, Space action_space)
    : spec_(std::move(spec)),
      observation_space_(std::move(observation_space)),
      action_space_(std::move(action_space)),
      horizon_(spec_.max_episode_steps) {
  THOR_CHECK_GT(horizon_, 0);
}

void Env::set_horizon(int horizon) {
  if (horizon <= 0) throw Error(Str(spec_.id, ": horizon must be > 0, got ", horizon));
  horizon_ = horizon;
}

void Env::Reset(uint64_t seed, Eigen::Ref<Vec> obs) {
  rng_.Seed(seed);
  Reset(obs);
}

void Env::Reset(Eigen::Ref<Vec> obs) {
  elapsed_steps_ = 0;
  DoReset(rng_);
  Observe(obs);
}

StepResult Env::Step(const Eigen::Ref<const Vec>& action, Eigen::Ref<Vec> obs) {
  StepResult result = DoStep(action);
  ++elapsed_steps_;
  result.truncated = elapsed_steps_ >= horizon_;
  AfterTimeLimit(&result);
  Observe(obs);
  return result;
}

void Env::Restore(const Eigen::Ref<const Vec>& full_state, int elapsed_steps) {
  if (full_state.size() != full_state_dim())
    throw Error(Str(spec_.id, ": a full state has ", full_state_dim(), " entries, got ", full_state.size()));
  if (elapsed_steps < 0 || elapsed_steps >= horizon_)
    throw Error(Str(spec_.id, ": the step count to restore must be in [0, H = ", horizon_, "), got ", elapsed_steps));
  SetFullState(full_state);
  elapsed_steps_ = elapsed_steps;
}

StepResult Env::StepRaw(const Eigen::Ref<const Vec>& action, Eigen::Ref<Vec> obs) {
  StepResult result = DoStep(action);
  result.truncated = false;
  Observe(obs);
  return result;
}

std::vector<std::string> Env::state_names() const {
  std::vector<std::string> names;
  for (int i = 0; i < state_dim(); ++i) names.push_back(std::string("s").append(std::to_string(i)));
  return names;
}

}  // namespace thor::envs
