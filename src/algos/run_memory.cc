#include "thor/algos/run_memory.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "thor/core/error.h"
#include "thor/core/memory.h"

namespace thor::algos {
namespace {

// Weights and biases of an MLP in -> hidden... -> out, in double (sizes can exceed int's range).
double MlpParams(double in, const std::vector<int>& hidden, double out) {
  double params = 0, from = in;
  for (int h : hidden) {
    params += (from + 1) * double(h);
    from = h;
  }
  return params + (from + 1) * out;
}

double Sum(const std::vector<int>& sizes) {
  double s = 0;
  for (int v : sizes) s += v;
  return s;
}

std::string Sizes(const std::vector<int>& sizes) {
  std::string out;
  for (int v : sizes) out += Str(out.empty() ? "" : ",", v);
  return out;
}

}  // namespace

RunMemory EstimateRunMemory(const PolicySearchConfig& c, int obs_dim, const envs::Space& actions, int ranks) {
  // the policy's output layer and what the rollout records per step (nn::Policy): a categorical
  // policy's logits and its action; a Gaussian's mean, log-std and action
  const int policy_out = actions.is_discrete() ? actions.n : actions.dim();
  const int action_rows = actions.is_discrete() ? 1 : actions.dim();
  const int dist_rows = actions.is_discrete() ? actions.n : 2 * actions.dim();
  constexpr double kDouble = 8;
  const double elem = c.precision == nn::Precision::kFloat32 ? 4 : 8;  // the networks' activations
  ranks = std::max(ranks, 1);
  const double copies_here = std::ceil(double(c.num_envs) / ranks);
  const double steps_here = double(c.timesteps_per_batch) / ranks;
  // a copy's step buffer (RolloutCollector::Collect): observation raw and filtered, action,
  // distribution, reward and step index per step
  const double step_rows = 2.0 * obs_dim + action_rows + dist_rows + 2;
  const double cap = double(c.timesteps_per_batch) / c.num_envs + 2.0 * c.horizon + 16;
  RunMemory m;
  m.rollout = kDouble * copies_here * cap * step_rows;
  // the batch copied out of the buffers, the critic's features (observation and t/H) and the shaped
  // rewards, values, advantages, returns and refitted values; the hidden activations of both
  // networks over every step (their workspaces hold them for the backward pass)
  m.update = steps_here * (kDouble * (step_rows + obs_dim + 1 + 5) +
                           elem * (Sum(c.policy_hidden) + Sum(c.critic_hidden)));
  // parameters, gradient and two more parameter-sized vectors (CG's direction and Fisher product,
  // L-BFGS's step and previous gradient) per network
  const double policy_params = MlpParams(obs_dim, c.policy_hidden, policy_out);
  const double critic_params = MlpParams(obs_dim + 1, c.critic_hidden, 1);
  m.networks = kDouble * 4 * (policy_params + critic_params);
  return m;
}

std::string MemoryShortfall(const PolicySearchConfig& c, const RunMemory& need, double available, int ranks_here) {
  if (!(need.total() > available)) return "";
  std::string part, lower;
  if (need.rollout >= need.update && need.rollout >= need.networks) {
    const bool batch = double(c.timesteps_per_batch) / c.num_envs >= 2.0 * c.horizon;
    part = Str("each env copy's step buffers hold timesteps_per_batch / num_envs + 2 horizon steps (timesteps_per_batch ",
               c.timesteps_per_batch, ", num_envs ", c.num_envs, ", horizon ", c.horizon, "): ",
               FormatBytes(need.rollout));
    lower = batch ? "timesteps_per_batch" : "horizon";
  } else if (need.update >= need.networks) {
    part = Str("the update holds every step of a batch of timesteps_per_batch ", c.timesteps_per_batch, ": ",
               FormatBytes(need.update));
    lower = "timesteps_per_batch";
  } else {
    part = Str("the networks (policy_hidden ", Sizes(c.policy_hidden), ", critic_hidden ", Sizes(c.critic_hidden),
               ") with the update's copies of their parameters: ", FormatBytes(need.networks));
    const double p = Sum(c.policy_hidden), q = Sum(c.critic_hidden);
    lower = p > q ? "policy_hidden" : p < q ? "critic_hidden" : "policy_hidden and critic_hidden";
  }
  return Str("the run needs at least ", FormatBytes(need.total()), " of memory", ranks_here > 1 ? " per rank" : "",
             ", and ", FormatBytes(available), " are available to ",
             ranks_here > 1 ? Str("each of the ", ranks_here, " ranks on this machine") : std::string("this process"),
             ": ", part, "; lower ", lower);
}

}  // namespace thor::algos
