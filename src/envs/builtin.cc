// The one list of built-in tasks.
#include "thor/envs/registry.h"

namespace thor::envs {

const Registry& BuiltinRegistry() {
  static const Registry* registry = [] {
    auto* r = new Registry();
    return r;
  }();
  return *registry;
}

}  // namespace thor::envs
