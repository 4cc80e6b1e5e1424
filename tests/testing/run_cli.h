// Runs the built `thor` tool in a subprocess, for end-to-end tests of the command line.
#ifndef THOR_TESTS_TESTING_RUN_CLI_H_
#define THOR_TESTS_TESTING_RUN_CLI_H_

#include <string>

namespace thor::testing {

struct CliResult {
  int exit_code = -1;
  std::string out;  // standard output
  std::string err;  // standard error
};

// Runs `thor <args>` through /bin/sh (so `args` is shell syntax) and captures both streams.
CliResult RunCli(const std::string& args);

// `thor <args>` as `ranks` MPI ranks (mpirun --oversubscribe, as root too); ranks = 1 runs it plainly.
CliResult RunCliOnRanks(int ranks, const std::string& args);
// The shell command of `thor <args>` on `ranks` ranks.
std::string CliCommand(int ranks, const std::string& args);
// Whether the build has MPI and found mpirun (else the tests over ranks skip).
bool MpiRunAvailable();
// In a test over MPI ranks: skips it, saying why, when MpiRunAvailable() is false.
#define THOR_SKIP_WITHOUT_MPI()                                                                        \
  if (!::thor::testing::MpiRunAvailable())                                                             \
  GTEST_SKIP() << "this build has no MPI (configure with -DTHOR_MPI=ON after installing libopenmpi-dev)"

// A fresh empty directory under the system's temp dir, removed by the caller if it likes.
std::string MakeTempDir(const std::string& prefix);

}  // namespace thor::testing

#endif  // THOR_TESTS_TESTING_RUN_CLI_H_
