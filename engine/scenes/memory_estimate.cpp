#include "engine/scenes/memory_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>

#include "engine/core/parallel.hpp"

namespace froth {

namespace {

// ---- The measurements (bench/memory_estimate.py, 2026-12-23, engine 5fa095c; bench/README.md
// "Memory estimate") ----
// Marginal peak RSS of `froth run` (/usr/bin/time -v) from N 4000 to N 16000, three steps (dt 0.01;
// inertial 0.0005), in bytes per particle, at phi 0.1, 0.3, 0.5 and 0.6. Checked linear to N 64000
// (spheres phi 0.5: 2.69 and 6.65 kB from 16000 to 64000 against 2.64 and 6.69 from 4000 to 16000).
// "Threaded": two or more threads once the loops go parallel (N >= parallel_minimum_particles): the
// assembly then keeps each pair's self blocks and drive, and the matrix row-order copies of the pair
// blocks, so that sums do not depend on the thread count (four threads measured as two).
struct ByPhi {
  double at_01, at_03, at_05, at_06;
};

struct KindBytes {
  // euler (midpoint adds `midpoint`), block Jacobi, the previous solution as warm start, no frames.
  ByPhi serial, threaded;              // solver.block_precision double
  ByPhi serial_float, threaded_float;  // float pair blocks (and, with block Jacobi, float inverses)
  // No matrix: one figure for any thread count (the larger of one and two threads). Its peak is
  // while the case is set up, not in the steps, so frames written add to it unevenly: a table of its own.
  ByPhi inertial, inertial_with_frames;
  // Added by each of these, the most measured over phi and threads.
  double midpoint;     // the midpoint step's second evaluation and solve
  double ssor;         // its own CG vectors (five more)
  double ssor_float;   // and with float blocks also double inverses (SSOR needs D_i B_i = I exactly)
  double predictor;    // solver.predictor latest or linear: more kept solutions (measured: linear)
  double trajectory;   // trajectory frames, with or without checkpoints (every step or every second one)
  double checkpoint;   // checkpoint frames and no trajectory
};

constexpr KindBytes bubble_bytes{
    {730, 1040, 1360, 1480}, {910, 1570, 2300, 2810},
    {660, 900, 1130, 1270},  {830, 1380, 2110, 2430},
    {460, 780, 1200, 1010},  {1110, 1490, 1670, 1820},
    90, 210, 210, 90, 580, 300};
constexpr KindBytes sphere_bytes{
    {1370, 1960, 2640, 2980}, {2030, 4180, 6690, 7940},
    {1160, 1480, 1900, 2110}, {1680, 3360, 5310, 6340},
    {520, 1000, 1610, 1070},  {1310, 1740, 2010, 2210},
    120, 300, 400, 160, 530, 290};

// The fixed part: the intercepts of the same fits were 14.8-20.0 MiB (the binary, the libraries,
// HDF5, the configuration's set-up), 19.3-24.6 MiB with frames (HDF5's chunk caches of the frame
// datasets); a thread adds about 0.65 MB (its stack and malloc arena: four threads measured 1.3 MB
// above two).
constexpr std::int64_t fixed_bytes = 20ll << 20;
constexpr std::int64_t frames_fixed_bytes = 6ll << 20;
constexpr std::int64_t bytes_per_extra_thread = 1ll << 20;
// Over the measured bytes per particle: covers the levers measured one at a time and combined (midpoint
// + SSOR + linear predictor + frames every step: 1.01-1.08 x the sum of their parts), lognormal radii
// (sd / mean 0.15: up to 1.11 x one size) and the run-to-run spread of the measurements.
constexpr double per_particle_margin = 1.25;
// ---- end of the measurements ----

// Linear between the measured phi, the end segments' slopes outside them.
double at_phi(const ByPhi& bytes, double phi) {
  phi = std::max(phi, 0.0);
  auto line = [phi](double phi0, double b0, double phi1, double b1) {
    return b0 + (b1 - b0) * (phi - phi0) / (phi1 - phi0);
  };
  if (phi < 0.3) return line(0.1, bytes.at_01, 0.3, bytes.at_03);
  if (phi < 0.5) return line(0.3, bytes.at_03, 0.5, bytes.at_05);
  return line(0.5, bytes.at_05, 0.6, bytes.at_06);
}


bool writes_frames(const Case& c) { return c.output.trajectory_every > 0 || c.output.checkpoint_every > 0; }

// The measured bytes per particle of the case (no margin).
double bytes_per_particle(const Case& c, bool threaded) {
  const KindBytes& kind = c.is_bubble() ? bubble_bytes : sphere_bytes;
  const double phi = estimated_volume_fraction(c);
  if (c.run.integrator == "inertial") return at_phi(writes_frames(c) ? kind.inertial_with_frames : kind.inertial, phi);
  const bool single = c.solver.block_precision == "float";
  const ByPhi& implicit = single ? (threaded ? kind.threaded_float : kind.serial_float)
                                 : (threaded ? kind.threaded : kind.serial);
  double bytes = at_phi(implicit, phi);
  if (c.run.integrator == "midpoint") bytes += kind.midpoint;
  if (c.solver.preconditioner == "ssor") bytes += single ? kind.ssor_float : kind.ssor;
  if (c.solver.predictor != "previous") bytes += kind.predictor;
  if (c.output.trajectory_every > 0)
    bytes += kind.trajectory;
  else if (c.output.checkpoint_every > 0)
    bytes += kind.checkpoint;
  return bytes;
}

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

double estimated_volume_fraction(const Case& c) {
  if (c.particles.phi > 0 || c.particles.box_lengths.size() != 3) return c.particles.phi;
  const auto& box = c.particles.box_lengths;
  const double sphere = 4.0 / 3.0 * std::numbers::pi * std::pow(c.particles.radius, 3);
  return static_cast<double>(c.particle_count()) * sphere / (box[0] * box[1] * box[2]);
}

std::int64_t estimated_memory_bytes(const Case& c, int threads) {
  threads = std::max(threads, 1);
  const std::int64_t count = std::max<std::int64_t>(c.particle_count(), 0);
  const bool threaded = threads > 1 && count >= parallel_minimum_particles;
  const double per_particle = per_particle_margin * bytes_per_particle(c, threaded);
  return fixed_bytes + (writes_frames(c) ? frames_fixed_bytes : 0) + bytes_per_extra_thread * (threads - 1) +
         static_cast<std::int64_t>(std::ceil(per_particle * static_cast<double>(count)));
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

std::string memory_refusal(const Case& c, int threads, std::optional<std::int64_t> limit) {
  const std::int64_t needed = estimated_memory_bytes(c, threads);
  const bool explicit_limit = limit.has_value();
  if (!limit) limit = available_memory_bytes();
  if (!limit || needed <= *limit) return "";
  std::ostringstream text;
  text << "not enough memory: the case needs about " << format_bytes(needed) << " ("
       << c.particle_count() << " particles, " << std::max(threads, 1) << (threads > 1 ? " threads), " : " thread), ")
       << (explicit_limit ? "more than the limit of " : "more than the available ") << format_bytes(*limit)
       << (explicit_limit ? " (--max-memory / FROTH_MAX_MEMORY)" : " (MemAvailable / cgroup memory.max)");
  return text.str();
}

}  // namespace froth
