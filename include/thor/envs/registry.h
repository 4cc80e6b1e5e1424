// Creation of tasks by id. The registry is filled by an explicit list in src/envs/builtin.cc
// (and src/envs/mujoco/builtin.cc when built with MuJoCo); nothing self-registers.
#ifndef THOR_ENVS_REGISTRY_H_
#define THOR_ENVS_REGISTRY_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "thor/envs/env.h"

namespace thor::envs {

struct EnvOptions {
  int horizon = 0;  // time limit H; 0 keeps the task's default
};

using EnvFactory = std::function<std::unique_ptr<Env>()>;

class Registry {
 public:
  void Add(EnvSpec spec, EnvFactory factory);
  // Throws thor::Error naming the id and listing the known ones if `id` is unknown.
  const EnvSpec& Spec(const std::string& id) const;
  std::unique_ptr<Env> Make(const std::string& id, const EnvOptions& options = {}) const;
  bool Contains(const std::string& id) const;
  std::vector<std::string> Ids() const;

 private:
  struct Entry {
    EnvSpec spec;
    EnvFactory factory;
  };
  std::vector<Entry> entries_;
};

// The registry of every built-in task.
const Registry& BuiltinRegistry();

// Shorthands on the built-in registry.
std::unique_ptr<Env> MakeEnv(const std::string& id, const EnvOptions& options = {});
const EnvSpec& FindSpec(const std::string& id);

}  // namespace thor::envs

#endif  // THOR_ENVS_REGISTRY_H_
