#include "thor/exp/sweep_oracle_check.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <utility>
#include <vector>

#include "thor/core/build_info.h"
#include "thor/core/file_io.h"
#include "thor/core/format.h"
#include "thor/core/json_config.h"
#include "thor/core/memory.h"
#include "thor/core/progress.h"
#include "thor/core/run_dir.h"
#include "thor/exp/oracle_check.h"
#include "thor/exp/sweep.h"

namespace thor::exp {
namespace {

// The part of a check's report that a figure's report shows: everything but the per-state values.
Json Summary(const OracleCheckReport& report, const std::string& source, const std::string& legend, int seed) {
  Json j = report.ToJson();
  j.erase("per_state");
  j.erase("config");
  j.erase("wall_s");  // so that a rerun on the same runs writes the same file (the cost file has them)
  j.erase("peak_resident_bytes");
  j["source"] = source;
  j["legend"] = legend;
  if (seed >= 0) j["seed"] = seed;
  return j;
}

}  // namespace

Json RunIdentity(const std::string& run_dir) {
  const Json summary = ReadJsonFile(run_dir + "/summary.json");
  return {{"commit", summary.value("commit", "")}, {"finished_at", summary.value("finished_at", "")}};
}

bool CheckOracleOnSweep(const std::string& sweep_dir, const std::string& oracle_file, const std::string& expert_dir,
                        const SweepOracleCheckOptions& options, const MessageSink& say) {
  if (!FileExists(expert_dir + "/policy.bin")) {
    Say(say, Str("oracle check: skipped, the expert's policy ", expert_dir, "/policy.bin is not on this machine"));
    return false;
  }
  const auto start = std::chrono::steady_clock::now();
  const PeakResidentSampler memory;
  OracleCheckConfig base;
  base.oracle = oracle_file;
  base.expert = expert_dir;
  base.states = options.states;
  base.rollouts = options.rollouts;
  base.episodes = options.episodes;
  base.seed = options.seed;
  base.oracle_clip = options.oracle_clip;

  // the policies: the random one, then each configuration's first finished seed
  struct Policy {
    const RunSpec* run = nullptr;  // null: uniformly random actions
    std::string legend = "uniformly random actions";
  };
  const std::vector<RunSpec> plan = ReadPlan(sweep_dir);
  std::vector<Policy> policies(1);
  std::set<std::string> done;
  for (const RunSpec& run : plan) {
    if (done.count(run.label) || !RunDir::IsFinished(run.dir) || !FileExists(run.dir + "/policy.bin")) continue;
    if (RunDir::IsDiverged(run.dir)) continue;
    done.insert(run.label);
    policies.push_back({&run, Str(run.legend, " seed ", run.seed)});
  }

  // one progress line over every policy's expert rollouts
  const Index per_policy = Index(options.states) * options.rollouts;
  const long total = long(per_policy) * long(policies.size());
  ProgressLine line(total, options.show_progress && ::isatty(STDERR_FILENO) == 1);
  Json rows = Json::array();
  Index env_steps = 0;
  for (size_t p = 0; p < policies.size(); ++p) {
    const std::string text = Str("oracle check: ", policies[p].legend, " (policy ", p + 1, " of ", policies.size(), ")");
    const RolloutProgress progress = [&](Index rollouts_done, Index) {
      line.Update(long(Index(p) * per_policy + rollouts_done), text);
    };
    OracleCheckConfig c = base;
    if (policies[p].run != nullptr) c.policy = policies[p].run->dir;
    const OracleCheckReport report = CheckOracle(c, /*say=*/{}, progress);
    env_steps += report.expert.env_steps;
    if (policies[p].run == nullptr) {
      rows.push_back(Summary(report, "random", "uniformly random actions", -1));
      continue;
    }
    const RunSpec& run = *policies[p].run;
    Json row = Summary(report, run.label, run.legend, run.seed);
    row["run"] = RunIdentity(run.dir);
    rows.push_back(std::move(row));
  }
  line.Finish();
  Json check_options = {{"states", options.states}, {"rollouts", options.rollouts}, {"episodes", options.episodes},
                        {"seed", options.seed}};
  if (options.oracle_clip) check_options["oracle_clip"] = true;  // absent: the files from before the key
  WriteFileAtomic(sweep_dir + "/oracle_check.json",
                  Json{{"oracle", oracle_file}, {"options", check_options}, {"rows", rows}}.dump(2) + "\n");

  // what the check cost
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double peak = memory.PeakBytes();
  const int copies = std::min(options.states, std::max(1, kOracleCheckMaxCopies / options.rollouts)) * options.rollouts;
  WriteFileAtomic(sweep_dir + "/" + kOracleCheckCostFile,
                  Json{{"wall_s", wall_s},
                       {"peak_resident_bytes", std::isfinite(peak) ? Json(peak) : Json()},
                       {"policies", policies.size()},
                       {"env_copies", copies},
                       {"expert_env_steps", env_steps},
                       {"commit", GitCommit()}}
                          .dump(2) +
                      "\n");
  Say(say, Str("oracle check: ", rows.size(), " policies in ", FormatDuration(wall_s), ", peak resident ",
               std::isfinite(peak) ? FormatBytes(peak) : std::string("unknown"), "; wrote ", sweep_dir,
               "/oracle_check.json"));
  return true;
}

}  // namespace thor::exp
