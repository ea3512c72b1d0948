#pragma once
// Restart files: the complete dynamic state of one run at one step, so that a resumed run continues
// bit for bit as if it had never stopped. Every double is stored as a native 64-bit dataset (no
// compression, no conversion), and a content checksum over all fields catches corruption that
// HDF5's own metadata checks cannot see (flipped bytes in raw data).
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/vec.hpp"

namespace froth {

struct Checkpoint {
  std::string case_id;
  std::int64_t step = 0;
  double time = 0;
  double strain = 0;
  double lees_edwards_offset = 0;
  Positions positions;
  Positions velocities;
  Positions spins;
  std::vector<Eigen::Vector3i> images;
  std::vector<double> lees_edwards_shift;
  std::string rng_state;        // text, no NUL characters
  std::string statistics_json;  // text, no NUL characters
  Eigen::VectorXd warm_start;   // the solver's last solution; may be empty
  // The warm-start predictor's last solutions, newest first (DynamicsState::solve_history); empty
  // with the default predictor, whose checkpoints then have exactly the fields (and the checksum)
  // they had before. Stored as the optional datasets solve_history_0, solve_history_1, ...
  std::vector<Eigen::VectorXd> solve_history;
};

// Atomic: writes "<path>.partial", fsyncs it and renames it onto `path`, so `path` is always either
// the previous checkpoint or the new one. Throws std::invalid_argument when the per-particle arrays
// disagree in length (positions, images and lees_edwards_shift must match; velocities and spins
// must match or be empty).
void write_checkpoint(const std::string& path, const Checkpoint& checkpoint);

// Throws std::runtime_error naming the path and the problem (missing, not HDF5 / truncated, not a
// froth checkpoint, unsupported format version, missing field, inconsistent shapes, checksum
// mismatch).
Checkpoint read_checkpoint(const std::string& path);

// The case a checkpoint belongs to, or nullopt when the file is missing or unreadable; cheap (reads
// one field, no checksum): read_checkpoint validates the rest.
std::optional<std::string> checkpoint_case_id(const std::string& path);

}  // namespace froth
