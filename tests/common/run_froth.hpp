#pragma once
// Runs a shell command or the froth binary under test, capturing stdout and stderr together: the
// end-to-end tests check what a user would see. Header only (tests/common builds no test binary).
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <filesystem>
#include <string>
#include <vector>

namespace froth::testing {

struct CommandOutput {
  int code = -1;  // exit code, or -1 when the command did not exit normally
  std::string text;
};

inline CommandOutput run_command(const std::string& command) {
  CommandOutput output;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(::popen((command + " 2>&1").c_str(), "r"), ::pclose);
  if (!pipe) return output;
  char buffer[4096];
  while (const std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe.get())) output.text.append(buffer, n);
  const int status = ::pclose(pipe.release());
  output.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return output;
}

// `arguments` are shell-quoted by the caller.
inline CommandOutput run_froth(const std::string& arguments) {
  return run_command(std::string(FROTH_BINARY) + " " + arguments);
}

// Starts the froth binary in the background, stdout and stderr into `log`; the caller waits for it.
inline pid_t spawn_froth(const std::vector<std::string>& arguments, const std::filesystem::path& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::freopen(log.c_str(), "w", stdout);
    std::freopen(log.c_str(), "a", stderr);
    std::vector<std::string> args = {FROTH_BINARY};
    args.insert(args.end(), arguments.begin(), arguments.end());
    std::vector<char*> argv;
    for (auto& arg : args) argv.push_back(arg.data());
    argv.push_back(nullptr);
    ::execv(FROTH_BINARY, argv.data());
    ::_exit(127);
  }
  return pid;
}

}  // namespace froth::testing
