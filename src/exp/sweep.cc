#include "thor/exp/sweep.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

#include "thor/core/check.h"
#include "thor/core/data_files.h"
#include "thor/core/dir_lock.h"
#include "thor/core/file_io.h"
#include "thor/core/progress.h"
#include "thor/core/run_dir.h"
#include "thor/exp/oracle_discounts.h"

namespace thor::exp {
namespace {

// This process's environment plus THOR_SERIAL=1: a run started by a rank of an MPI job is a run of
// its own, not another rank (it would find the launcher's variables).
std::vector<std::string> ChildEnvironment() {
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e)
    if (std::strncmp(*e, "THOR_SERIAL=", 12) != 0) env.emplace_back(*e);
  env.emplace_back("THOR_SERIAL=1");
  return env;
}

// Writes the run's config into its directory and starts `thor train --config` on it, with stdout and
// stderr sent to <dir>/log.txt; the child dies with us.
pid_t Launch(const std::string& binary, const RunSpec& run) {
  MakeDirs(run.dir);
  const std::string config_file = run.dir + "/run_config.json";
  WriteFileAtomic(config_file, algos::RunConfigJson(run.config, run.oracle_file).dump(2) + "\n");
  const std::vector<std::string> args = {"train", "--config", config_file, "--out", run.dir, "--quiet"};
  const std::string log = run.dir + "/log.txt";
  // built before fork: the child only redirects and execs
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(binary.c_str()));
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const std::vector<std::string> env = ChildEnvironment();
  std::vector<char*> envp;
  for (const std::string& e : env) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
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
    ::execve(binary.c_str(), argv.data(), envp.data());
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
      run.config = config.RunConfig(algo, k, seed);
      // a configuration at another discount than train's takes the oracle fitted at its own, beside
      run.oracle_file = oracle.empty() || run.config.discount == config.train.settings().discount
                            ? oracle
                            : DiscountOracleFile(std::filesystem::path(oracle).parent_path().string(), run.config.discount);
      run.dir = sweep_dir + "/runs/" + algos::RunName(run.config);
      runs.push_back(std::move(run));
    }
  };
  for (int k : config.k_values) {
    std::string legend = k >= horizon ? Str("THOR k=H=", horizon, " (shaping only)") : Str("THOR k=", k);
    if (k == 1) legend = "AggreVaTeD (THOR k=1)";
    add(ExperimentConfig::ConfigurationLabel(algos::Algo::kThor, k), legend, algos::Algo::kThor, k, oracle_path);
  }
  for (const std::string& baseline : config.baselines)
    if (baseline == "trpo") add(ExperimentConfig::ConfigurationLabel(algos::Algo::kTrpo, 0), "TRPO-GAE", algos::Algo::kTrpo, 0, "");
  return runs;
}

void WritePlan(const ExperimentConfig& config, const std::vector<RunSpec>& runs,
               const std::string& sweep_dir) {
  Json plan = {{"config", config.ToJson()}, {"runs", Json::array()}};
  for (const RunSpec& run : runs)
    plan["runs"].push_back(
        {{"label", run.label}, {"legend", run.legend}, {"seed", run.seed}, {"dir", run.dir}, {"config", algos::RunConfigJson(run.config, run.oracle_file)}});
  MakeDirs(sweep_dir);
  WriteFileAtomic(sweep_dir + "/sweep.json", plan.dump(2) + "\n");
}

std::string SweepDirOf(const std::string& dir) {
  if (FileExists(dir + "/sweep.json")) return dir;
  if (FileExists(dir + "/sweep/sweep.json")) return dir + "/sweep";
  throw Error(Str("'", dir, "' holds no sweep: it is neither a sweep directory nor a `thor reproduce` output (no sweep.json in it or in its sweep/)"));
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
      // A run lives in its sweep's runs/ (PlanSweep), but the plan names it as the sweep was started,
      // relative to that working directory. That path can name another sweep's run: read from the
      // repository's root, a copy of docs/results/fig1d would read the original's runs. So a run is
      // always this sweep's runs/<its name>.
      run.dir = sweep_dir + "/runs/" + std::filesystem::path(r.at("dir").get<std::string>()).filename().string();
      // plans written before run configs hold the command line instead
      if (r.contains("config")) {
        algos::RunConfigFile file = algos::RunConfigFromJson(r["config"], path + ": run config");
        run.config = file.config;
        run.oracle_file = file.oracle_file;
      }
      runs.push_back(std::move(run));
    }
    if (config) *config = plan.at("config");
  } catch (const nlohmann::json::exception& e) {
    throw Error(Str(path, ": malformed sweep plan: ", e.what()));
  }
  return runs;
}

namespace {

// The messages between a sweep's ranks: {kind, run index, Exit}.
enum Message : int64_t { kAsk = 1, kRun, kNoMore, kDone, kBye, kGo };

// A finished run is kept only if it ran the config the plan gives it now: otherwise a changed
// experiment config would mix old runs into the new sweep. A config recorded by an older binary is
// read with today's defaults for the keys it predates, so a key added since does not count as a change.
void RequirePlannedConfig(const RunSpec& run) {
  const std::string path = run.dir + "/run_config.json";
  if (!FileExists(path)) return;  // runs of sweeps before run_config.json: nothing to compare
  const algos::RunConfigFile file = algos::RunConfigFromJson(ReadJsonFile(path), path);
  const Json recorded = algos::RunConfigJson(file.config, file.oracle_file);
  const Json planned = algos::RunConfigJson(run.config, run.oracle_file);
  if (recorded == planned) return;
  std::string keys;  // both are the same struct's JSON, so they hold the same keys
  for (auto it = planned.begin(); it != planned.end(); ++it)
    if (recorded.at(it.key()) != it.value())
      keys += Str(keys.empty() ? "" : ", ", it.key(), " ", recorded.at(it.key()).dump(), " -> ", it.value().dump());
  throw Error(Str(run.dir, " finished with another config than the sweep plans for it (", keys,
                  "): move the run aside to run it again, or sweep with the config it ran"));
}

// The runs still to do, as indices into `runs`: finished runs are kept (counted as skipped); an
// interrupted run with a saved state resumes from it (thor train does); anything else an
// interrupted run left behind is not a result: it is cleared and started again.
std::vector<size_t> PrepareRuns(const std::vector<RunSpec>& runs, SweepOutcome* outcome) {
  std::vector<size_t> todo;
  for (size_t i = 0; i < runs.size(); ++i) {
    const RunSpec& run = runs[i];
    if (RunDir::IsFinished(run.dir)) {
      RequirePlannedConfig(run);
      ++outcome->skipped;
      continue;
    }
    // a run another process is running is neither cleared nor resumed here (RunQueue looks at it again)
    if (!FileExists(run.dir + "/state.json") && !DirInUse(run.dir)) {
      std::error_code ec;
      std::filesystem::remove_all(run.dir, ec);
    }
    todo.push_back(i);
  }
  return todo;
}

// How a run process ended (its value is what a rank reports of it).
enum class Exit { kFailed = 0, kOk = 1, kInUse = 2 };

void Record(const RunSpec& run, Exit exit, SweepOutcome* outcome) {
  if (exit == Exit::kOk && RunDir::IsFinished(run.dir)) {
    ++outcome->completed;
  } else {
    ++outcome->failed;
    outcome->failed_dirs.push_back(run.dir);
  }
}

constexpr auto kRetryInUse = std::chrono::seconds(5);

// The runs still to start, in plan order. A run another process is running (its directory's lock is
// held: a second sweep on the same directory, a `thor train` on one of its runs) is not started but
// looked at again every kRetryInUse, until that process has finished it (counted as finished
// elsewhere) or it is free to run here (that process ended without finishing it).
class RunQueue {
 public:
  RunQueue(const std::vector<RunSpec>& runs, std::vector<size_t> todo, SweepOutcome* outcome)
      : runs_(runs), todo_(std::move(todo)), outcome_(outcome) {}
  // Runs to start or to look at again.
  bool Pending() const { return next_ < todo_.size() || !in_use_.empty(); }
  // Runs in use elsewhere, to look at again.
  bool Retrying() const { return !in_use_.empty(); }
  long Waiting() const { return long(todo_.size() - next_ + in_use_.size()); }
  long Done() const { return outcome_->completed + outcome_->failed + outcome_->elsewhere; }
  // The next run to start here, if one is free now.
  std::optional<size_t> Take() {
    const Clock::time_point now = Clock::now();
    for (auto it = in_use_.begin(); it != in_use_.end();) {
      if (it->first <= now) {
        todo_.push_back(it->second);
        it = in_use_.erase(it);
      } else {
        ++it;
      }
    }
    while (next_ < todo_.size()) {
      const size_t index = todo_[next_++];
      const RunSpec& run = runs_[index];
      if (RunDir::IsFinished(run.dir)) {
        RequirePlannedConfig(run);
        ++outcome_->elsewhere;
      } else if (DirInUse(run.dir)) {
        InUse(index);
      } else {
        return index;
      }
    }
    return std::nullopt;
  }
  // How a run started from here ended.
  void Ended(size_t index, Exit exit) {
    if (exit == Exit::kInUse)
      InUse(index);  // taken by another process between the look and the start
    else
      Record(runs_[index], exit, outcome_);
  }

 private:
  using Clock = std::chrono::steady_clock;
  void InUse(size_t index) { in_use_.emplace_back(Clock::now() + kRetryInUse, index); }
  const std::vector<RunSpec>& runs_;
  std::vector<size_t> todo_;
  size_t next_ = 0;
  std::vector<std::pair<Clock::time_point, size_t>> in_use_;
  SweepOutcome* outcome_;
};

// The run processes of one rank.
class Children {
 public:
  Children(const std::string& binary, const std::vector<RunSpec>& runs) : binary_(binary), runs_(runs) {}
  int running() const { return int(running_.size()); }
  void Start(size_t index) { running_[Launch(binary_, runs_[index])] = index; }
  // The next finished run (its index and how it exited), waiting for one when `wait`; false when
  // none has finished.
  bool Reap(bool wait, size_t* index, Exit* exit) {
    while (!running_.empty()) {
      int status = 0;
      const pid_t pid = ::waitpid(-1, &status, wait ? 0 : WNOHANG);
      if (pid == 0) return false;
      if (pid < 0) {
        if (errno == EINTR) continue;
        return false;
      }
      auto it = running_.find(pid);
      if (it == running_.end()) continue;
      *index = it->second;
      const bool exited = WIFEXITED(status);
      *exit = exited && WEXITSTATUS(status) == 0                  ? Exit::kOk
              : exited && WEXITSTATUS(status) == kExitRunDirInUse ? Exit::kInUse
                                                                  : Exit::kFailed;
      running_.erase(it);
      return true;
    }
    return false;
  }

 private:
  std::string binary_;
  const std::vector<RunSpec>& runs_;
  std::map<pid_t, size_t> running_;
};

constexpr auto kPoll = std::chrono::milliseconds(20);

// Rank 0 over MPI ranks: prepares the runs, hands them out on request, runs its own share, and
// collects every rank's outcomes.
SweepOutcome DispatchRuns(const std::vector<RunSpec>& runs, const SweepOptions& options, const std::string& binary) {
  Comm& comm = *options.comm;
  SweepOutcome outcome;
  std::vector<size_t> todo = PrepareRuns(runs, &outcome);
  ProgressLine progress(static_cast<long>(todo.size()), options.show_progress && ::isatty(STDERR_FILENO) == 1);
  RunQueue queue(runs, std::move(todo), &outcome);
  Children children(binary, runs);
  long remote = 0;
  int byes = 0;
  auto draw = [&] {
    progress.Update(queue.Done(), Str("runs over ", comm.size(), " ranks: ", outcome.skipped, " kept, ", queue.Done(),
                                      " done, ", children.running() + remote, " running, ", queue.Waiting(), " waiting"));
  };
  while (queue.Pending() || children.running() > 0 || byes < comm.size() - 1) {
    while (children.running() < options.jobs) {
      const std::optional<size_t> index = queue.Take();
      if (!index) break;
      children.Start(*index);
    }
    // the other ranks' requests and reports
    std::vector<int64_t> message;
    int source = 0;
    bool busy = false;
    while (comm.Receive(&message, &source, /*wait=*/false)) {
      busy = true;
      THOR_CHECK(!message.empty());
      if (message[0] == kAsk) {
        // a rank asking while the only runs left are in use elsewhere is told there are no more:
        // this rank starts them when they are free
        if (const std::optional<size_t> index = queue.Take()) {
          comm.Send(source, {kRun, int64_t(*index)});
          ++remote;
        } else {
          comm.Send(source, {kNoMore});
        }
      } else if (message[0] == kDone) {
        THOR_CHECK_EQ(message.size(), 3u);
        queue.Ended(size_t(message[1]), Exit(message[2]));
        --remote;
      } else {
        THOR_CHECK_EQ(message[0], kBye);
        ++byes;
      }
    }
    size_t index = 0;
    Exit exit = Exit::kOk;
    while (children.Reap(/*wait=*/false, &index, &exit)) {
      busy = true;
      queue.Ended(index, exit);
    }
    draw();
    if (!busy) std::this_thread::sleep_for(kPoll);
  }
  progress.Finish();
  return outcome;
}

// A rank other than 0: asks for a run whenever it has a free slot, runs it, reports it, until rank
// 0 has no more.
SweepOutcome WorkOnRuns(const std::vector<RunSpec>& runs, const SweepOptions& options, const std::string& binary) {
  Comm& comm = *options.comm;
  SweepOutcome outcome;
  Children children(binary, runs);
  int asking = 0;
  bool no_more = false;
  while (!no_more || children.running() > 0 || asking > 0) {
    while (!no_more && children.running() + asking < options.jobs) {
      comm.Send(0, {kAsk});
      ++asking;
    }
    std::vector<int64_t> message;
    int source = 0;
    bool busy = false;
    while (asking > 0 && comm.Receive(&message, &source, /*wait=*/false)) {
      busy = true;
      --asking;
      if (message[0] == kRun) {
        children.Start(size_t(message[1]));
      } else {
        THOR_CHECK_EQ(message[0], kNoMore);
        no_more = true;
      }
    }
    size_t index = 0;
    Exit exit = Exit::kOk;
    while (children.Reap(/*wait=*/false, &index, &exit)) {
      busy = true;
      if (exit != Exit::kInUse) Record(runs[index], exit, &outcome);
      comm.Send(0, {kDone, int64_t(index), int64_t(exit)});
    }
    if (!busy) std::this_thread::sleep_for(kPoll);
  }
  comm.Send(0, {kBye});
  return outcome;
}

}  // namespace

SweepOutcome RunSweep(const std::vector<RunSpec>& runs, const SweepOptions& options) {
  if (options.jobs < 1) throw Error(Str("--jobs must be >= 1, got ", options.jobs));
  const std::string binary = options.thor_binary.empty() ? SelfExecutable() : options.thor_binary;
  if (options.comm != nullptr && options.comm->size() > 1)
    return options.comm->rank() == 0 ? DispatchRuns(runs, options, binary) : WorkOnRuns(runs, options, binary);
  SweepOutcome outcome;
  std::vector<size_t> todo = PrepareRuns(runs, &outcome);
  ProgressLine progress(static_cast<long>(todo.size()), options.show_progress && ::isatty(STDERR_FILENO) == 1);
  RunQueue queue(runs, std::move(todo), &outcome);
  Children children(binary, runs);
  auto draw = [&] {
    progress.Update(queue.Done(), Str("runs: ", outcome.skipped, " kept, ", queue.Done(), " done, ", children.running(),
                                      " running, ", queue.Waiting(), " waiting"));
  };
  while (queue.Pending() || children.running() > 0) {
    while (children.running() < options.jobs) {
      const std::optional<size_t> index = queue.Take();
      if (!index) break;
      children.Start(*index);
    }
    draw();
    size_t index = 0;
    Exit exit = Exit::kOk;
    // a run in use elsewhere is looked at again while the children run, not after them
    if (children.Reap(/*wait=*/!queue.Retrying(), &index, &exit))
      queue.Ended(index, exit);
    else
      std::this_thread::sleep_for(kPoll);
  }
  progress.Finish();
  return outcome;
}

std::string OnRankZero(Comm& comm, const std::function<std::string()>& work) {
  std::string result;
  if (comm.rank() == 0) {
    try {
      result = Str('R', work());
    } catch (const Error& e) {
      result = Str('E', e.what());
    }
    for (int r = 1; r < comm.size(); ++r) comm.Send(r, {kGo});
  } else {
    std::vector<int64_t> message;
    int source = 0;
    while (!comm.Receive(&message, &source, /*wait=*/false)) std::this_thread::sleep_for(kPoll);
    THOR_CHECK(message.size() == 1 && message[0] == kGo && source == 0);
  }
  comm.Broadcast(&result);
  if (result[0] == 'E') throw Error(result.substr(1));
  return result.substr(1);
}

void ExecuteSweep(const ExperimentConfig& config, const std::string& sweep_dir, const std::string& oracle_path,
                  int seeds, const SweepOptions& options, const MessageSink& say) {
  const std::vector<RunSpec> runs = PlanSweep(config, sweep_dir, oracle_path, seeds);
  Comm& comm = options.comm != nullptr ? *options.comm : SerialComm();
  // rank 0 writes the plan and speaks; the others only run what it hands them
  OnRankZero(comm, [&] {
    WritePlan(config, runs, sweep_dir);
    return std::string();
  });
  if (comm.rank() != 0) {
    RunSweep(runs, options);
    return;
  }
  Say(say, Str(config.figure, ": ", runs.size(), " runs (", seeds, " seeds) in ", sweep_dir, ", ", options.jobs,
               " at a time", comm.size() > 1 ? Str(" on each of ", comm.size(), " ranks") : std::string()));
  const SweepOutcome outcome = RunSweep(runs, options);
  Say(say, Str(config.figure, ": ", outcome.skipped, " runs kept, ", outcome.completed, " finished now, ",
               outcome.elsewhere > 0 ? Str(outcome.elsewhere, " finished by another process meanwhile, ") : std::string(),
               outcome.failed, " failed"));
  for (const std::string& failed : outcome.failed_dirs)
    Say(say, Str("  failed: ", failed, " (see ", failed, "/log.txt)"));
  if (outcome.failed > 0) throw Error(Str(outcome.failed, " runs failed; run the command again to retry them"));
}

}  // namespace thor::exp
