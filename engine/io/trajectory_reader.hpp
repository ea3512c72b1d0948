#pragma once
// Reads froth's H5MD trajectories (engine/io/h5md.hpp layout) frame by frame, for the exporters
// (LAMMPS dump, XDMF) that turn them into what other tools open.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/io/hdf5_handle.hpp"

namespace froth {

// What a trajectory holds, known without reading any frame.
struct TrajectoryLayout {
  std::size_t particles = 0;
  std::size_t frames = 0;
  bool periodic = true;
  bool has_velocity = false;
  bool has_particle_stress = false;
  // Per-particle observables with value [frames, N] (q6, g_eta ...), in name order.
  std::vector<std::string> particle_observables;
};

struct TrajectoryFrameData {
  std::int64_t step = 0;
  double time = 0;
  std::array<double, 3> lengths{};  // diagonal of box/edges
  double tilt = 0;                  // box/edges [1][0]: the xy tilt of the image lattice
  std::vector<double> position;     // N x 3
  std::vector<double> velocity;     // N x 3, empty without velocities
  std::vector<double> particle_stress;  // N x 9, row-major Sigma_ij, empty without it
  std::vector<std::vector<double>> particle_observables;  // one N-vector per layout name
};

class TrajectoryReader {
 public:
  // Throws std::runtime_error naming `path` when it is missing or not a froth trajectory.
  explicit TrajectoryReader(const std::string& path);

  const std::string& path() const { return path_; }
  const TrajectoryLayout& layout() const { return layout_; }
  const std::vector<double>& radius() const { return radius_; }
  const std::vector<int>& species() const { return species_; }
  // Throws std::out_of_range past the last frame.
  TrajectoryFrameData frame(std::size_t index) const;

 private:
  std::string path_;
  hdf5::File file_;
  TrajectoryLayout layout_;
  std::vector<double> radius_;
  std::vector<int> species_;
};

}  // namespace froth
