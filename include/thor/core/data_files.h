// Locating the project's data files (MuJoCo models, experiment configs) from the build tree, an
// install or any working directory: $<ENV_VAR> alone if it is set and non-empty; else
// <exe>/../share/thor/<subdir> (an installed binary prefers its own files); else the source tree's
// <subdir> (THOR_SOURCE_DIR, fixed at build time).
#ifndef THOR_CORE_DATA_FILES_H_
#define THOR_CORE_DATA_FILES_H_

#include <string>
#include <vector>

namespace thor {

// Path of the running executable ("" if it cannot be read).
std::string ExecutablePath();

// The directories searched for files of `subdir`, in order.
std::vector<std::string> DataDirs(const char* env_var, const std::string& subdir);

// The first existing `file_name` in DataDirs; throws thor::Error naming `what`, every path searched
// and the variable that overrides the search.
std::string FindDataFile(const char* env_var, const std::string& subdir, const std::string& file_name,
                         const std::string& what);

}  // namespace thor

#endif  // THOR_CORE_DATA_FILES_H_
