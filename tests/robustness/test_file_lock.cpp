// The lock primitive (engine/io/file_lock.hpp): busy while held, named holder, released on
// destruction, stale locks of dead processes and of silent other hosts taken over, delegation by token.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdlib>
#include <ctime>

#include "engine/io/file_lock.hpp"
#include "tests/robustness/robustness_fixtures.hpp"

using namespace froth;
using namespace froth::robustness;

namespace {

void write_holder_file(const fs::path& path, const std::string& host, long pid, long ticks, const std::string& token = "t") {
  std::ofstream(path) << R"({"host": ")" << host << R"(", "pid": )" << pid << R"(, "process_start_ticks": )" << ticks
                      << R"(, "started_unix": 1700000000, "purpose": "test", "token": ")" << token << R"("})";
}

void age_file(const fs::path& path, int seconds) {
  struct timespec times[2];
  times[0].tv_sec = times[1].tv_sec = std::time(nullptr) - seconds;
  times[0].tv_nsec = times[1].tv_nsec = 0;
  ASSERT_EQ(::utimensat(AT_FDCWD, path.c_str(), times, 0), 0);
}

}  // namespace

TEST(FileLock, SecondTakerIsRefusedWithTheHolderNamedAndReleaseFreesIt) {
  const Scratch scratch("lock_basic");
  const fs::path path = scratch.dir / "x.lock";
  auto first = FileLock::try_acquire(path, "first");
  ASSERT_TRUE(std::holds_alternative<FileLock>(first));
  const auto second = FileLock::try_acquire(path, "second");
  ASSERT_TRUE(std::holds_alternative<LockHolder>(second));
  const LockHolder& holder = std::get<LockHolder>(second);
  EXPECT_EQ(holder.pid, ::getpid());
  EXPECT_EQ(holder.host, this_host_name());
  EXPECT_EQ(holder.purpose, "first");
  EXPECT_NE(holder.describe().find("pid " + std::to_string(::getpid())), std::string::npos);
  EXPECT_NE(holder.describe().find("UTC"), std::string::npos);
  std::get<FileLock>(first).release();
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(std::holds_alternative<FileLock>(FileLock::try_acquire(path, "third")));
}

TEST(FileLock, LockOfAProcessThatDiedIsTakenOver) {
  const Scratch scratch("lock_dead");
  const fs::path path = scratch.dir / "x.lock";
  const pid_t child = ::fork();
  if (child == 0) {
    auto lock = FileLock::try_acquire(path, "doomed");
    if (!std::holds_alternative<FileLock>(lock)) ::_exit(1);
    ::_exit(0);  // no destructor: the file stays, as after SIGKILL
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  ASSERT_TRUE(fs::exists(path));
  auto lock = FileLock::try_acquire(path, "heir");
  ASSERT_TRUE(std::holds_alternative<FileLock>(lock));
  EXPECT_EQ(FileLock::read_holder(path)->purpose, "heir");
}

TEST(FileLock, LiveHolderWithoutKernelLockStillCountsAndAReusedPidDoesNot) {
  const Scratch scratch("lock_pid");
  const fs::path path = scratch.dir / "x.lock";
  // A live process of this host (the parent), its start time unknown: alive, so busy, even though
  // it holds no fcntl lock (as on a mount without fcntl locks).
  write_holder_file(path, this_host_name(), ::getppid(), 0);
  EXPECT_TRUE(std::holds_alternative<LockHolder>(FileLock::try_acquire(path, "x")));
  // This very pid with another start time: the pid was reused, the holder is gone.
  write_holder_file(path, this_host_name(), ::getpid(), 1);
  EXPECT_TRUE(std::holds_alternative<FileLock>(FileLock::try_acquire(path, "x")));
}

TEST(FileLock, OtherHostHolderIsBusyUntilItsHeartbeatIsStale) {
  const Scratch scratch("lock_host");
  const fs::path path = scratch.dir / "x.lock";
  write_holder_file(path, "some-other-node", 12345, 0);
  const auto busy = FileLock::try_acquire(path, "x", {std::chrono::seconds(15), std::chrono::seconds(120)});
  ASSERT_TRUE(std::holds_alternative<LockHolder>(busy));
  EXPECT_EQ(std::get<LockHolder>(busy).host, "some-other-node");
  age_file(path, 600);
  EXPECT_TRUE(std::holds_alternative<FileLock>(FileLock::try_acquire(path, "x", {std::chrono::seconds(15), std::chrono::seconds(120)})));
}

TEST(FileLock, HeartbeatKeepsAHeldLockFresh) {
  const Scratch scratch("lock_heartbeat");
  const fs::path path = scratch.dir / "x.lock";
  auto lock = FileLock::try_acquire(path, "x", {std::chrono::seconds(1), std::chrono::seconds(120)});
  ASSERT_TRUE(std::holds_alternative<FileLock>(lock));
  age_file(path, 600);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  struct stat status {};
  ASSERT_EQ(::stat(path.c_str(), &status), 0);
  EXPECT_LT(std::difftime(std::time(nullptr), status.st_mtime), 10);
}

TEST(FileLock, TokenInTheEnvironmentMarksADelegate) {
  const Scratch scratch("lock_token");
  const fs::path path = scratch.dir / "x.lock";
  auto lock = FileLock::try_acquire(path, "driver");
  ASSERT_TRUE(std::holds_alternative<FileLock>(lock));
  ::unsetenv("FROTH_LOCK_TOKEN");
  EXPECT_FALSE(FileLock::held_by_token(path));
  ::setenv("FROTH_LOCK_TOKEN", "not-the-token", 1);
  EXPECT_FALSE(FileLock::held_by_token(path));
  ::setenv("FROTH_LOCK_TOKEN", std::get<FileLock>(lock).holder().token.c_str(), 1);
  EXPECT_TRUE(FileLock::held_by_token(path));
  ::unsetenv("FROTH_LOCK_TOKEN");
}
