#include "engine/io/file_lock.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <mutex>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

namespace froth {
namespace fs = std::filesystem;

namespace {

[[noreturn]] void throw_errno(const std::string& what, const fs::path& path) {
  throw std::runtime_error(what + " " + path.string() + ": " + std::strerror(errno));
}

std::int64_t process_start_ticks(std::int64_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Field 2 (the command) is in parentheses and may hold spaces: count fields after the last ')'.
  const std::size_t close = text.rfind(')');
  if (close == std::string::npos) return 0;
  std::istringstream fields(text.substr(close + 2));
  std::string field;
  for (int index = 3; fields >> field; ++index)
    if (index == 22) return std::stoll(field);
  return 0;
}

bool process_alive(std::int64_t pid, std::int64_t start_ticks) {
  if (pid <= 0) return false;
  if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno != EPERM) return false;
  const std::int64_t now_ticks = process_start_ticks(pid);
  return start_ticks == 0 || now_ticks == 0 || now_ticks == start_ticks;
}

std::string random_token() {
  std::random_device device;
  std::ostringstream text;
  for (int i = 0; i < 4; ++i) text << std::hex << device();
  return text.str();
}

enum class KernelLock { taken, held_by_other, unsupported };

// An open-file-description lock: owned by this descriptor, dropped by the kernel when it is closed or
// the process dies; unlike classic POSIX locks not released when another descriptor of the file closes.
KernelLock kernel_lock(int fd) {
  struct flock lock {};
  lock.l_type = F_WRLCK;
  lock.l_whence = SEEK_SET;
  if (::fcntl(fd, F_OFD_SETLK, &lock) == 0) return KernelLock::taken;
  if (errno == EAGAIN || errno == EACCES) return KernelLock::held_by_other;
  return KernelLock::unsupported;  // ENOLCK, ENOSYS, EOPNOTSUPP, EINVAL: mounts without fcntl locks
}

std::string holder_text(const LockHolder& holder) {
  const nlohmann::json json = {{"host", holder.host},
                               {"pid", holder.pid},
                               {"process_start_ticks", holder.process_start_ticks},
                               {"started_unix", holder.started_unix},
                               {"purpose", holder.purpose},
                               {"token", holder.token}};
  return json.dump() + "\n";
}

std::optional<LockHolder> parse_holder(const std::string& text) {
  try {
    const nlohmann::json json = nlohmann::json::parse(text);
    LockHolder holder;
    holder.host = json.at("host").get<std::string>();
    holder.pid = json.at("pid").get<std::int64_t>();
    holder.process_start_ticks = json.value("process_start_ticks", std::int64_t{0});
    holder.started_unix = json.value("started_unix", std::int64_t{0});
    holder.purpose = json.value("purpose", std::string());
    holder.token = json.value("token", std::string());
    return holder;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::string read_fd(int fd) {
  std::string text;
  char buffer[1024];
  for (off_t offset = 0;;) {
    const ssize_t n = ::pread(fd, buffer, sizeof buffer, offset);
    if (n <= 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
    offset += n;
  }
  return text;
}

double age_seconds(const struct stat& status) {
  return std::difftime(std::time(nullptr), status.st_mtim.tv_sec);
}

bool same_file(const struct stat& a, const struct stat& b) { return a.st_dev == b.st_dev && a.st_ino == b.st_ino; }

}  // namespace

std::string this_host_name() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

std::string LockHolder::describe() const {
  char when[64] = "an unknown time";
  const std::time_t started = static_cast<std::time_t>(started_unix);
  std::tm utc{};
  if (started_unix > 0 && ::gmtime_r(&started, &utc)) std::strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S UTC", &utc);
  std::string text = "host " + host + ", pid " + std::to_string(pid) + ", since " + when;
  if (!purpose.empty()) text += " (" + purpose + ")";
  return text;
}

struct FileLock::State {
  fs::path path;
  int fd = -1;
  LockHolder holder;
  LockTiming timing;
  std::mutex mutex;
  std::condition_variable wake;
  bool stopping = false;
  std::thread heartbeat;

  void start_heartbeat() {
    heartbeat = std::thread([this] {
      std::unique_lock lock(mutex);
      while (!wake.wait_for(lock, timing.heartbeat, [this] { return stopping; }))
        ::futimens(fd, nullptr);  // a failed touch only ages the lock; the next one may succeed
    });
  }

  void release() {
    if (fd < 0) return;
    {
      const std::lock_guard lock(mutex);
      stopping = true;
    }
    wake.notify_all();
    if (heartbeat.joinable()) heartbeat.join();
    // Remove the file only while it is still ours: a holder that was judged stale and replaced must
    // not delete its successor's lock.
    struct stat mine {}, named {};
    if (::fstat(fd, &mine) == 0 && ::stat(path.c_str(), &named) == 0 && same_file(mine, named))
      ::unlink(path.c_str());
    ::close(fd);
    fd = -1;
  }
};

FileLock::FileLock(std::unique_ptr<State> state) : state_(std::move(state)) {}
FileLock::FileLock(FileLock&&) noexcept = default;
FileLock& FileLock::operator=(FileLock&& other) noexcept {
  if (this != &other) {
    release();
    state_ = std::move(other.state_);
  }
  return *this;
}
FileLock::~FileLock() { release(); }
const LockHolder& FileLock::holder() const { return state_->holder; }
const fs::path& FileLock::path() const { return state_->path; }
void FileLock::release() {
  if (state_) state_->release();
}

std::optional<LockHolder> FileLock::read_holder(const fs::path& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  return parse_holder(std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()));
}

bool FileLock::held_by_token(const fs::path& path) {
  const char* token = std::getenv("FROTH_LOCK_TOKEN");
  if (token == nullptr || *token == '\0') return false;
  const auto holder = read_holder(path);
  return holder && holder->token == token;
}

std::variant<FileLock, LockHolder> FileLock::try_acquire(const fs::path& path, const std::string& purpose,
                                                         LockTiming timing) {
  const std::string host = this_host_name();
  // A few rounds: each stale lock removed lets the next round create the file afresh.
  for (int round = 0; round < 4; ++round) {
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd >= 0) {
      auto state = std::make_unique<State>();
      state->path = path;
      state->fd = fd;
      state->timing = timing;
      state->holder = {host, ::getpid(), process_start_ticks(::getpid()), static_cast<std::int64_t>(std::time(nullptr)),
                       purpose, random_token()};
      if (kernel_lock(fd) == KernelLock::held_by_other) {
        // Someone opened the new file in the instant since it was created, and is taking it over.
        ::close(fd);
        continue;
      }
      const std::string text = holder_text(state->holder);
      if (::pwrite(fd, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size()) || ::fsync(fd) != 0) {
        const int saved = errno;
        ::unlink(path.c_str());
        ::close(fd);
        errno = saved;
        throw_errno("cannot write the lock file", path);
      }
      state->start_heartbeat();
      return FileLock(std::move(state));
    }
    if (errno != EEXIST) throw_errno("cannot create the lock file", path);

    const int existing = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
    if (existing < 0) {
      if (errno == ENOENT) continue;  // released meanwhile
      throw_errno("cannot open the lock file", path);
    }
    const KernelLock kernel = kernel_lock(existing);
    const std::optional<LockHolder> holder = parse_holder(read_fd(existing));
    struct stat status {};
    ::fstat(existing, &status);
    const bool heartbeat_stale = age_seconds(status) > static_cast<double>(timing.stale_after.count());
    bool stale = false;
    if (kernel != KernelLock::held_by_other) {
      if (!holder)
        stale = heartbeat_stale;  // being written this instant, or garbage long abandoned
      else if (holder->host == host)
        stale = !process_alive(holder->pid, holder->process_start_ticks);
      else
        stale = heartbeat_stale;
    }
    if (!stale) {
      ::close(existing);
      if (holder) return *holder;
      LockHolder unknown;
      unknown.host = "(unknown: the lock file " + path.string() + " names no holder)";
      return unknown;
    }
    // Remove the stale file, but only if the name still refers to the file judged stale.
    struct stat named {};
    if (::stat(path.c_str(), &named) == 0 && same_file(status, named)) ::unlink(path.c_str());
    ::close(existing);
  }
  throw std::runtime_error("cannot take the lock " + path.string() + ": it keeps changing hands");
}

}  // namespace froth
