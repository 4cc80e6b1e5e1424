// Each command group of the `thor` tool registers its subcommands here; main.cc lists them.
#ifndef THOR_TOOLS_COMMANDS_H_
#define THOR_TOOLS_COMMANDS_H_

#include <CLI/CLI.hpp>
#include <limits>
#include <string>

#include "thor/core/messages.h"

namespace thor::cli {

// Checks of counts (>= 1) and of seeds or k (>= 0). Where a default is taken from a config, 0 or -1
// means "not given", so a typed 0 must be refused rather than read as "not given". (CLI11's
// PositiveNumber would print its range up to DBL_MAX.)
inline const CLI::Range kCount(1, std::numeric_limits<int>::max());
inline const CLI::Range kNonNegative(0LL, std::numeric_limits<long long>::max());

// The command line as typed, for run records.
const std::string& CommandLine();
// The library's messages, printed to stdout one line each.
MessageSink PrintLines();

// `thor sweep`, `thor reproduce`, `thor pipeline` (tools/exp_command.cc).
void AddExperimentCommands(CLI::App& app);
// `thor plot`, `thor report`, `thor claims`, `thor experts`, `thor compare-forms`, `thor compare-sweeps`,
// `thor status` (tools/report_command.cc).
void AddReportCommands(CLI::App& app);
// `thor theory ...` (tools/theory_command.cc).
void AddTheoryCommands(CLI::App& app);
// `thor env list|info|replay` (tools/env_command.cc).
void AddEnvCommands(CLI::App& app);
// thor train / eval / check (tools/train_command.cc).
void AddTrainCommands(CLI::App& app);
// thor expert / demos / oracle (tools/oracle_command.cc).
void AddOracleCommands(CLI::App& app);
// thor cost (tools/cost_command.cc).
void AddCostCommands(CLI::App& app);
// The file of an experiment named `figure`: configs/<figure>.json (found as the data files are), or
// `figure` itself when it is a path or ends in .json.
std::string ExperimentConfigPath(const std::string& figure);

}  // namespace thor::cli

#endif  // THOR_TOOLS_COMMANDS_H_
