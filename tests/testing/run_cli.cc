#include "testing/run_cli.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "thor/core/comm.h"
#include "thor/core/error.h"

namespace thor::testing {
namespace {

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

}  // namespace

std::string MakeTempDir(const std::string& prefix) {
  const char* base = std::getenv("TMPDIR");
  std::string pattern = std::string(base ? base : "/tmp") + "/" + prefix + "XXXXXX";
  char* made = ::mkdtemp(pattern.data());
  if (made == nullptr) std::abort();
  return made;
}

CliResult RunCli(const std::string& args) { return RunCliOnRanks(1, args); }

bool MpiRunAvailable() { return MpiBuilt() && std::string(THOR_MPIEXEC).size() > 0; }

std::string CliCommand(int ranks, const std::string& args) {
  // under AddressSanitizer the ranks' leak check is off: Open MPI's components keep allocations
  // until exit and are unloaded before LeakSanitizer reports, so it can neither attribute nor
  // suppress them (memory errors and UBSan still stop a rank); through env, so that the command
  // can follow `exec`
  const std::string launcher =
      ranks > 1 ? Str("env \"ASAN_OPTIONS=${ASAN_OPTIONS:-}:detect_leaks=0\" ", THOR_MPIEXEC,
                      " --allow-run-as-root --oversubscribe -np ", ranks, " ")
                : std::string();
  return launcher + THOR_CLI_PATH + " " + args;
}

CliResult RunCliOnRanks(int ranks, const std::string& args) {
  const std::string dir = MakeTempDir("thor_cli_");
  const std::string out_path = dir + "/out", err_path = dir + "/err";
  const std::string command = CliCommand(ranks, args) + " </dev/null >" + out_path + " 2>" + err_path;
  const int status = std::system(command.c_str());
  CliResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = Slurp(out_path);
  result.err = Slurp(err_path);
  std::remove(out_path.c_str());
  std::remove(err_path.c_str());
  ::rmdir(dir.c_str());
  return result;
}

}  // namespace thor::testing
