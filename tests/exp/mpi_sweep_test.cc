// Sweeps over MPI ranks (`mpirun -np N thor sweep`): the same run directories as one process
// running one run at a time, each run run once; a job killed mid-sweep (one rank SIGKILLed, which
// ends the job) resumes to the same results; `thor reproduce` on three ranks prepares the oracle once
// and gives the chain of one process. Skipped, saying so, when the build has no MPI.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>
#include <utility>

#include "testing/run_cli.h"
#include "testing/run_files.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/json_config.h"
#include "thor/core/run_dir.h"

namespace thor::exp {
namespace {

// A TRPO-GAE experiment of `seeds` small CartPole runs of `iterations` iterations.
std::string WriteConfig(const std::string& root, int iterations) {
  const std::string path = root + "/experiment.json";
  WriteFileAtomic(path, Str(R"({"figure": "mpi", "title": "sweep over ranks", "env": "CartPole-v1", "horizon": 100,
    "k_values": [], "baselines": ["trpo"], "batch": 300, "iterations": )",
                            iterations, R"(, "seeds": 6,
    "train": {"policy_hidden": [16, 16], "critic_hidden": [16, 16]}})"));
  return path;
}

std::vector<std::string> RunNames(const std::string& sweep_dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(sweep_dir + "/runs")) names.push_back(e.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

// Every run of `a` and `b` finished with the same progress (but for the wall clock) and policy.
void ExpectSameRuns(const std::string& a, const std::string& b) {
  const std::vector<std::string> names = RunNames(a);
  ASSERT_EQ(names.size(), 6u);
  EXPECT_EQ(RunNames(b), names);
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    EXPECT_TRUE(RunDir::IsFinished(b + "/runs/" + name));
    EXPECT_EQ(testing::ProgressWithoutTime(b + "/runs/" + name), testing::ProgressWithoutTime(a + "/runs/" + name));
    EXPECT_EQ(ReadFile(b + "/runs/" + name + "/policy.bin"), ReadFile(a + "/runs/" + name + "/policy.bin"));
  }
}

int CountLines(const std::string& text) { return int(std::count(text.begin(), text.end(), '\n')); }

TEST(MpiSweepTest, ThreeRanksGiveTheRunsOfOneJobAtATimeEachRunOnce) {
  THOR_SKIP_WITHOUT_MPI();
  const std::string root = testing::MakeTempDir("thor_mpi_sweep_");
  const std::string config = WriteConfig(root, 4);
  const testing::CliResult one = testing::RunCli("sweep " + config + " --jobs 1 --out " + root + "/one");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const testing::CliResult three = testing::RunCliOnRanks(3, "sweep " + config + " --out " + root + "/three");
  ASSERT_EQ(three.exit_code, 0) << three.err;
  // rank 0 alone speaks: the plan line and the outcome line
  EXPECT_EQ(CountLines(three.out), 2) << three.out;
  EXPECT_NE(three.out.find("on each of 3 ranks"), std::string::npos) << three.out;
  ExpectSameRuns(root + "/one", root + "/three");
  // each run ran once: its log holds the one line `thor train` prints at its end
  for (const std::string& name : RunNames(root + "/three"))
    EXPECT_EQ(CountLines(ReadFile(root + "/three/runs/" + name + "/log.txt")), 1) << name;
  std::filesystem::remove_all(root);
}

TEST(MpiSweepTest, ReproduceOnThreeRanksGivesTheChainOfOneProcessWithOneFigure) {
  THOR_SKIP_WITHOUT_MPI();
  const std::string root = testing::MakeTempDir("thor_mpi_repro_");
  WriteFileAtomic(root + "/tiny.json", R"({"figure": "tiny", "title": "tiny SR-CartPole", "env": "SR-CartPole",
    "horizon": 50, "k_values": [1, 5], "baselines": ["trpo"], "batch": 300, "iterations": 3, "seeds": 2,
    "train": {"policy_hidden": [8], "critic_hidden": [8]},
    "oracle": {"expert_iterations": 2, "expert_batch": 300, "demo_steps": 300}})");
  const testing::CliResult one = testing::RunCli("reproduce " + root + "/tiny.json --jobs 1 --out " + root + "/one");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const testing::CliResult three = testing::RunCliOnRanks(3, "reproduce " + root + "/tiny.json --out " + root + "/three");
  ASSERT_EQ(three.exit_code, 0) << three.err;
  // the oracle was prepared once, the same; the runs are the same; rank 0 alone printed the table
  auto fitted = [&](const std::string& dir) {
    Json oracle = ReadJsonFile(dir + "/oracle/oracle.json");
    oracle.erase("meta");  // the command line and paths
    oracle.erase("checksum");
    return oracle;
  };
  EXPECT_TRUE(fitted(root + "/three") == fitted(root + "/one")) << "the oracles differ";
  ExpectSameRuns(root + "/one/sweep", root + "/three/sweep");
  EXPECT_TRUE(std::filesystem::exists(root + "/three/sweep/figure.png"));
  EXPECT_NE(ReadFile(root + "/three/sweep/report.md").find("TRPO-GAE | 2 |"), std::string::npos);
  size_t tables = 0;
  for (size_t at = three.out.find("configuration"); at != std::string::npos; at = three.out.find("configuration", at + 1))
    ++tables;
  EXPECT_EQ(tables, 1u) << three.out;
  std::filesystem::remove_all(root);
}

// The state letter of /proc/<pid>/stat and its parent pid (state 0 when the process is gone).
std::pair<char, pid_t> StatOf(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  std::getline(stat, line);
  const size_t close = line.rfind(')');
  char state = 0;
  int ppid = 0;
  if (close == std::string::npos || std::sscanf(line.c_str() + close + 1, " %c %d", &state, &ppid) != 2) return {0, 0};
  return {state, pid_t(ppid)};
}

// The pids of `parent`'s children (mpirun's ranks), or of all its descendants.
std::vector<pid_t> ChildrenOf(pid_t parent, bool descendants = false) {
  std::vector<pid_t> children;
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const std::string name = e.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const pid_t pid = pid_t(std::stoi(name));
    if (StatOf(pid).second == parent) children.push_back(pid);
  }
  if (descendants)
    for (size_t i = 0, n = children.size(); i < n; ++i)
      for (pid_t grandchild : ChildrenOf(children[i], true)) children.push_back(grandchild);
  return children;
}

// Waits until every process in `pids` has exited (a zombie counts as exited); false at the deadline.
bool AllGone(const std::vector<pid_t>& pids, std::chrono::seconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  for (pid_t pid : pids) {
    for (char state = StatOf(pid).first; state != 0 && state != 'Z' && state != 'X'; state = StatOf(pid).first) {
      if (std::chrono::steady_clock::now() > deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  return true;
}

int CountWith(const std::string& sweep_dir, const std::string& file) {
  int n = 0;
  if (!std::filesystem::exists(sweep_dir + "/runs")) return 0;
  for (const auto& e : std::filesystem::directory_iterator(sweep_dir + "/runs"))
    n += std::filesystem::exists(e.path() / file);
  return n;
}

// Runs part-way: a saved state and no summary.
int PartWay(const std::string& sweep_dir) {
  int n = 0;
  if (!std::filesystem::exists(sweep_dir + "/runs")) return 0;
  for (const auto& e : std::filesystem::directory_iterator(sweep_dir + "/runs"))
    n += std::filesystem::exists(e.path() / "state.json") && !std::filesystem::exists(e.path() / "summary.json");
  return n;
}

TEST(MpiSweepTest, SweepWithARankKilledMidRunResumesToTheSameResults) {
  THOR_SKIP_WITHOUT_MPI();
  const std::string root = testing::MakeTempDir("thor_mpi_sweep_kill_");
  // 60 iterations: a run that holds a saved state when a rank is killed must still be running when
  // the other ranks go down (at 30, float32 runs finished in that window once in a loaded ctest)
  const std::string config = WriteConfig(root, 60);
  const testing::CliResult one = testing::RunCli("sweep " + config + " --jobs 1 --out " + root + "/one");
  ASSERT_EQ(one.exit_code, 0) << one.err;

  // three ranks, one of them killed once some runs finished and others hold a saved state
  const std::string killed = root + "/killed";
  const std::string command = "exec " + testing::CliCommand(3, "sweep " + config + " --out " + killed) +
                              " >" + root + "/first.out 2>&1";
  const pid_t launcher = ::fork();
  ASSERT_GE(launcher, 0);
  if (launcher == 0) {
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // the kill comes once a run has finished and another holds a saved state (state.json is written at
  // the end of each of its 60 iterations and removed when it finishes). The job is frozen (SIGSTOP)
  // while that is checked and the rank killed, so that the run holding the state cannot finish in
  // between; it goes on (SIGCONT) when the condition did not hold yet, and after the kill.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  std::vector<pid_t> ranks, job;  // job: the ranks and their runs
  auto signal_all = [&](int sig) {
    for (pid_t pid : job) ::kill(pid, sig);
  };
  for (bool ready = false; !ready && std::chrono::steady_clock::now() < deadline;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (CountWith(killed, "summary.json") < 1 || PartWay(killed) < 1) continue;
    job = ChildrenOf(launcher, /*descendants=*/true);
    signal_all(SIGSTOP);
    ready = CountWith(killed, "summary.json") >= 1 && PartWay(killed) >= 1;
    if (!ready) signal_all(SIGCONT);
  }
  if (job.empty()) job = ChildrenOf(launcher, /*descendants=*/true);
  ranks = ChildrenOf(launcher);
  ASSERT_FALSE(ranks.empty());
  ::kill(ranks.back(), SIGKILL);
  signal_all(SIGCONT);
  int status = 0;
  ::waitpid(launcher, &status, 0);
  EXPECT_NE(WIFEXITED(status) ? WEXITSTATUS(status) : 1, 0) << "the job should fail when a rank dies";
  // no process of the job may outlive it: an orphaned run would write into a directory the resumed
  // sweep owns. Counted once they are all gone, so that the count cannot race a dying run.
  EXPECT_TRUE(AllGone(job, std::chrono::seconds(30))) << "processes of the killed job still run 30 s after it";
  const int finished = CountWith(killed, "summary.json");
  ASSERT_LT(finished, 6) << "the sweep finished before a rank was killed";
  const int interrupted = PartWay(killed);
  ASSERT_GE(interrupted, 1) << "no run was interrupted with a saved state";

  // the same command again finishes the sweep: finished runs kept, interrupted ones resumed
  const testing::CliResult again = testing::RunCliOnRanks(3, "sweep " + config + " --out " + killed);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find(Str(finished, " runs kept")), std::string::npos) << again.out;
  ExpectSameRuns(root + "/one", killed);
  // every run interrupted with a saved state continued from it
  int resumed = 0;
  for (const std::string& name : RunNames(killed))
    resumed += ReadFile(killed + "/runs/" + name + "/log.txt").find("resuming the unfinished run") != std::string::npos;
  EXPECT_GE(resumed, interrupted);
  std::filesystem::remove_all(root);
}

}  // namespace
}  // namespace thor::exp
