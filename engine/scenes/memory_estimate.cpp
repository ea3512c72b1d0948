#include "engine/scenes/memory_estimate.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace froth {

namespace {

// Peak RSS of `froth run -t 1` (/usr/bin/time -v, 3 steps, 2026-12-16, bench/README.md "Memory
// estimate"): bubbles phi 0.3: 18.5 MB at N 4000, 36.8 MB at 16000 (1.5 kB per particle); bubbles
// phi 0.5: 20.5 / 44.7 MB (2.0 kB); spheres phi 0.5 with trajectory and checkpoint: 35.4 / 87.7 MB
// (4.4 kB, the most), about 18 MB fixed. The estimate takes the worst with a margin of ~1.4.
// solver.preconditioner ssor keeps five more CG vectors (+0.24 kB per sphere, +0.12 per bubble) and
// a predictor other than previous one or two solutions (+0.05 kB each): inside that margin
// (bench/README.md "Solver levers").
constexpr std::int64_t fixed_bytes = 24ll << 20;
constexpr std::int64_t bytes_per_particle = 6000;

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
