#pragma once
// A fresh folder for one end-to-end test: under the system temp folder, named by the suite's prefix, the
// process id (parallel ctest runs never share one) and the test's name; removed when the test ends.
// Header only, like run_froth.hpp.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace froth::testing {

struct ScratchDir {
  std::filesystem::path dir;

  ScratchDir(const std::string& prefix, const std::string& name)
      : dir(std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid()) + "_" + name)) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  ~ScratchDir() { std::filesystem::remove_all(dir); }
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
