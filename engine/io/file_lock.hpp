#pragma once
// Advisory locks on a lock file, for resources that one process at a time may own: a results
// database (held by the `froth sweep` driver for its whole run) and a case folder (held by whoever
// computes the case, from writing case.json to ingesting result.json).
//
// A lock is two things at once, because neither alone holds everywhere froth runs:
//  * an O_EXCL lock file naming its holder (host, pid, process start time, start time, purpose,
//    token), which every file system honours, NFS and Lustre included;
//  * an open-file-description fcntl lock (F_OFD_SETLK) on that file, which the kernel drops when the
//    holder dies, so a crashed holder never leaves a lock that blocks forever on one host.
// The holder rewrites the file's mtime every `heartbeat` (a background thread).
//
// When the lock file exists, it is STALE (taken over) only if
//  * its holder is on this host and that process is gone (pid not alive, or alive with another
//    start time: the pid was reused), or
//  * its holder is on another host and its heartbeat is older than `stale_after` (the holder cannot
//    be asked; on a shared file system a crashed node's lock expires this way).
// Otherwise it is BUSY and try_acquire returns the holder, for a message naming it. On mounts where
// fcntl locks are unsupported (Lustre with -o noflock, NFS without lockd) the fcntl half is skipped and
// the lock file alone decides, by the rules above.
//
// Delegation: a holder may let a child process act under its lock (the sweep driver and its `froth
// run` worker). The child is given the lock's token in the environment variable FROTH_LOCK_TOKEN;
// FileLock::held_by_token(path) then tells it the lock is its parent's and it need not take it. The
// Slurm backend does the same with the token in the job's environment.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <variant>

namespace froth {

struct LockHolder {
  std::string host;
  std::int64_t pid = 0;
  std::int64_t process_start_ticks = 0;  // /proc/PID/stat field 22: tells a reused pid apart
  std::int64_t started_unix = 0;         // when the lock was taken
  std::string purpose;                   // e.g. "froth sweep campaign.json"
  std::string token;                     // random; hands the lock to a delegate (see above)

  // "host node7, pid 4242, since 2026-12-16 17:40:02 UTC (froth sweep a.json)"
  std::string describe() const;
};

struct LockTiming {
  std::chrono::seconds heartbeat{15};
  std::chrono::seconds stale_after{120};  // for holders on other hosts only
};

class FileLock {
 public:
  // Takes the lock at `path` (the file is created; its folder must exist), or returns the live holder.
  // Throws std::runtime_error when the file cannot be created or read (an I/O failure, not "busy").
  static std::variant<FileLock, LockHolder> try_acquire(const std::filesystem::path& path,
                                                        const std::string& purpose, LockTiming timing = {});

  // True when `path` is held and its token equals FROTH_LOCK_TOKEN in this process's environment.
  static bool held_by_token(const std::filesystem::path& path);

  // The holder recorded in a lock file, if it exists and is readable.
  static std::optional<LockHolder> read_holder(const std::filesystem::path& path);

  FileLock(FileLock&&) noexcept;
  FileLock& operator=(FileLock&&) noexcept;
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  ~FileLock();  // releases: stops the heartbeat, removes the file

  const LockHolder& holder() const;
  const std::filesystem::path& path() const;
  void release();

 private:
  struct State;
  explicit FileLock(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

// This machine's host name, as lock files record it.
std::string this_host_name();

}  // namespace froth
