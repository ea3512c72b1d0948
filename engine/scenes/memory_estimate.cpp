#include "engine/scenes/memory_estimate.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace froth {

namespace {

// Peak RSS of `froth run` (/usr/bin/time -v, 3 steps of dt 0.01, marginal N 4000 -> 16000, measured
// 2026-12-23 after the pair-block arrays stopped doubling and copying as they grow, bench/README.md
// "Where the memory goes"). One thread: bubbles phi 0.3 1.0 kB per particle, bubbles phi 0.5 1.3 kB,
// spheres phi 0.3 1.9 kB, spheres phi 0.5 2.7 kB and with trajectory and checkpoint every step 3.1 kB
// (the most). Two or more threads add the parallel assembly's per-pair self blocks and drives and the
// pair blocks' row-order copies: bubbles phi 0.5 2.5 kB, spheres phi 0.3 4.1 kB, spheres phi 0.5 with
// trajectory and checkpoint 7.0 kB (the most; before 2026-12-23 12.2 kB, twice the estimate then).
// The estimate takes no thread count, so it covers the threaded worst with a margin of ~1.1 (2.5 for
// one thread), and about 18 MB fixed rounded up. solver.preconditioner ssor keeps five more CG vectors
// (+0.24 kB per sphere, +0.12 per bubble), a predictor other than previous one or two solutions
// (+0.05 kB each), and solver.block_precision float saves 0.5-0.8 kB per sphere.
constexpr std::int64_t fixed_bytes = 24ll << 20;
constexpr std::int64_t bytes_per_particle = 8000;

std::optional<std::int64_t> read_number_file(const std::string& path) {
  std::ifstream in(path);
  std::string text;
  if (!(in >> text) || text == "max") return std::nullopt;
  try {
    return std::stoll(text);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::optional<std::int64_t> meminfo_available() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  std::int64_t kilobytes = 0;
  std::string unit;
  while (in >> key >> kilobytes >> unit)
    if (key == "MemAvailable:") return kilobytes * 1024;
  return std::nullopt;
}

std::optional<std::int64_t> cgroup_available() {
  // cgroup v2: this process's group is named in /proc/self/cgroup as "0::/path".
  std::ifstream in("/proc/self/cgroup");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("0::", 0) != 0) continue;
    const std::string dir = "/sys/fs/cgroup" + line.substr(3);
    const auto max = read_number_file(dir + "/memory.max");
    const auto current = read_number_file(dir + "/memory.current");
    if (max && current) return std::max<std::int64_t>(0, *max - *current);
  }
  return std::nullopt;
}

}  // namespace

std::int64_t estimated_memory_bytes(std::int64_t particle_count) {
  return fixed_bytes + bytes_per_particle * std::max<std::int64_t>(particle_count, 0);
}

std::int64_t estimated_memory_bytes(const Case& c) {
  return estimated_memory_bytes(c.particles.count.value_or(static_cast<int>(c.particles.positions.size())));
}

std::optional<std::int64_t> available_memory_bytes() {
  const auto system = meminfo_available();
  const auto group = cgroup_available();
  if (system && group) return std::min(*system, *group);
  return system ? system : group;
}

std::string format_bytes(std::int64_t bytes) {
  char text[32];
  const double value = static_cast<double>(bytes);
  if (value >= 1e9)
    std::snprintf(text, sizeof text, "%.2f GB", value / 1e9);
  else
    std::snprintf(text, sizeof text, "%.0f MB", value / 1e6);
  return text;
}

std::string memory_refusal(const Case& c, std::optional<std::int64_t> limit) {
  const std::int64_t needed = estimated_memory_bytes(c);
  const bool explicit_limit = limit.has_value();
  if (!limit) limit = available_memory_bytes();
  if (!limit || needed <= *limit) return "";
  std::ostringstream text;
  text << "not enough memory: the case needs about " << format_bytes(needed) << " ("
       << c.particles.count.value_or(0) << " particles), "
       << (explicit_limit ? "more than the limit of " : "more than the available ") << format_bytes(*limit)
       << (explicit_limit ? " (--max-memory / FROTH_MAX_MEMORY)" : " (MemAvailable / cgroup memory.max)");
  return text.str();
}

}  // namespace froth
