#include "testing/kill_harness.h"

#include <dirent.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "testing/run_cli.h"
#include "testing/run_files.h"
#include "thor/core/file_io.h"
#include "thor/core/json_config.h"
#include "thor/core/run_dir.h"

namespace thor::testing {
namespace {

// Where a run directory stands, as its own files say.
struct Look {
  int state_next = -1;      // state.json's next_iteration (-1: no state)
  int64_t state_csv = -1;   // the progress.csv bytes it records
  int64_t csv = -1;         // progress.csv's size now
  bool finished = false;    // summary.json says so
};

Look LookAt(const std::string& dir) {
  Look look;
  look.finished = RunDir::IsFinished(dir);
  std::error_code ec;
  const auto size = std::filesystem::file_size(dir + "/progress.csv", ec);
  if (!ec) look.csv = int64_t(size);
  if (!FileExists(dir + "/state.json")) return look;
  try {  // written by rename, so whole when it is there; gone between the check and the read is fine
    const Json state = Json::parse(ReadFile(dir + "/state.json"));
    look.state_next = state.at("next_iteration").get<int>();
    look.state_csv = state.at("progress_bytes").at(0).get<int64_t>();
  } catch (const std::exception&) {
  }
  return look;
}

// The descendants of `root` (mpirun's ranks), from each process's parent in /proc/<pid>/stat.
std::vector<pid_t> Descendants(pid_t root) {
  std::map<pid_t, std::vector<pid_t>> children;
  if (DIR* proc = ::opendir("/proc")) {
    while (const dirent* e = ::readdir(proc)) {
      const pid_t pid = pid_t(std::atoi(e->d_name));
      if (pid <= 0) continue;
      std::ifstream stat(Str("/proc/", pid, "/stat"));
      std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
      const size_t close = text.rfind(')');  // the command name may hold spaces and parentheses
      if (close == std::string::npos) continue;
      std::istringstream rest(text.substr(close + 2));
      char state = 0;
      pid_t parent = 0;
      if (rest >> state >> parent) children[parent].push_back(pid);
    }
    ::closedir(proc);
  }
  std::vector<pid_t> out, todo{root};
  while (!todo.empty()) {
    const pid_t p = todo.back();
    todo.pop_back();
    for (pid_t c : children[p]) {
      out.push_back(c);
      todo.push_back(c);
    }
  }
  return out;
}

// SIGKILL to `root` and every process under it. Its process group (Start made one) is stopped first,
// at once, so that the run goes no further while /proc is read for the processes under it that
// moved to groups of their own.
void KillTree(pid_t root) {
  ::kill(-root, SIGSTOP);
  for (pid_t p : Descendants(root)) ::kill(p, SIGKILL);
  ::kill(-root, SIGKILL);
}

// Starts `command` through /bin/sh (the tree KillTree kills: the shell, mpirun, the ranks) with
// stdout to /dev/null and stderr to `err_path`.
pid_t Start(const std::string& command, const std::string& err_path) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    const int null_fd = ::open("/dev/null", O_RDWR);
    const int err_fd = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(null_fd, STDIN_FILENO);
    ::dup2(null_fd, STDOUT_FILENO);
    ::dup2(err_fd, STDERR_FILENO);
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also here, so that the group exists before the first kill
  return pid;
}

bool SaysResumed(const std::string& err, const std::string& dir) {
  return err.find("resuming the unfinished run in " + dir + " at iteration ") != std::string::npos;
}

}  // namespace

KillRecord KillAndResume(const std::string& args, const std::string& dir, int iterations, int kills,
                         const std::vector<int>& ranks) {
  KillRecord record;
  record.kills = kills;
  const std::string train = "train " + args + " --quiet --out " + dir;
  std::vector<int> landed_at;
  int resumed_from = 0;  // the state the next start resumes from
  for (int i = 0; i < kills; ++i) {
    // the kills left spread over the states left after the one resumed from (a kill can land a state
    // later than its target: the state after the row is written on a thread of its own), up to the
    // state before the last iteration's, whose next row is the last and is followed by the summary
    // at once
    const int states_left = iterations - 2 - resumed_from, kills_left = kills - i;
    if (states_left < 1) break;
    const int target = resumed_from + std::max(1, states_left / kills_left);
    const bool after_row = i % 2 == 1;  // else as soon as the state is there
    const std::string err_path = Str(dir, ".start", i, ".err");
    const pid_t pid = Start(CliCommand(ranks[size_t(i) % ranks.size()], train), err_path);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
    bool killed = false;
    while (std::chrono::steady_clock::now() < deadline) {
      if (::waitpid(pid, nullptr, WNOHANG) == pid) break;  // it ended before the kill: a miss
      const Look look = LookAt(dir);
      if (!look.finished && look.state_next >= target && (!after_row || look.csv > look.state_csv)) {
        KillTree(pid);
        ::waitpid(pid, nullptr, 0);
        killed = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (!killed) {
      KillTree(pid);
      ::waitpid(pid, nullptr, 0);
      ADD_FAILURE() << "kill " << i << " (after the state of iteration " << target << ") never landed: " << ReadFile(err_path);
      break;
    }
    const Look after = LookAt(dir);
    if (!after.finished && after.state_next >= 1) {
      ++record.between_states;
      landed_at.push_back(after.state_next);
      resumed_from = after.state_next;
    }
    if (i > 0) record.resumed += SaysResumed(ReadFile(err_path), dir);
    std::remove(err_path.c_str());
  }
  // the final start runs to the end
  const CliResult last = RunCliOnRanks(ranks[size_t(kills) % ranks.size()], train);
  EXPECT_EQ(last.exit_code, 0) << last.err;
  record.resumed += SaysResumed(last.err, dir);
  record.expected_resumed_at = resumed_from;
  if (RunDir::IsFinished(dir)) record.final_resumed_at = ReadJsonFile(dir + "/summary.json").value("resumed_at", -1);
  std::string at;
  for (int s : landed_at) at += Str(at.empty() ? "" : ", ", s);
  std::printf("%s: %d kills, %d landed between states (next iterations %s), %d restarts resumed, the final run at %d\n",
              args.c_str(), kills, record.between_states, at.c_str(), record.resumed, record.final_resumed_at);
  return record;
}

KillRecord ExpectKillsLeaveTheSameRun(const std::string& args, const std::string& root, int iterations, int kills,
                                      const std::vector<int>& ranks) {
  const CliResult ref = RunCli("train " + args + " --quiet --out " + root + "/ref");
  EXPECT_EQ(ref.exit_code, 0) << ref.err;
  const KillRecord r = KillAndResume(args, root + "/killed", iterations, kills, ranks);
  EXPECT_EQ(r.between_states, kills) << args;
  EXPECT_EQ(r.resumed, kills) << args << ": a restart started the run over instead of resuming it";
  EXPECT_GE(r.final_resumed_at, 1) << args;
  EXPECT_EQ(r.final_resumed_at, r.expected_resumed_at) << args;
  EXPECT_EQ(ProgressWithoutTime(root + "/killed"), ProgressWithoutTime(root + "/ref")) << args;
  EXPECT_EQ(ReadFile(root + "/killed/policy.bin"), ReadFile(root + "/ref/policy.bin")) << args;
  return r;
}

}  // namespace thor::testing
