// The `thor` command-line tool. Errors in the input exit with status 2 and a message naming the
// problem, a run directory another process is running in with kExitRunDirInUse; a bug aborts
// (THOR_CHECK).
#include <cstdio>
#include <new>
#include <string>

#include "commands.h"
#include "thor/core/build_info.h"
#include "thor/core/comm.h"
#include "thor/core/error.h"
#include "thor/core/run_dir.h"

namespace thor::cli {
namespace {
std::string command_line;
}  // namespace

const std::string& CommandLine() { return command_line; }

MessageSink PrintLines() {
  return [](const std::string& line) {
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  };
}

namespace {
// Prints "error: <message>" and gives the exit status; as one of several ranks it ends the whole job
// with that status, since the others may be waiting for this one. No allocation: it also reports
// std::bad_alloc.
int Fail(const char* message, int status) {
  std::fprintf(stderr, "error: %s\n", message);
  if (thor::LaunchedRanks() > 1 && thor::MpiBuilt()) {
    std::fflush(stderr);
    thor::WorldComm().Abort(status);
  }
  return status;
}
}  // namespace

}  // namespace thor::cli

int main(int argc, char** argv) {
  for (int i = 0; i < argc; ++i) thor::cli::command_line += (i ? " " : "") + std::string(argv[i]);

  CLI::App app{"THOR-cpp: Truncated Horizon Policy Search (Sun, Bagnell and Boots, ICLR 2018)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("thor ") + thor::GitCommit());
  thor::cli::AddEnvCommands(app);
  thor::cli::AddExperimentCommands(app);
  thor::cli::AddReportCommands(app);
  thor::cli::AddTheoryCommands(app);
  thor::cli::AddTrainCommands(app);
  thor::cli::AddOracleCommands(app);
  thor::cli::AddCostCommands(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const thor::RunDirInUse& e) {
    return thor::cli::Fail(e.what(), thor::kExitRunDirInUse);
  } catch (const thor::Error& e) {
    return thor::cli::Fail(e.what(), 2);
  } catch (const std::bad_alloc&) {
    // an allocation no check foresaw: a message and exit 2, like any input the machine cannot serve
    return thor::cli::Fail("out of memory (std::bad_alloc): a setting asks for more memory than this process can "
                           "have; lower it (batch, horizon, env copies, network sizes)",
                           2);
  }
  return 0;
}
