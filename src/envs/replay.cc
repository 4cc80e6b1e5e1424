#include "thor/envs/replay.h"

#include "thor/core/error.h"
#include "thor/core/format.h"

namespace thor::envs {
namespace {

}  // namespace

std::string ReplayCsv(Env& env, const Eigen::Ref<const Vec>& state, const std::vector<Vec>& actions, bool raw) {
  if (state.size() != env.state_dim()) {
    throw Error(Str("the state has ", state.size(), " values; ", env.id(), " needs ", env.state_dim(), " (",
                    Join(env.state_names()), ")"));
  }
  // every action has the space's length; a discrete action must be one of its values, while a Box action
  // may be any finite vector (finiteness is checked when parsing), as Gymnasium's MuJoCo tasks accept it:
  // the physics clamps the control to the actuator range
  const Space& action_space = env.action_space();
  for (size_t i = 0; i < actions.size(); ++i) {
    std::string given;
    for (Index j = 0; j < actions[i].size(); ++j) {
      if (j > 0) given += ',';
      given += FormatDouble(actions[i][j]);
    }
    if (actions[i].size() != action_space.dim()) {
      throw Error(Str("action ", i + 1, " (", given, ") has ", actions[i].size(), " components; the action space ",
                      action_space.ToString(), " of ", env.id(), " needs ", action_space.dim()));
    }
    if (action_space.is_discrete() && !action_space.Contains(actions[i])) {
      throw Error(Str("action ", i + 1, " (", given, ") is not in the action space ", action_space.ToString(),
                      " of ", env.id()));
    }
  }

  // start: a reset (clears episode bookkeeping and the step count), then the given state
  Vec obs(env.obs_dim());
  env.Reset(/*seed=*/0, obs);
  env.SetState(state);
  env.Observe(obs);

  const int act_dim = env.act_dim();
  std::string out = "step";
  for (int i = 0; i < act_dim; ++i) out += ",a" + std::to_string(i);
  for (int i = 0; i < env.state_dim(); ++i) out += ",s" + std::to_string(i);
  for (int i = 0; i < env.obs_dim(); ++i) out += ",o" + std::to_string(i);
  out += ",reward,terminated,truncated\n";
  auto cell = [&](const std::string& text) {
    out += ',';
    out += text;
  };
  auto row = [&](size_t step, const Vec* action, const StepResult& r) {
    out += std::to_string(step);
    for (int i = 0; i < act_dim; ++i) cell(action ? FormatDouble((*action)[i]) : std::string());
    const Vec s = env.GetState();
    for (Index i = 0; i < s.size(); ++i) cell(FormatDouble(s[i]));
    for (Index i = 0; i < obs.size(); ++i) cell(FormatDouble(obs[i]));
    cell(FormatDouble(r.reward));
    out += r.terminated ? ",1" : ",0";
    out += r.truncated ? ",1\n" : ",0\n";
  };
  // the steps: stop where the episode ends, unless the bare dynamics are asked for
  row(0, nullptr, StepResult{});
  for (size_t t = 0; t < actions.size(); ++t) {
    const StepResult r = raw ? env.StepRaw(actions[t], obs) : env.Step(actions[t], obs);
    row(t + 1, &actions[t], r);
    if (!raw && (r.terminated || r.truncated)) break;
  }
  return out;
}

}  // namespace thor::envs
