#include "thor/exp/sweep_oracle_check.h"

#include <set>
#include <utility>

#include "thor/core/file_io.h"
#include "thor/core/format.h"
#include "thor/core/json_config.h"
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
  j.erase("wall_s");  // so that a rerun on the same runs writes the same file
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
  OracleCheckConfig base;
  base.oracle = oracle_file;
  base.expert = expert_dir;
  base.states = options.states;
  base.rollouts = options.rollouts;
  base.episodes = options.episodes;
  base.seed = options.seed;
  base.oracle_clip = options.oracle_clip;
  Json rows = Json::array();
  rows.push_back(Summary(CheckOracle(base), "random", "uniformly random actions", -1));
  std::set<std::string> done;
  for (const RunSpec& run : ReadPlan(sweep_dir)) {
    if (done.count(run.label) || !RunDir::IsFinished(run.dir) || !FileExists(run.dir + "/policy.bin")) continue;
    if (RunDir::IsDiverged(run.dir)) continue;
    done.insert(run.label);
    OracleCheckConfig c = base;
    c.policy = run.dir;
    Json row = Summary(CheckOracle(c), run.label, run.legend, run.seed);
    row["run"] = RunIdentity(run.dir);
    rows.push_back(std::move(row));
  }
  Json check_options = {{"states", options.states}, {"rollouts", options.rollouts}, {"episodes", options.episodes},
                        {"seed", options.seed}};
  if (options.oracle_clip) check_options["oracle_clip"] = true;  // absent: the files from before the key
  WriteFileAtomic(sweep_dir + "/oracle_check.json",
                  Json{{"oracle", oracle_file}, {"options", check_options}, {"rows", rows}}.dump(2) + "\n");
  Say(say, Str("oracle check: ", rows.size(), " policies, wrote ", sweep_dir, "/oracle_check.json"));
  return true;
}

}  // namespace thor::exp
