// A user's own task trained with THOR and TRPO-GAE through the public headers only: no edit of the
// project, no registry entry. The task is a sparse-reward corridor: start at cell 0, step left or
// right, reward 1 on reaching cell kLength (which ends the episode), 0 otherwise, time limit H. A
// random walk rarely reaches the end within H, so TRPO-GAE sees almost no reward at first; THOR
// shapes the reward with the user's oracle V^e (here the expert's exact value: go right) and learns
// within a few iterations.
//
//   ./build/examples/custom_task [out_dir] [iterations]     (exit 1 if THOR does not beat TRPO-GAE)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "thor/algos/oracle.h"
#include "thor/algos/policy_search.h"
#include "thor/algos/run_oracle.h"
#include "thor/envs/env.h"

namespace {

constexpr int kLength = 20;   // cells to walk
constexpr int kHorizon = 60;  // time limit H
constexpr double kDiscount = 0.99;

class Corridor final : public thor::envs::Env {
 public:
  Corridor() : Env(Spec(), thor::envs::Space::Box(thor::Vec::Zero(1), thor::Vec::Ones(1)),
                   thor::envs::Space::Discrete(2)) {}
  int state_dim() const override { return 1; }
  thor::Vec GetState() const override { return thor::Vec::Constant(1, cell_); }
  void SetState(const Eigen::Ref<const thor::Vec>& state) override { cell_ = int(state[0]); }
  void Observe(Eigen::Ref<thor::Vec> obs) const override { obs[0] = double(cell_) / kLength; }

 private:
  static thor::envs::EnvSpec Spec() {
    thor::envs::EnvSpec spec;
    spec.id = "Corridor-v0";
    spec.max_episode_steps = kHorizon;
    return spec;
  }
  void DoReset(thor::Rng&) override { cell_ = 0; }
  thor::envs::StepResult DoStep(const Eigen::Ref<const thor::Vec>& action) override {
    cell_ = std::max(0, cell_ + (action[0] == 1 ? 1 : -1));
    thor::envs::StepResult r;
    r.terminated = cell_ == kLength;
    r.reward = r.terminated ? 1.0 : 0.0;
    return r;
  }
  int cell_ = 0;
};

// The expert walks right: from cell x at step t it is paid gamma^(L - x - 1) if it gets there in time.
class WalkRightOracle final : public thor::algos::CostToGoOracle {
 public:
  void Values(const Eigen::Ref<const thor::Mat>& obs, const Eigen::Ref<const thor::IVec>& t,
              Eigen::Ref<thor::Vec> out) const override {
    for (thor::Index j = 0; j < obs.cols(); ++j) {
      const int to_go = kLength - int(std::lround(obs(0, j) * kLength));
      out[j] = to_go <= kHorizon - t[j] ? std::pow(kDiscount, to_go - 1) : 0.0;
    }
  }
  int obs_dim() const override { return 1; }
};

double Train(thor::algos::PolicySearchConfig config, const thor::algos::RunOracle& oracle,
             const std::string& out_dir) {
  thor::algos::RunOptions options;
  options.out_dir = out_dir + "/" + thor::algos::RunName(thor::algos::Resolve(config, kHorizon));
  const thor::algos::RunResult r = thor::algos::RunPolicySearch(
      config, [] { return std::make_unique<Corridor>(); }, oracle, options);
  double auc = 0;
  for (const thor::algos::IterationStats& s : r.curve) auc += s.ep_reward_mean / double(r.curve.size());
  std::printf("%-28s final success rate %.3f, mean over iterations %.3f  (%s)\n",
              (std::string(thor::EnumName(config.algo)) + " k=" + std::to_string(r.config.horizon_k)).c_str(),
              r.curve.back().ep_reward_mean, auc, options.out_dir.c_str());
  return auc;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string out_dir = argc > 1 ? argv[1] : "runs/example";
  thor::algos::PolicySearchConfig config;
  config.env = "Corridor-v0";
  config.iterations = argc > 2 ? std::atoi(argv[2]) : 15;
  config.timesteps_per_batch = 1000;
  config.discount = kDiscount;
  config.policy_hidden = config.critic_hidden = {16, 16};
  try {
    config.algo = thor::algos::Algo::kTrpo;
    const double trpo = Train(config, /*oracle=*/{}, out_dir);
    config.algo = thor::algos::Algo::kThor;
    config.horizon_k = 5;
    // the object with a label for config.json and the task it is exact for, which the run checks
    const WalkRightOracle walk_right;
    const thor::algos::RunOracle oracle = thor::algos::RunOracle::Object(
        &walk_right, "walk-right", thor::algos::OracleTask{"Corridor-v0", kDiscount, kHorizon});
    const double thor = Train(config, oracle, out_dir);
    return thor > trpo ? 0 : 1;
  } catch (const thor::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
