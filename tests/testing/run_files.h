// Reading a run directory in tests.
#ifndef THOR_TESTS_TESTING_RUN_FILES_H_
#define THOR_TESTS_TESTING_RUN_FILES_H_

#include <map>
#include <string>
#include <vector>

namespace thor::testing {

// <dir>/progress.csv without its wall-clock column (time/wall_s, or wall_s of older runs): what two
// runs of one config share exactly.
std::string ProgressWithoutTime(const std::string& dir);

// The lines of the text file `path`, without their line ends.
std::vector<std::string> FileLines(const std::string& path);

// Every file of `dir` (not recursing) by name: its bytes and its modification time, so that two
// snapshots are equal only when nothing was added, removed or written, even with the same bytes.
std::map<std::string, std::string> DirectorySnapshot(const std::string& dir);

}  // namespace thor::testing

#endif  // THOR_TESTS_TESTING_RUN_FILES_H_
