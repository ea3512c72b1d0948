#pragma once
// What the case needs from a configuration file named by `particles.from` (physics.md 13): its
// content hash (which enters the case_id; the path does not), particle count, box and radius.
// The positions themselves are read by the scene (engine/config/configuration.hpp for froth's own
// format).
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace froth::case_file {

// FNV-1a, 64 bit (offset basis 14695981039346656037, prime 1099511628211): small, documented,
// identical on every platform. Used for case_id and for `particles.from_hash`.
std::uint64_t fnv1a64(std::string_view bytes);
// 16 lower-case hex digits, zero padded.
std::string hex16(std::uint64_t value);

// The whole file's bytes; throws std::runtime_error if it cannot be read.
std::string read_bytes(const std::string& path);

struct ConfigurationSummary {
  int count = 0;
  std::vector<double> box_lengths;  // Lx, Ly, Lz
  std::optional<double> radius;     // if the file records one (froth: the reference radius)
  std::vector<double> radii;        // per particle, if the file gives unequal radii; else empty
};

// A summary with the positions: what a scene starts from (files other than froth's own, which
// engine/config/configuration.hpp reads with their checksum).
struct ConfigurationContent : ConfigurationSummary {
  std::vector<std::array<double, 3>> positions;
};

// Reads any of three formats, told apart by content:
// - froth configuration (what `froth config` writes): HDF5, root attribute format =
//   "froth-configuration", dataset `positions` [N][3], attributes `box_lengths` [3] and `radius`,
//   optional dataset `radii` [N];
// - H5MD: the particle group `all` (else the first) under /particles: `position` (a group whose
//   `value` is [T][N][3], or a fixed dataset [N][3]), `box/edges` ([3], or a group with `value`
//   [T][3]; the last frame counts) and, optionally, `radius` ([N] or a group with `value` [T][N]);
// - JSON: {"box_lengths": [Lx, Ly, Lz], "positions": [[x, y, z], ...], "radius": a (optional),
//   "radii": [a_1, ...] (optional)}.
// Equal radii in a file read as its radius. `bytes` are the file's content (already read for
// hashing). Throws std::runtime_error.
ConfigurationSummary summarize_configuration(const std::string& path, const std::string& bytes);
ConfigurationContent read_configuration(const std::string& path, const std::string& bytes);

// Whether the file is froth's own format (HDF5 with a root attribute `format`).
bool is_froth_configuration(const std::string& path, const std::string& bytes);

}  // namespace froth::case_file
