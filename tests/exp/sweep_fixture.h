// A finished sweep on disk, shared by the curves and plot tests.
#ifndef THOR_TESTS_EXP_SWEEP_FIXTURE_H_
#define THOR_TESTS_EXP_SWEEP_FIXTURE_H_

#include <string>

#include "testing/run_cli.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/json_config.h"

namespace thor::testing {

// A finished sweep on disk with two configurations of two seeds each, curves chosen by hand.
inline std::string MakeSweep() {
  const std::string dir = MakeTempDir("thor_curves_");
  Json plan = {{"config", {{"title", "test sweep"}, {"env", "X"}, {"horizon", 5}, {"batch", 10},
                           {"iterations", 3}, {"seeds", 25}}},  // as if run with --seeds 3
               {"runs", Json::array()}};
  const double rewards[2][2][3] = {{{1, 2, 3}, {3, 4, 5}}, {{0, 0, 0}, {0, 0, 6}}};
  for (int g = 0; g < 2; ++g) {
    for (int seed = 0; seed < 2; ++seed) {
      const std::string run_dir = Str(dir, "/runs/g", g, "_s", seed);
      MakeDirs(run_dir);
      std::string csv = "iteration,env_steps,ep_reward_mean\n";
      for (int i = 0; i < 3; ++i) csv += Str(i, ",", 10 * (i + 1), ",", rewards[g][seed][i], "\n");
      WriteFileAtomic(run_dir + "/progress.csv", csv);
      WriteFileAtomic(run_dir + "/summary.json", "{\"status\": \"complete\"}");
      plan["runs"].push_back({{"label", Str("g", g)}, {"legend", Str("G", g)}, {"seed", seed},
                              {"dir", run_dir}, {"args", Json::array()}});
    }
  }
  // a planned run that never finished
  plan["runs"].push_back({{"label", "g1"}, {"legend", "G1"}, {"seed", 2}, {"dir", dir + "/runs/never"},
                          {"args", Json::array()}});
  WriteFileAtomic(dir + "/sweep.json", plan.dump());
  return dir;
}

}  // namespace thor::testing

#endif  // THOR_TESTS_EXP_SWEEP_FIXTURE_H_
