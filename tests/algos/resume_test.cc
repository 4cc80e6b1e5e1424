// Resumable runs: a run interrupted at any instant continues from its state.json and ends with the
// progress.csv of an uninterrupted run (but for time/wall_s), in process (an exception after a row)
// and across processes (thor train killed with SIGKILL, then started again); the state is durable
// (its progress synced before it, its directory after it) and what a killed write leaves is cleared.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "testing/kill_harness.h"
#include "testing/run_cli.h"
#include "testing/run_files.h"
#include "thor/algos/mlp_oracle.h"
#include "thor/algos/oracle_file.h"
#include "thor/algos/policy_search.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/rng.h"
#include "thor/core/run_dir.h"

namespace thor::algos {
namespace {

using ::testing::HasSubstr;

PolicySearchConfig Small() {
  PolicySearchConfig c;
  c.env = "CartPole-v1";
  c.iterations = 6;
  c.timesteps_per_batch = 400;
  c.policy_hidden = c.critic_hidden = {16, 16};
  c.seed = 3;
  return c;
}

struct Interrupted {};

// Runs `c` in `dir`, shaped by the oracle file `oracle_file` ("" for none; read again at every call),
// throwing out of the loop after the row of iteration `stop_after` (-1: never).
RunResult RunUntil(const PolicySearchConfig& c, const std::string& dir, int stop_after, int* resumed = nullptr,
                   const std::string& oracle_file = "") {
  RunOptions options;
  options.out_dir = dir;
  options.on_iteration = [&](const IterationStats& s) {
    if (s.iteration == stop_after) throw Interrupted{};
  };
  options.on_resume = [&](int it) {
    if (resumed) *resumed = it;
  };
  return RunPolicySearch(c, oracle_file.empty() ? RunOracle() : RunOracle::File(oracle_file), options);
}

TEST(ResumeTest, InterruptedRunContinuesToTheUninterruptedProgress) {
  const std::string root = testing::MakeTempDir("thor_resume_");
  const RunResult ref = RunUntil(Small(), root + "/ref", -1);
  EXPECT_FALSE(FileExists(root + "/ref/state.json"));  // a finished run keeps no state
  for (const Tail tail : {Tail::kNone, Tail::kCritic}) {
    for (const int stop : {0, 2, 4}) {
      PolicySearchConfig c = Small();
      c.tail = tail;
      const std::string dir = Str(root, "/run_", EnumName(tail), stop);
      const std::string ref_dir = Str(root, "/ref_", EnumName(tail));
      if (!FileExists(ref_dir + "/summary.json")) RunUntil(c, ref_dir, -1);
      EXPECT_THROW(RunUntil(c, dir, stop), Interrupted);
      // the row of `stop` was written after the state of `stop - 1`: the resumed run drops and redoes it
      EXPECT_FALSE(RunDir::IsFinished(dir));
      int resumed = -1;
      const RunResult r = RunUntil(c, dir, -1, &resumed);
      // stopped before the first state: the run starts afresh (and still ends the same)
      const int expected = stop == 0 ? -1 : stop;
      EXPECT_EQ(resumed, expected) << "stop " << stop;
      EXPECT_EQ(r.resumed_at, expected);
      ASSERT_EQ(r.curve.size(), 6u);
      EXPECT_EQ(testing::ProgressWithoutTime(dir), testing::ProgressWithoutTime(ref_dir)) << EnumName(tail) << " stop " << stop;
      EXPECT_EQ(ReadFile(dir + "/policy.bin"), ReadFile(ref_dir + "/policy.bin"));
      EXPECT_EQ(ReadJsonFile(dir + "/summary.json")["final_ep_reward_mean"],
                ReadJsonFile(ref_dir + "/summary.json")["final_ep_reward_mean"]);
    }
  }
  EXPECT_EQ(testing::ProgressWithoutTime(root + "/ref"), testing::ProgressWithoutTime(root + "/ref_none"));
  std::filesystem::remove_all(root);
}

TEST(ResumeTest, AStateOfAnotherConfigOrADamagedStateIsRefused) {
  const std::string dir = testing::MakeTempDir("thor_resume_bad_") + "/run";
  EXPECT_THROW(RunUntil(Small(), dir, 2), Interrupted);
  PolicySearchConfig other = Small();
  other.max_kl = 0.02;
  try {
    RunUntil(other, dir, -1);
    ADD_FAILURE() << "resumed with another config";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("key 'max_kl' is 0.01 there, 0.02 here"));
    EXPECT_THAT(e.what(), HasSubstr(dir));
  }
  std::string state = ReadFile(dir + "/state.json");
  char& digit = state[state.find("\"policy\":\"") + 12];  // one hex digit of one parameter
  digit = digit == '0' ? '1' : '0';
  WriteFileAtomic(dir + "/state.json", state);
  try {
    RunUntil(Small(), dir, -1);
    ADD_FAILURE() << "resumed from a damaged state";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("checksum mismatch"));
  }
}

// A state records where its progress files stood. A resume cuts back what was written after it (the
// row of the iteration under way, or half of one), resumes as well from files cut exactly there, and
// refuses files shorter than the state says (their rows were lost).
TEST(ResumeTest, ProgressFilesCutToTheStateOrLongerResumeAndShorterAreRefused) {
  const std::string root = testing::MakeTempDir("thor_resume_cut_");
  RunUntil(Small(), root + "/ref", -1);
  const std::vector<std::string> ref_jsonl = testing::FileLines(root + "/ref/progress.jsonl");
  for (const std::string cut : {"exact", "extra", "short"}) {
    const std::string dir = root + "/" + cut;
    EXPECT_THROW(RunUntil(Small(), dir, 3), Interrupted);
    const Json state = ReadJsonFile(dir + "/state.json");
    ASSERT_EQ(state["next_iteration"], 3);
    const std::string files[2] = {dir + "/progress.csv", dir + "/progress.jsonl"};
    for (int f = 0; f < 2; ++f) {
      const auto recorded = state["progress_bytes"][f].get<std::uintmax_t>();
      // the row of iteration 3 came after the state
      ASSERT_GT(std::filesystem::file_size(files[f]), recorded) << files[f];
      std::filesystem::resize_file(files[f], cut == "short" ? recorded - 1 : recorded);
      if (cut == "extra") {
        std::ofstream out(files[f], std::ios::app);
        out << (f == 0 ? "3,4012,21.5,7.2" : "{\"time/iteration\":3,\"time/env");  // half a row
      }
    }
    int resumed = -1;
    if (cut == "short") {
      try {
        RunUntil(Small(), dir, -1, &resumed);
        ADD_FAILURE() << "resumed from a progress file shorter than its state";
      } catch (const Error& e) {
        EXPECT_THAT(e.what(), HasSubstr(Str("cannot resume '", files[0], "': it holds ",
                                            state["progress_bytes"][0].get<int64_t>() - 1, " bytes, the run state ",
                                            state["progress_bytes"][0].get<int64_t>())));
      }
      EXPECT_FALSE(RunDir::IsFinished(dir));
      continue;
    }
    const RunResult r = RunUntil(Small(), dir, -1, &resumed);
    EXPECT_EQ(resumed, 3) << cut;
    EXPECT_EQ(r.resumed_at, 3);
    EXPECT_EQ(testing::ProgressWithoutTime(dir), testing::ProgressWithoutTime(root + "/ref")) << cut;
    EXPECT_EQ(ReadFile(dir + "/policy.bin"), ReadFile(root + "/ref/policy.bin")) << cut;
    // the JSONL rows too, but for their wall time
    const std::vector<std::string> jsonl = testing::FileLines(dir + "/progress.jsonl");
    ASSERT_EQ(jsonl.size(), ref_jsonl.size()) << cut;
    for (size_t i = 0; i < jsonl.size(); ++i) {
      Json row = Json::parse(jsonl[i]), ref_row = Json::parse(ref_jsonl[i]);
      row.erase("time/wall_s");
      ref_row.erase("time/wall_s");
      EXPECT_EQ(row, ref_row) << cut << " row " << i;
    }
  }
  std::filesystem::remove_all(root);
}

// A write killed midway leaves <name>.tmp.<pid>: the next start removes those of dead processes
// (and says which), and keeps a running process's.
TEST(ResumeTest, StaleTemporariesOfKilledWritesAreRemovedOnStart) {
  const std::string dir = testing::MakeTempDir("thor_resume_tmp_") + "/run";
  EXPECT_THROW(RunUntil(Small(), dir, 2), Interrupted);
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  ::waitpid(dead, nullptr, 0);
  const std::string stale_state = Str("state.json.tmp.", dead), stale_summary = Str("summary.json.tmp.", dead);
  const std::string live = "state.json.tmp.1";  // pid 1 runs as long as the machine does
  for (const std::string& name : {stale_state, stale_summary, live}) WriteFileAtomic(dir + "/" + name, "{\"half\": ");
  int resumed = -1;
  const RunResult r = RunUntil(Small(), dir, -1, &resumed);
  EXPECT_EQ(resumed, 2);
  EXPECT_THAT(r.removed_temporaries, ::testing::UnorderedElementsAre(stale_state, stale_summary));
  EXPECT_FALSE(FileExists(dir + "/" + stale_state));
  EXPECT_FALSE(FileExists(dir + "/" + stale_summary));
  EXPECT_TRUE(FileExists(dir + "/" + live));
  EXPECT_TRUE(RunDir::IsFinished(dir));
  // the command line says what it removed
  MakeDirs(dir + "/cli_run");
  WriteFileAtomic(dir + "/cli_run/" + stale_state, "{");
  const testing::CliResult cli = testing::RunCli("train --env CartPole-v1 --iters 2 --batch 200 --hidden 8,8 --quiet --out " +
                                                 dir + "/cli_run");
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  EXPECT_THAT(cli.err, HasSubstr("removed 1 temporary file(s) of a write killed midway from " + dir + "/cli_run: " +
                                   stale_state));
  std::filesystem::remove_all(std::filesystem::path(dir).parent_path());
}

// The order that makes a state durable, as the system calls show it: the progress files it points
// into are fsynced before the state's temporary is renamed, and the directory is fsynced after.
TEST(DurabilityTest, ProgressIsSyncedBeforeTheStateAndTheDirectoryAfterItsRename) {
  if (std::system("strace -f -o /dev/null true >/dev/null 2>&1") != 0) GTEST_SKIP() << "strace cannot run here";
  const std::string root = testing::MakeTempDir("thor_durable_");
  const std::string dir = root + "/run", log = root + "/strace.txt";
  const testing::CliResult r = testing::RunCli(
      // LeakSanitizer cannot run under ptrace: its check off for the traced run
      Str("--version >/dev/null; ASAN_OPTIONS=\"${ASAN_OPTIONS:-}:detect_leaks=0\" strace -f -e ",
          "trace=openat,fsync,rename,renameat,renameat2 -o ", log, " ", THOR_CLI_PATH,
          " train --env CartPole-v1 --iters 3 --batch 200 --hidden 8,8 --quiet --out ", dir));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // fd -> path from the openat lines, then the events in order
  std::map<std::string, std::string> fds;
  std::vector<std::string> events;  // "sync <path>" or "rename <path>"
  for (const std::string& line : testing::FileLines(log)) {
    const size_t q1 = line.find('"'), q2 = q1 == std::string::npos ? q1 : line.find('"', q1 + 1);
    const size_t eq = line.rfind("= ");
    if (line.find("openat(") != std::string::npos && q2 != std::string::npos && eq != std::string::npos &&
        line[eq + 2] != '-')
      fds[line.substr(eq + 2, line.find_first_not_of("0123456789", eq + 2) - eq - 2)] = line.substr(q1 + 1, q2 - q1 - 1);
    const size_t fsync = line.find("fsync(");
    if (fsync != std::string::npos) events.push_back("sync " + fds[line.substr(fsync + 6, line.find(')', fsync) - fsync - 6)]);
    if (line.find("rename") != std::string::npos && q2 != std::string::npos) {
      const size_t q3 = line.find('"', q2 + 1), q4 = line.find('"', q3 + 1);
      events.push_back("rename " + line.substr(q3 + 1, q4 - q3 - 1));
    }
  }
  const auto state = std::find(events.begin(), events.end(), "rename " + dir + "/state.json");
  ASSERT_NE(state, events.end()) << "no state written";
  EXPECT_NE(std::find(events.begin(), state, "sync " + dir + "/progress.csv"), state);
  EXPECT_NE(std::find(events.begin(), state, "sync " + dir + "/progress.jsonl"), state);
  ASSERT_NE(state + 1, events.end());
  EXPECT_EQ(*(state + 1), "sync " + dir) << "the directory is not synced right after the rename";
  std::filesystem::remove_all(root);
}

// An oracle file of CartPole's shape, its weights drawn from `seed`.
void SaveCartPoleOracle(const std::string& path, uint64_t seed) {
  nn::Mlp net(/*in_dim=*/5, {8}, /*out_dim=*/1);
  Rng rng(seed);
  net.InitGlorot(rng, 1.0);
  SaveOracle(path, MlpOracle(net, Vec::Zero(5), Vec::Ones(5), /*target_mean=*/0.0, /*target_scale=*/1.0, /*horizon=*/500),
             "CartPole-v1", 0.995, Json::object());
}

// The oracle file's path names no oracle (it can be refitted in place): a run records the file's
// checksum, and resumes only while the path holds that oracle.
TEST(ResumeTest, ARunRecordsItsOraclesChecksumAndResumesOnlyWithThatOracle) {
  const std::string root = testing::MakeTempDir("thor_resume_oracle_");
  const std::string oracle = root + "/oracle.json";
  SaveCartPoleOracle(oracle, 1);
  const std::string first = ReadOracleFile(oracle).checksum;
  SaveCartPoleOracle(oracle + ".other", 2);
  const std::string second = ReadOracleFile(oracle + ".other").checksum;
  ASSERT_EQ(first.size(), 16u);
  ASSERT_NE(first, second);
  PolicySearchConfig c = Small();
  c.algo = Algo::kThor;
  c.horizon_k = 5;
  const std::string dir = root + "/run";
  EXPECT_THROW(RunUntil(c, dir, 2, nullptr, oracle), Interrupted);
  EXPECT_EQ(ReadJsonFile(dir + "/config.json").at("oracle_checksum"), first);
  // the path now holds another oracle: the run does not go on with it
  std::filesystem::copy_file(oracle + ".other", oracle, std::filesystem::copy_options::overwrite_existing);
  try {
    RunUntil(c, dir, -1, nullptr, oracle);
    ADD_FAILURE() << "resumed with another oracle";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("shaped by another oracle"));
    EXPECT_THAT(e.what(), HasSubstr(Str("was '", first, "', now '", second, "'")));
    EXPECT_THAT(e.what(), HasSubstr(dir));
  }
  // its own oracle back: it resumes where it stopped, and ends as the uninterrupted run shaped by it
  SaveCartPoleOracle(oracle, 1);
  int resumed = -1;
  EXPECT_EQ(RunUntil(c, dir, -1, &resumed, oracle).curve.size(), 6u);
  EXPECT_EQ(resumed, 2);
  EXPECT_EQ(ReadJsonFile(dir + "/config.json").at("oracle_checksum"), first);
  RunUntil(c, root + "/ref", -1, nullptr, oracle);
  EXPECT_EQ(testing::ProgressWithoutTime(dir), testing::ProgressWithoutTime(root + "/ref"));
  EXPECT_EQ(ReadFile(dir + "/policy.bin"), ReadFile(root + "/ref/policy.bin"));
  // and not as a run without the oracle
  RunUntil(c, root + "/unshaped", -1);
  EXPECT_NE(testing::ProgressWithoutTime(dir), testing::ProgressWithoutTime(root + "/unshaped"));
  // without an oracle there is nothing to record
  RunUntil(Small(), root + "/trpo", -1);
  EXPECT_FALSE(ReadJsonFile(root + "/trpo/config.json").contains("oracle_checksum"));
  std::filesystem::remove_all(root);
}

// A full disk (here: the file size limit of `ulimit -f`, in 512-byte blocks in /bin/sh) while a run
// writes: a clear error naming the file, exit 2, no temporary file left and no summary, so the run
// is not taken as finished.
TEST(WriteFailureTest, FullDiskNamesTheFileAndLeavesNoHalfWrittenResult) {
  const std::string root = testing::MakeTempDir("thor_full_");
  struct Case {
    std::string limit_kb, sets, file;
  };
  for (const Case& c : {Case{"8", "", "state.json"}, Case{"3", "--set state_every=0", "progress."}}) {
    const std::string dir = root + "/run" + c.limit_kb;
    const testing::CliResult r = testing::RunCli(
        "--version >/dev/null; trap '' XFSZ; ulimit -f " + c.limit_kb + "; exec " + THOR_CLI_PATH +
        " train --env CartPole-v1 --iters 60 --batch 500 --hidden 8,8 --quiet " + c.sets + " --out " + dir);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_THAT(r.err, HasSubstr("cannot write '" + dir + "/" + c.file)) << r.err;
    EXPECT_FALSE(FileExists(dir + "/summary.json"));
    for (const auto& entry : std::filesystem::directory_iterator(dir))
      EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
  }
  std::filesystem::remove_all(root);
}

TEST(ResumeTest, RngStateRoundTrips) {
  Rng a(5);
  a.Normal();  // leaves a spare normal cached
  Rng b(0);
  b.RestoreState(a.SaveState());
  for (int i = 0; i < 5; ++i) EXPECT_EQ(a.Normal(), b.Normal());
  EXPECT_EQ(a.NextU64(), b.NextU64());
  EXPECT_THROW(b.RestoreState("1 2 three"), Error);
}

// A time-input oracle file of the fitted form for a task with 4 observations and horizon H.
std::string SaveToyOracle(const std::string& path, const std::string& env, int horizon) {
  nn::Mlp net(/*in_dim=*/5, {8}, /*out_dim=*/1);
  Rng rng(3);
  net.InitGlorot(rng, 1.0);
  const MlpOracle oracle(net, Vec::Zero(5), Vec::Ones(5), /*target_mean=*/0.0, /*target_scale=*/1.0, horizon);
  SaveOracle(path, oracle, env, 0.995, Json::object());
  return path;
}

TEST(KillTest, TrpoAndThorRunsSurviveSigkill) {
  const std::string root = testing::MakeTempDir("thor_kill_");
  testing::ExpectKillsLeaveTheSameRun("--env CartPole-v1 --algo trpo --iters 12 --batch 1000 --hidden 16,16 --seed 2",
                                      root + "/trpo", /*iterations=*/12, /*kills=*/6);
  SaveToyOracle(root + "/oracle.json", "CartPole-v1", 500);
  testing::ExpectKillsLeaveTheSameRun("--env CartPole-v1 --algo thor --k 10 --oracle " + root + "/oracle.json" +
                                          " --iters 12 --batch 1000 --hidden 16,16 --seed 2",
                                      root + "/thor", /*iterations=*/12, /*kills=*/6);
  std::filesystem::remove_all(root);
}

#if THOR_WITH_MUJOCO
TEST(KillTest, MujocoTrpoAndThorRunsSurviveSigkill) {
  const std::string root = testing::MakeTempDir("thor_kill_mj_");
  testing::ExpectKillsLeaveTheSameRun("--env InvertedPendulum-v4 --algo trpo --iters 8 --batch 1000 --hidden 16,16 --seed 1",
                                      root + "/trpo", /*iterations=*/8, /*kills=*/4);
  SaveToyOracle(root + "/oracle.json", "InvertedPendulum-v4", 1000);
  testing::ExpectKillsLeaveTheSameRun("--env InvertedPendulum-v4 --algo thor --k 20 --oracle " + root + "/oracle.json" +
                                          " --iters 8 --batch 1000 --hidden 16,16 --seed 1",
                                      root + "/thor", /*iterations=*/8, /*kills=*/4);
  std::filesystem::remove_all(root);
}
#endif

}  // namespace
}  // namespace thor::algos
