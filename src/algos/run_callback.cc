#include "thor/algos/run_callback.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <sstream>
#include <thread>
#include <utility>

#include "thor/algos/checkpoint.h"
#include "thor/algos/evaluate.h"
#include "thor/core/check.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/format.h"
#include "thor/core/rng.h"

namespace thor::algos {

CheckpointCallback::CheckpointCallback(int every) : every_(every) {
  Require(every > 0, Str("CheckpointCallback: every must be at least 1, got ", every));
}

RunControl CheckpointCallback::AfterIteration(const RunProgress& run) {
  const int done = run.iteration + 1;
  if (done % every_ != 0) return RunControl::kContinue;
  const PolicySearchConfig& c = run.search.config();
  run.search.Save(run.dir.File(Printf("policy_iter%04d.bin", done)),
                  {{"env", c.env}, {"horizon", c.horizon}, {"iteration", done}});
  return RunControl::kContinue;
}

// A state is durable only after four fsyncs (both progress files, the state, its directory), tens of
// milliseconds on some disks, which would add to every iteration; here they overlap the next one. One
// write at a time and in order: a write waits for the one before.
struct StateCallback::Writer {
  std::thread thread;
  std::exception_ptr error;

  // After the previous write: syncs `logger`'s files (their rows up to the offsets `text` records are
  // written and flushed already), then writes `text` to `path` atomically.
  void Write(Logger* logger, const std::string& path, std::string text) {
    Wait();
    thread = std::thread([this, logger, path, text = std::move(text)] {
      try {
        logger->Sync();
        WriteFileAtomic(path, text);
      } catch (...) {
        error = std::current_exception();
      }
    });
  }
  // Returns once the last write is on disk; rethrows its error (a full disk: thor::Error).
  void Wait() {
    if (thread.joinable()) thread.join();
    if (error) std::rethrow_exception(std::exchange(error, nullptr));
  }
};

StateCallback::StateCallback(int every) : every_(every), writer_(std::make_unique<Writer>()) {
  Require(every > 0, Str("StateCallback: every must be at least 1, got ", every));
}

// a run leaving by an exception still gets the state it handed over on disk
StateCallback::~StateCallback() {
  if (writer_->thread.joinable()) writer_->thread.join();
}

RunControl StateCallback::AfterIteration(const RunProgress& run) {
  const int done = run.iteration + 1;
  // after the last iteration the run is finished: nothing to resume
  if (run.last || done % every_ != 0) return RunControl::kContinue;
  writer_->Write(&run.logger, run.dir.File("state.json"),
                 RunStateText(run.search, done, run.curve.back().wall_s, run.logger.offsets()));
  return RunControl::kContinue;
}

void StateCallback::Flush() { writer_->Wait(); }

RunControl DivergenceCallback::AfterIteration(const RunProgress& run) {
  const IterationStats& s = run.curve.back();
  const bool finite = run.search.Finite() && std::isfinite(s.ep_reward_mean) && std::isfinite(s.kl) &&
                      std::isfinite(s.critic_loss_after);
  return finite ? RunControl::kContinue : RunControl::kDiverged;
}

StopAtRewardCallback::StopAtRewardCallback(double reward) : reward_(reward) {
  Require(std::isfinite(reward), "StopAtRewardCallback: the reward must be finite");
}

RunControl StopAtRewardCallback::AfterIteration(const RunProgress& run) {
  return run.curve.back().ep_reward_mean >= reward_ ? RunControl::kStop : RunControl::kContinue;
}

namespace {

constexpr const char* kEvalFile = "eval.csv";
constexpr const char* kEvalHeader =
    "time/iteration,time/env_steps,eval/return_mean,eval/return_std,eval/return_min,eval/return_max,eval/episodes";

}  // namespace

EvalCallback::EvalCallback(envs::EnvFactory make_env, int every, int episodes, bool deterministic, uint64_t seed)
    : make_env_(std::move(make_env)), every_(every), episodes_(episodes), deterministic_(deterministic), seed_(seed) {
  Require(make_env_ != nullptr, "EvalCallback needs an env factory");
  Require(every > 0, Str("EvalCallback: every must be at least 1, got ", every));
  Require(episodes > 0, Str("EvalCallback: episodes must be at least 1, got ", episodes));
}

void EvalCallback::AtStart(RunDir& dir, int first) {
  // the rows of the iterations before `first` only: a resumed run's later rows are the interrupted
  // process's, which the resumed run makes again
  const std::string path = dir.File(kEvalFile);
  std::string kept = Str(kEvalHeader, "\n");
  if (first > 0 && FileExists(path)) {
    std::istringstream in(ReadFile(path));
    std::string line;
    std::getline(in, line);
    Require(line == kEvalHeader, Str(path, ": not an eval.csv of this version (its header: ", line, ")"));
    while (std::getline(in, line)) {
      char* end = nullptr;
      const long long iteration = std::strtoll(line.c_str(), &end, 10);
      Require(end != line.c_str() && *end == ',', Str(path, ": a row without its iteration: '", line, "'"));
      if (iteration < first) kept += line + "\n";
    }
  }
  WriteFileAtomic(path, kept);
}

RunControl EvalCallback::AfterIteration(const RunProgress& run) {
  if (!run.last && (run.iteration + 1) % every_ != 0) return RunControl::kContinue;
  const PolicyCheckpoint now{run.search.policy(), run.search.filter(), Json::object()};
  const EvalResult r =
      EvaluatePolicy(now, make_env_, episodes_, deterministic_, DeriveSeed(seed_, uint64_t(run.iteration)));
  const auto [lo, hi] = std::minmax_element(r.returns.begin(), r.returns.end());
  const std::string path = run.dir.File(kEvalFile);
  const std::string row = Str(run.iteration, ",", FormatDouble(run.curve.back().env_steps), ",", FormatDouble(r.mean),
                              ",", FormatDouble(r.std), ",", FormatDouble(*lo), ",", FormatDouble(*hi), ",",
                              r.returns.size(), "\n");
  WriteFileAtomic(path, ReadFile(path) + row);
  return RunControl::kContinue;
}

}  // namespace thor::algos
