// A run directory: `config.json` (full config, seed, commit, command line) written when the run starts,
// `progress.csv` filled during it, and `summary.json` written atomically at the end with the status
// ("complete" or "diverged"). A directory without summary.json is an incomplete run.
#ifndef THOR_CORE_RUN_DIR_H_
#define THOR_CORE_RUN_DIR_H_

#include <cstdint>
#include <string>

#include "thor/core/error.h"
#include "thor/core/json_config.h"

namespace thor {

// A run directory another process is running in (it holds the directory's DirLock): nothing was read
// or written there. The thor command exits with kExitRunDirInUse for it, so that a sweep tells a run
// going on elsewhere from a failed one.
class RunDirInUse : public Error {
 public:
  explicit RunDirInUse(const std::string& what) : Error(what) {}
};
constexpr int kExitRunDirInUse = 75;  // EX_TEMPFAIL: try again later

class RunDir {
 public:
  // Creates `path` (and parents), clears a previous summary.json, writes config.json: `config`, the
  // seed, the commit, the vector ISA, the command line and the start time, plus each key of the object
  // `provenance` (what else made the run what it is, e.g. the shaping oracle's checksum).
  RunDir(const std::string& path, const Json& config, uint64_t seed, const std::string& command_line,
         const Json& provenance = Json::object());

  // An existing run directory, as it is (a run resuming in it).
  static RunDir Open(const std::string& path);

  const std::string& path() const { return path_; }
  std::string File(const std::string& name) const { return path_ + "/" + name; }

  // Writes summary.json with `summary` plus {"status": status}. Marks the run finished.
  void Finish(Json summary, const std::string& status) const;

  // True when `path` holds a finished run (summary.json with status "complete" or "diverged").
  static bool IsFinished(const std::string& path);
  // True when `path` holds a run that stopped on non-finite numbers (status "diverged").
  static bool IsDiverged(const std::string& path);

 private:
  RunDir() = default;
  std::string path_;
};

// Current UTC time as ISO 8601.
std::string UtcNow();

}  // namespace thor

#endif  // THOR_CORE_RUN_DIR_H_
