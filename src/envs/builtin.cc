// The one list of built-in tasks.
#include "thor/envs/registry.h"

#ifdef THOR_WITH_MUJOCO
#include "thor/envs/mujoco/builtin.h"
#endif

namespace thor::envs {

const Registry& BuiltinRegistry() {
  static const Registry* registry = [] {
    auto* r = new Registry();
#ifdef THOR_WITH_MUJOCO
    RegisterMujocoEnvs(r);
#endif
    return r;
  }();
  return *registry;
}

}  // namespace thor::envs
