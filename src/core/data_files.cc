#include "thor/core/data_files.h"

#include <cstdlib>
#include <filesystem>

#include "thor/core/error.h"

namespace thor {
namespace fs = std::filesystem;

std::string ExecutablePath() {
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  return error ? "" : exe.string();
}

std::vector<std::string> DataDirs(const char* env_var, const std::string& subdir) {
  const char* override_dir = std::getenv(env_var);
  if (override_dir != nullptr && override_dir[0] != '\0') return {override_dir};
  std::vector<std::string> dirs;
  const std::string exe = ExecutablePath();
  if (!exe.empty())
    dirs.push_back((fs::path(exe).parent_path() / ".." / "share" / "thor" / subdir).lexically_normal().string());
  dirs.push_back(std::string(THOR_SOURCE_DIR) + "/" + subdir);
  return dirs;
}

std::string FindDataFile(const char* env_var, const std::string& subdir, const std::string& file_name,
                         const std::string& what) {
  std::string searched;
  for (const std::string& dir : DataDirs(env_var, subdir)) {
    const fs::path path = fs::path(dir) / file_name;
    std::error_code error;
    if (fs::is_regular_file(path, error)) return path.string();
    searched += (searched.empty() ? "" : ", ") + path.string();
  }
  const char* value = std::getenv(env_var);
  const bool overridden = value != nullptr && value[0] != '\0';
  throw Error(Str(what, " '", file_name, "' not found; searched ", searched,
                  overridden ? Str(" (", env_var, " is set; unset it to use the built-in files)")
                             : Str(" (set ", env_var, " to the directory holding them)")));
}

}  // namespace thor
