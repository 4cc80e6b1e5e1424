// `thor env list | info ID | replay | memory ID`: the registered tasks, their description, a replay of
// the dynamics from a given full state (envs/replay.h), and the memory one copy of a task holds
// (envs/copy_memory.h).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "thor/core/error.h"
#include "thor/core/format.h"
#include "thor/core/memory.h"
#include "thor/core/number_text.h"
#include "thor/envs/copy_memory.h"
#include "thor/envs/registry.h"
#include "thor/envs/replay.h"

namespace thor::cli {
namespace {

void ListCommand() {
  const envs::Registry& registry = envs::BuiltinRegistry();
  std::printf("%-28s %8s\n", "id", "horizon");
  for (const std::string& id : registry.Ids())
    std::printf("%-28s %8d\n", id.c_str(), registry.Spec(id).max_episode_steps);
}

void InfoCommand(const std::string& id) {
  std::unique_ptr<envs::Env> env = envs::MakeEnv(id);
  const envs::EnvSpec& spec = env->spec();
  std::printf("id:                %s\n", spec.id.c_str());
  std::printf("observation space: %s\n", env->observation_space().ToString().c_str());
  std::printf("action space:      %s\n", env->action_space().ToString().c_str());
  std::printf("state (%d):         %s\n", env->state_dim(), Join(env->state_names()).c_str());
  std::printf("horizon:           %d (time limit H; EnvOptions::horizon or replay --horizon override it)\n",
              spec.max_episode_steps);
  std::printf("reward:            %s\n", spec.reward_summary.c_str());
  std::printf("reward range:      [%s, %s] %s\n", FormatDouble(spec.reward_min).c_str(),
              FormatDouble(spec.reward_max).c_str(),
              spec.reward_at_horizon_only ? "on the step that reaches H, 0 before it" : "per step");
  std::printf("reward threshold:  %s\n",
              std::isnan(spec.reward_threshold) ? "none" : FormatDouble(spec.reward_threshold).c_str());
  std::printf("reference:         %s\n", spec.reference.c_str());
  if (!spec.dense_twin.empty()) {
    std::printf("dense twin:        %s (the expert trains on it with this task's horizon, %d)\n",
                spec.dense_twin.c_str(), spec.max_episode_steps);
  }
}

struct ReplayOptions {
  std::string env_id;
  std::string state;
  std::string actions;
  std::string actions_file;
  int horizon = 0;
  bool raw = false;
};

// Actions from `--actions A1;A2;...` or from a file with one action per line (thor/core/number_text.h).
std::vector<Vec> ReadActions(const ReplayOptions& options) {
  if (options.actions_file.empty()) return ParseNumberListSequence(options.actions, "action");
  std::ifstream in(options.actions_file, std::ios::binary);
  if (!in) throw Error(Str("--actions-file: cannot read '", options.actions_file, "'"));
  std::ostringstream text;
  text << in.rdbuf();
  return ParseNumberListLines(text.str(), "action");
}

void ReplayCommand(const ReplayOptions& options) {
  std::unique_ptr<envs::Env> env = envs::MakeEnv(options.env_id, envs::EnvOptions{options.horizon});
  const Vec state = ParseNumberList(options.state, "--state");
  const std::vector<Vec> actions = ReadActions(options);
  const std::string csv = envs::ReplayCsv(*env, state, actions, options.raw);
  std::fwrite(csv.data(), 1, csv.size(), stdout);
}

struct MemoryOptions {
  std::string env_id;
  int copies = 1600;  // the oracle check's 200 states x 8 rollouts
  int steps = 100;
};

void MemoryCommand(const MemoryOptions& options) {
  const std::string id = options.env_id;
  const envs::CopyMemory m =
      envs::MeasureCopyMemory([id] { return envs::MakeEnv(id); }, options.copies, options.steps);
  std::printf("%s: %d copies, %d steps each: %s resident per copy once made and reset, %s once stepped (%s in all)\n",
              m.env.c_str(), m.copies, options.steps, FormatBytes(m.MadePerCopy()).c_str(),
              FormatBytes(m.PerCopy()).c_str(), FormatBytes(m.stepped_bytes).c_str());
}

}  // namespace

void AddEnvCommands(CLI::App& app) {
  CLI::App* env = app.add_subcommand("env", "List, describe and replay the environments, and measure their memory");
  env->require_subcommand(1);

  env->add_subcommand("list", "List the registered tasks with their horizon")->callback(ListCommand);

  CLI::App* info = env->add_subcommand("info", "Spaces, horizon, reward and reference of a task");
  auto id = std::make_shared<std::string>();
  info->add_option("id", *id, "Task id, e.g. CartPole-v1")->required();
  info->callback([id] { InfoCommand(*id); });

  CLI::App* replay = env->add_subcommand(
      "replay", "Apply actions from a given full state and print the trajectory as CSV");
  auto options = std::make_shared<ReplayOptions>();
  replay->add_option("--env", options->env_id, "Task id")->required();
  replay->add_option("--state", options->state, "Full start state X0,X1,... (see `thor env info`)")
      ->required();
  CLI::Option* inline_actions =
      replay->add_option("--actions", options->actions, "Actions A1;A2;... (vector components by ','; Box actions may be any finite values)");
  CLI::Option* file_actions =
      replay->add_option("--actions-file", options->actions_file, "File with one action per line");
  inline_actions->excludes(file_actions);
  replay->add_option("--horizon", options->horizon, "Time limit H (default: the task's)")
      ->check(kCount);
  replay->add_flag("--raw", options->raw,
                   "Bare dynamics: step through every action, ignoring termination and the time limit");
  replay->callback([options, inline_actions, file_actions] {
    if (inline_actions->count() == 0 && file_actions->count() == 0)
      throw Error("env replay: give --actions or --actions-file");
    ReplayCommand(*options);
  });

  CLI::App* memory = env->add_subcommand(
      "memory", "Resident memory per copy of a task: many copies made, reset and stepped in this process");
  auto memory_options = std::make_shared<MemoryOptions>();
  memory->add_option("id", memory_options->env_id, "Task id, e.g. Hopper-v5")->required();
  memory->add_option("--copies", memory_options->copies, "Copies held at once")->capture_default_str()->check(kCount);
  memory->add_option("--steps", memory_options->steps, "Random-action steps of each copy")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  memory->callback([memory_options] { MemoryCommand(*memory_options); });
}

}  // namespace thor::cli
