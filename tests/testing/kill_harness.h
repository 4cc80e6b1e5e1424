// The kill -9 harness: `thor train` killed with SIGKILL at random instants and started again until it
// finishes; its run must end exactly as an uninterrupted one.
#ifndef THOR_TESTS_TESTING_KILL_HARNESS_H_
#define THOR_TESTS_TESTING_KILL_HARNESS_H_

#include <string>
#include <vector>

namespace thor::testing {

// `thor train <args> --out dir` killed after each of `delays` seconds from its start, restarted each
// time, then run to the end; returns how many kills hit a running process.
int KillAndRestart(const std::string& args, const std::string& dir, const std::vector<double>& delays);

// Runs `args` uninterrupted in <root>/ref, then with `kills` kill points spread over the same wall
// time in <root>/killed (so they fall in rollouts, critic fits, state writes and the final report),
// and expects the same progress.csv but for the wall clock. Prints the kill points tried.
void ExpectKillsLeaveTheSameRun(const std::string& args, const std::string& root, int kills);

}  // namespace thor::testing

#endif  // THOR_TESTS_TESTING_KILL_HARNESS_H_
