#include "thor/envs/registry.h"

#include "thor/core/check.h"
#include "thor/core/error.h"

namespace thor::envs {

void Registry::Add(EnvSpec spec, EnvFactory factory) {
  THOR_CHECK_MSG(!Contains(spec.id), "duplicate env id " << spec.id);
  entries_.push_back({std::move(spec), std::move(factory)});
}

bool Registry::Contains(const std::string& id) const {
  for (const Entry& entry : entries_)
    if (entry.spec.id == id) return true;
  return false;
}

const EnvSpec& Registry::Spec(const std::string& id) const {
  for (const Entry& entry : entries_)
    if (entry.spec.id == id) return entry.spec;
  std::string known;
  for (const Entry& entry : entries_) known += (known.empty() ? "" : ", ") + entry.spec.id;
  throw Error(Str("unknown env id '", id, "' (known: ", known, ")"));
}

std::unique_ptr<Env> Registry::Make(const std::string& id, const EnvOptions& options) const {
  Spec(id);  // throws for an unknown id
  for (const Entry& entry : entries_) {
    if (entry.spec.id != id) continue;
    std::unique_ptr<Env> env = entry.factory();
    if (options.horizon != 0) env->set_horizon(options.horizon);
    return env;
  }
  return nullptr;
}

std::vector<std::string> Registry::Ids() const {
  std::vector<std::string> ids;
  for (const Entry& entry : entries_) ids.push_back(entry.spec.id);
  return ids;
}

std::unique_ptr<Env> MakeEnv(const std::string& id, const EnvOptions& options) {
  return BuiltinRegistry().Make(id, options);
}

const EnvSpec& FindSpec(const std::string& id) { return BuiltinRegistry().Spec(id); }

}  // namespace thor::envs
