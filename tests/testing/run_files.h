// Reading a run directory in tests.
#ifndef THOR_TESTS_TESTING_RUN_FILES_H_
#define THOR_TESTS_TESTING_RUN_FILES_H_

#include <string>

namespace thor::testing {

// <dir>/progress.csv without its wall-clock column (time/wall_s, or wall_s of older runs): what two
// runs of one config share exactly.
std::string ProgressWithoutTime(const std::string& dir);

}  // namespace thor::testing

#endif  // THOR_TESTS_TESTING_RUN_FILES_H_
