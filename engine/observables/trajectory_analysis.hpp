#pragma once
// Structure of the frames of an H5MD trajectory (engine/io/h5md.hpp layout): reads a frame's
// positions and Lees-Edwards box, computes the physics.md 8 measures, and writes them back as H5MD
// time-dependent elements under /observables (what `froth analyze` does).
#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/vec.hpp"
#include "engine/geometry/box.hpp"

namespace froth {

// Frames in the trajectory (length of particles/all/position); throws std::runtime_error when the
// file is missing or is not a froth trajectory.
std::size_t trajectory_frame_count(const std::string& path);

// One frame as stored.
struct TrajectorySnapshot {
  std::size_t index = 0;
  std::int64_t step = 0;
  double time = 0;
  double strain = 0;
  double lees_edwards_offset = 0;
  Vec3 box_lengths{0, 0, 0};  // diagonal of box/edges
  double diameter = 0;        // reference diameter 2a, a the number mean of particles/all/radius
  std::vector<double> radii;  // particles/all/radius; empty: every particle has diameter / 2
  Positions positions;
};
// Throws std::out_of_range for an index past the last frame, std::runtime_error for a file without
// a periodic box or radii.
TrajectorySnapshot read_trajectory_frame(const std::string& path, std::size_t index);

// The box the frame's positions live in: lengths from the edges and a strain chosen so that
// lees_edwards_offset() equals the stored offset (the shear rate plays no part in the measures).
LeesEdwardsBox snapshot_box(const TrajectorySnapshot& snapshot);

struct FrameStructure {
  std::size_t index = 0;
  std::int64_t step = 0;
  double time = 0;
  double strain = 0;
  double g_eta_mean = 0;  // mean of the per-particle Eq. 6.1 correlation within 1.5 (a_i + a_j)
  double g_eta_std = 0;   // its spread over particles (population standard deviation)
  double q6_mean = 0;
  double crystalline_fraction = 0;
  double gr_peak_r = 0;   // position of the highest bin of g(r), length units
  double gr_peak_g = 0;   // its height
  std::vector<double> q6;    // per particle
  std::vector<double> g_eta; // per particle: the Eq. 6.1 correlation within 1.5 (a_i + a_j) (what snapshots colour by)
};
FrameStructure analyze_snapshot(const TrajectorySnapshot& snapshot);

// The elements write_structure_observables keeps, each with step/time/value and one entry per
// trajectory frame (the positions' step and time): g_eta_mean, g_eta_std, q6_mean,
// crystalline_fraction (float64 [frames]), q6 and g_eta (float32 [frames, N]).
inline const std::vector<std::string>& structure_observable_names() {
  static const std::vector<std::string> names{"g_eta_mean", "g_eta_std", "q6_mean", "crystalline_fraction", "q6",
                                              "g_eta"};
  return names;
}

// Stores `frames` in those elements at their frame index. Frames analysed by an earlier call keep
// their values; frames never analysed hold NaN. The file is rewritten through a copy renamed over
// it, so a crash leaves the old trajectory intact. Meant for finished runs: a run
// resumed into the same trajectory afterwards refuses frames that lack these elements.
void write_structure_observables(const std::string& path, const std::vector<FrameStructure>& frames);

}  // namespace froth
