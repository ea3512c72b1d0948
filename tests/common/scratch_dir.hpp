#pragma once
// A fresh folder for one end-to-end test: under the system temp folder, named by the suite's prefix, the
// process id (parallel ctest runs never share one) and the test's name; removed when the test ends.
// Header only, like run_froth.hpp.
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <thread>

namespace froth::testing {

struct ScratchDir {
  std::filesystem::path dir;

  ScratchDir(const std::string& prefix, const std::string& name)
      : dir(std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid()) + "_" + name)) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  // Never throws (a destructor that throws aborts the whole suite): a process the test started may
  // still be writing here as it ends (slurmd closing a task's output), so removal is retried a few
  // times and a folder that stays is left in the temp folder.
  ~ScratchDir() {
    for (int attempt = 0; attempt < 5; ++attempt) {
      std::error_code error;
      std::filesystem::remove_all(dir, error);
      if (!error) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  // Writes `text` to DIR/name (creating its folders), executable on request; returns the path.
  std::filesystem::path write(const std::string& name, const std::string& text, bool executable = false) const {
    const std::filesystem::path path = dir / name;
    std::filesystem::create_directories(path.parent_path());
    std::ofstream(path) << text;
    if (executable)
      std::filesystem::permissions(path, std::filesystem::perms::owner_all, std::filesystem::perm_options::add);
    return path;
  }
};

}  // namespace froth::testing
