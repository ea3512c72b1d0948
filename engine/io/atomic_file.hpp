#pragma once
// Files that readers never see half-written: write to a temporary beside the target, fsync it,
// rename it over the target (atomic on POSIX within one file system), fsync the directory so the
// rename itself survives a power cut. A crash at any point leaves either the old or the new file.
#include <functional>
#include <stdexcept>
#include <string>

namespace froth {

// A read or write of a file failed (disk full, read-only, I/O error): the environment's fault, never
// the case's. `froth run` reports it with exit 3 (engine/exit_codes.hpp) instead of a physics failure.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The temporary a write of `path` goes through ("<path>.partial"); a crash may leave it behind, and
// the next write of the same path simply replaces it.
std::string temporary_path_for(const std::string& path);

// Calls `write(temporary)` to fill the temporary, then fsyncs and renames it onto `path`. If `write`
// throws, the temporary is removed, the target is untouched and the exception propagates.
void write_file_atomically(const std::string& path, const std::function<void(const std::string&)>& write);

// For small text files such as result.json.
void write_text_atomically(const std::string& path, const std::string& text);

// Flushes a written file's data to the disk; throws std::runtime_error naming the path on failure.
void fsync_path(const std::string& path);

}  // namespace froth
