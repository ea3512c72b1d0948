#pragma once
// Scratch folders, fake workers and small cases for the robustness suite (issue 14).
#include <sys/mount.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/common/run_froth.hpp"
#include "tests/common/scratch_dir.hpp"

namespace froth::robustness {

namespace fs = std::filesystem;
using froth::testing::CommandOutput;
using froth::testing::run_command;
using froth::testing::run_froth;

struct Scratch : froth::testing::ScratchDir {
  explicit Scratch(const std::string& name) : ScratchDir("froth_test_robust_", name) {}
  // Unmounted before the base removes the folder.
  ~Scratch() {
    for (const fs::path& mount_point : mounts) ::umount2(mount_point.c_str(), MNT_DETACH);
  }
  // A tmpfs of `size` (e.g. "64k") at DIR/name; empty string when this process may not mount.
  std::string mount_tmpfs(const std::string& name, const std::string& size) {
    const fs::path point = dir / name;
    fs::create_directories(point);
    const std::string options = "size=" + size;
    if (::mount("tmpfs", point.c_str(), "tmpfs", 0, options.c_str()) != 0) return "";
    mounts.push_back(point);
    return point.string();
  }
  std::vector<fs::path> mounts;
};

// Shell-quoted (paths here hold no quotes). Appended piecewise: GCC 12 warns falsely (-Wrestrict) on
// "'" + string + "'".
inline std::string quoted(const fs::path& path) {
  std::string text(1, '\'');
  text.append(path.string()).push_back('\'');
  return text;
}

inline std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// A fake `froth run`: appends "<case folder name>" to RUNS_LOG (one line per computation) and to
// RUNS_LOG.clashes if another worker is in the same folder at that moment, sleeps,
// then writes result.json with eta_r = 1 + 2.5 phi and the folder's name as case_id (the driver's
// case folders are named by case_id). BEHAVIOUR: ok | bad_eta_once (eta_r "abc" on the first
// attempt) | wrong_case_once (another resolved case on the first attempt) | cannot_run (exit 3).
inline std::string fake_worker(const fs::path& runs_log, const std::string& behaviour, double sleep_seconds) {
  return R"(#!/bin/bash
case_file=$2; out=$4; id=$(basename "$out")
phi=$(grep -o '"phi": *[0-9.e-]*' "$case_file" | head -1 | sed 's/.*: *//')
echo "$id" >> ')" + runs_log.string() + R"('
# Two workers in one case folder at once would be the clash the case folder lock prevents.
[ -e "$out/running" ] && echo "$id" >> ')" + runs_log.string() + R"(.clashes'
touch "$out/running"
sleep )" + std::to_string(sleep_seconds) + R"(
rm -f "$out/running"
behaviour=)" + behaviour + R"(
if [ "$behaviour" = cannot_run ]; then echo "froth run: I/O failure: No space left on device" >&2; exit 3; fi
eta=$(awk "BEGIN{print 1 + 2.5*$phi}")
extra=""
if [ ! -f "$out/attempted" ]; then
  touch "$out/attempted"
  [ "$behaviour" = bad_eta_once ] && eta='"abc"'
  [ "$behaviour" = wrong_case_once ] && extra=', "case": {"scene": "another case"}'
fi
echo "{\"status\": \"ok\", \"case_id\": \"$id\", \"eta_r\": $eta$extra}" > "$out/result.json.tmp"
mv "$out/result.json.tmp" "$out/result.json"
)";
}

inline std::string campaign(const std::string& name, const std::string& phis) {
  return R"({"name": ")" + name + R"(", "base": {"scene": "shear", "particles": {"kind": "bubble", "count": 100},
  "run": {"strain": 1}}, "sweeps": [{"particles.phi": [)" + phis + R"(]}]})";
}

// A real shear case that runs in well under a second.
inline std::string small_shear_case(double phi = 0.3) {
  return R"({"scene": "shear", "seed": 1, "particles": {"kind": "bubble", "phi": )" + std::to_string(phi) +
         R"(, "count": 100}, "run": {"dt": 0.01, "strain": 0.3, "sample_every": 5, "steady_from": 0.1, "block_strain": 0.1}})";
}

}  // namespace froth::robustness
