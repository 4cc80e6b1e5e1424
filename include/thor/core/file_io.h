// Crash-safe file output: results are written to a temporary file in the same directory, synced and
// renamed over the target, and the directory is synced after the rename, so that a reader never sees
// a half-written file and the new file survives a power loss once the call returns.
#ifndef THOR_CORE_FILE_IO_H_
#define THOR_CORE_FILE_IO_H_

#include <string>
#include <vector>

namespace thor {

// Writes `content` to `path` atomically (<path>.tmp.<pid> + fsync + rename + fsync of the directory).
// Throws thor::Error on failure.
void WriteFileAtomic(const std::string& path, const std::string& content);

// fsyncs the directory `path`, so that the entries renamed or created in it are on disk. Throws
// thor::Error on failure (a file system that cannot sync directories is not one).
void SyncDirectory(const std::string& path);

// Removes the temporaries WriteFileAtomic leaves in `dir` when its process dies mid-write
// (<name>.tmp.<pid> of a pid no longer running); a live process's are kept. Returns their names.
std::vector<std::string> RemoveStaleTemporaries(const std::string& dir);

// Reads a whole file. Throws thor::Error naming the path if it cannot be read.
std::string ReadFile(const std::string& path);

// Creates a directory and its parents; throws thor::Error on failure.
void MakeDirs(const std::string& path);

bool FileExists(const std::string& path);

}  // namespace thor

#endif  // THOR_CORE_FILE_IO_H_
