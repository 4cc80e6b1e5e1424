// Helpers shared by the MuJoCo task tests.
#ifndef THOR_TESTS_ENVS_MUJOCO_MUJOCO_TEST_UTIL_H_
#define THOR_TESTS_ENVS_MUJOCO_MUJOCO_TEST_UTIL_H_

#include <memory>
#include <string>
#include <vector>

#include "thor/core/rng.h"
#include "thor/envs/mujoco/builtin.h"
#include "thor/envs/mujoco/mujoco_env.h"
#include "thor/envs/registry.h"

namespace thor::envs::testing {

// A registry holding only the MuJoCo tasks, filled by RegisterMujocoEnvs.
inline const Registry& MujocoRegistry() {
  static const Registry* registry = [] {
    auto* r = new Registry();
    RegisterMujocoEnvs(r);
    return r;
  }();
  return *registry;
}

inline std::vector<std::string> MujocoIds() {
  return {"InvertedPendulum-v4", "InvertedPendulum-v5", "InvertedDoublePendulum-v4", "InvertedDoublePendulum-v5",
          "Swimmer-v4",          "Swimmer-v5",          "Hopper-v4",                 "Hopper-v5",
          "SR-InvertedPendulum", "SR-InvertedDoublePendulum"};
}

// Uniform action inside the action space.
inline Vec RandomAction(const Env& env, Rng& rng) {
  Vec action(env.act_dim());
  for (int i = 0; i < env.act_dim(); ++i)
    action[i] = rng.Uniform(env.action_space().low[i], env.action_space().high[i]);
  return action;
}

inline Vec Concat(const Vec& a, const Vec& b) {
  Vec out(a.size() + b.size());
  out << a, b;
  return out;
}

// The value of info key `key`; fails the test if it is missing.
inline double InfoValue(const Info& info, const std::string& key) {
  for (const auto& [name, value] : info)
    if (name == key) return value;
  ADD_FAILURE() << "info has no key " << key;
  return 0.0;
}

inline std::vector<std::string> InfoKeys(const Info& info) {
  std::vector<std::string> keys;
  for (const auto& entry : info) keys.push_back(entry.first);
  return keys;
}

// Owns an mjData: copies of env data for checks done outside the env.
struct DataCopy {
  const mjModel* model;
  mjData* data;
  DataCopy(const mjModel* m, const mjData* source) : model(m), data(mj_makeData(m)) {
    mj_copyData(data, m, source);
  }
  ~DataCopy() { mj_deleteData(data); }
  DataCopy(const DataCopy&) = delete;
  DataCopy& operator=(const DataCopy&) = delete;
};

}  // namespace thor::envs::testing

#endif  // THOR_TESTS_ENVS_MUJOCO_MUJOCO_TEST_UTIL_H_
