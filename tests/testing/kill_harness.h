// The kill -9 harness: `thor train` killed with SIGKILL while it runs, between its first saved state and
// its last iteration (found by watching the run's own files, not by timers), and started again each
// time; the run must resume every time and end exactly as an uninterrupted one.
#ifndef THOR_TESTS_TESTING_KILL_HARNESS_H_
#define THOR_TESTS_TESTING_KILL_HARNESS_H_

#include <string>
#include <vector>

namespace thor::testing {

// What the kills of one run did.
struct KillRecord {
  int kills = 0;           // kills planned
  int between_states = 0;  // of which landed on a running process after a saved state, before the summary
  int resumed = 0;         // restarts that said they resumed (the final one included)
  int final_resumed_at = -1;  // the summary's resumed_at
  int expected_resumed_at = -1;  // where the last killed process's last state was
};

// `thor train <args> --out <dir>` on `ranks[i % ranks.size()]` ranks for the i-th start, killed `kills`
// times (each after a state, the kills spread over the states 1 .. iterations - 2 left after the one
// the start resumed from; alternately as soon as the state is there and once the next row is written
// after it), then run to the end. Leave room: a kill may land a state after its target.
KillRecord KillAndResume(const std::string& args, const std::string& dir, int iterations, int kills,
                         const std::vector<int>& ranks = {1});

// Runs `args` (of `iterations` iterations) uninterrupted in <root>/ref, then killed `kills` times in
// <root>/killed; expects every kill to land between states, every restart and the final run to resume
// (resumed_at in the summary), and progress.csv but for the wall clock and policy.bin byte for byte
// equal to the uninterrupted run's. Prints the record.
KillRecord ExpectKillsLeaveTheSameRun(const std::string& args, const std::string& root, int iterations, int kills,
                                      const std::vector<int>& ranks = {1});

}  // namespace thor::testing

#endif  // THOR_TESTS_TESTING_KILL_HARNESS_H_
