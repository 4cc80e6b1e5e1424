#include "thor/exp/sweep.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <map>

#include "thor/core/data_files.h"
#include "thor/core/file_io.h"
#include "thor/core/progress.h"
#include "thor/core/run_dir.h"

namespace thor::exp {
namespace {

// Writes the run's config into its directory and starts `thor train --config` on it, with stdout and
// stderr sent to <dir>/log.txt; the child dies with us.
pid_t Launch(const std::string& binary, const RunSpec& run) {
  MakeDirs(run.dir);
  const std::string config_file = run.dir + "/run_config.json";
  WriteFileAtomic(config_file, run.config.ToJson().dump(2) + "\n");
  const std::vector<std::string> args = {"train", "--config", config_file, "--out", run.dir, "--quiet"};
  const std::string log = run.dir + "/log.txt";
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw Error("fork failed while starting a sweep run");
  if (pid == 0) {
    // an orphaned run would keep writing into a directory the next sweep clears
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);  // a resumed run's log goes on
    if (fd >= 0) {
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
      ::close(fd);
    }
    const int null_fd = ::open("/dev/null", O_RDONLY);
    if (null_fd >= 0) ::dup2(null_fd, STDIN_FILENO);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(binary.c_str()));
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(binary.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

std::string SelfExecutable() {
  const std::string path = ExecutablePath();
  if (path.empty()) throw Error("cannot locate the thor executable (/proc/self/exe)");
  return path;
}

}  // namespace

std::vector<RunSpec> PlanSweep(const ExperimentConfig& config, const std::string& sweep_dir,
                               const std::string& oracle_path, int seeds) {
  if (!config.k_values.empty() && oracle_path.empty())
    throw Error("the sweep has THOR runs (k_values) but no oracle file");
  const int horizon = config.EffectiveHorizon();
  std::vector<RunSpec> runs;
  auto add = [&](const std::string& label, const std::string& legend, algos::Algo algo, int k,
                 const std::string& oracle) {
    for (int seed = config.first_seed; seed < config.first_seed + seeds; ++seed) {
      RunSpec run;
      run.label = label;
      run.legend = legend;
      run.seed = seed;
      run.config = config.RunConfig(algo, k, seed, oracle);
      run.dir = sweep_dir + "/runs/" + algos::RunName(run.config);
      runs.push_back(std::move(run));
    }
  };
  for (int k : config.k_values) {
    std::string legend = k >= horizon ? Str("THOR k=H=", horizon, " (shaping only)") : Str("THOR k=", k);
    if (k == 1) legend = "AggreVaTeD (THOR k=1)";
    add(Str("thor_k", k), legend, algos::Algo::kThor, k, oracle_path);
  }
  for (const std::string& baseline : config.baselines)
    if (baseline == "trpo") add("trpo", "TRPO-GAE", algos::Algo::kTrpo, 0, "");
  return runs;
}

void WritePlan(const ExperimentConfig& config, const std::vector<RunSpec>& runs,
               const std::string& sweep_dir) {
  Json plan = {{"config", config.ToJson()}, {"runs", Json::array()}};
  for (const RunSpec& run : runs)
    plan["runs"].push_back(
        {{"label", run.label}, {"legend", run.legend}, {"seed", run.seed}, {"dir", run.dir}, {"config", run.config.ToJson()}});
  MakeDirs(sweep_dir);
  WriteFileAtomic(sweep_dir + "/sweep.json", plan.dump(2) + "\n");
}

std::vector<RunSpec> ReadPlan(const std::string& sweep_dir, Json* config) {
  const std::string path = sweep_dir + "/sweep.json";
  if (!FileExists(path)) throw Error(Str("'", sweep_dir, "' is not a sweep directory (no sweep.json)"));
  const Json plan = ReadJsonFile(path);
  std::vector<RunSpec> runs;
  try {
    for (const Json& r : plan.at("runs")) {
      RunSpec run;
      run.label = r.at("label").get<std::string>();
      run.legend = r.at("legend").get<std::string>();
      run.seed = r.at("seed").get<int>();
      run.dir = r.at("dir").get<std::string>();
      // plans written before run configs hold the command line instead
      if (r.contains("config")) run.config = algos::PolicySearchConfig::FromJson(r["config"], path + ": run config");
      runs.push_back(std::move(run));
    }
    if (config) *config = plan.at("config");
  } catch (const nlohmann::json::exception& e) {
    throw Error(Str(path, ": malformed sweep plan: ", e.what()));
  }
  return runs;
}

SweepOutcome RunSweep(const std::vector<RunSpec>& runs, const SweepOptions& options) {
  if (options.jobs < 1) throw Error(Str("--jobs must be >= 1, got ", options.jobs));
  const std::string binary = options.thor_binary.empty() ? SelfExecutable() : options.thor_binary;
  SweepOutcome outcome;
  std::vector<const RunSpec*> todo;
  for (const RunSpec& run : runs) {
    if (RunDir::IsFinished(run.dir)) {
      ++outcome.skipped;
      continue;
    }
    // an interrupted run with a saved state resumes from it (thor train does); anything else an
    // interrupted run left behind is not a result: start it again from scratch
    if (!FileExists(run.dir + "/state.json")) {
      std::error_code ec;
      std::filesystem::remove_all(run.dir, ec);
    }
    todo.push_back(&run);
  }

  ProgressLine progress(static_cast<long>(todo.size()), options.show_progress && ::isatty(STDERR_FILENO) == 1);
  std::map<pid_t, const RunSpec*> running;
  size_t next = 0;
  long done = 0;
  auto draw = [&] {
    progress.Update(done, Str("runs: ", outcome.skipped, " kept, ", done, " done, ", running.size(),
                              " running, ", todo.size() - next, " waiting"));
  };
  while (next < todo.size() || !running.empty()) {
    while (next < todo.size() && static_cast<int>(running.size()) < options.jobs) {
      running[Launch(binary, *todo[next])] = todo[next];
      ++next;
    }
    draw();
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;
    }
    auto it = running.find(pid);
    if (it == running.end()) continue;
    const RunSpec* run = it->second;
    running.erase(it);
    ++done;
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && RunDir::IsFinished(run->dir)) {
      ++outcome.completed;
    } else {
      ++outcome.failed;
      outcome.failed_dirs.push_back(run->dir);
    }
  }
  progress.Finish();
  return outcome;
}

void ExecuteSweep(const ExperimentConfig& config, const std::string& sweep_dir, const std::string& oracle_path,
                  int seeds, const SweepOptions& options, const MessageSink& say) {
  const std::vector<RunSpec> runs = PlanSweep(config, sweep_dir, oracle_path, seeds);
  WritePlan(config, runs, sweep_dir);
  Say(say, Str(config.figure, ": ", runs.size(), " runs (", seeds, " seeds) in ", sweep_dir, ", ", options.jobs,
               " at a time"));
  const SweepOutcome outcome = RunSweep(runs, options);
  Say(say, Str(config.figure, ": ", outcome.skipped, " runs kept, ", outcome.completed, " finished now, ",
               outcome.failed, " failed"));
  for (const std::string& failed : outcome.failed_dirs)
    Say(say, Str("  failed: ", failed, " (see ", failed, "/log.txt)"));
  if (outcome.failed > 0) throw Error(Str(outcome.failed, " runs failed; run the command again to retry them"));
}

}  // namespace thor::exp
