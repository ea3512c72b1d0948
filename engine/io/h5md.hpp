#pragma once
// Trajectory files in H5MD 1.1 (https://nongnu.org/h5md/), named *.h5md, readable by h5py without
// options and by MDAnalysis' H5MD reader with convert_units=False (froth's units are the case's own,
// which no reader can convert: H5MD lets a dataset leave out the `unit` attribute, and froth does;
// each dataset with a dimension carries `froth_unit` instead, and /h5md/modules/units states the system).
//
// Layout (every time-dependent element is a group with `step` int64 [frames], `time` float64
// [frames] and `value` [frames, ...], chunked, extensible in frames, shuffle + deflate):
//   /h5md                          version = [1, 1]
//     author                       name
//     creator                      name = "froth", version = engine version
//     modules/units                version = [1, 0], system = "froth case units"
//   /particles/all                 (units below are froth_unit attributes, on `value` and `time`)
//     position                     float32 [frames, N, 3], unit "length", wrapped into the box
//     velocity                     float32 [frames, N, 3], unit "length time-1" (if given)
//     image                        int32 [frames, N, 3] (boundary crossings, no unit)
//     lees_edwards_shift           float64 [frames, N], unit "length"
//     species                      int32 [N], fixed
//     radius                       float64 [N], unit "length", fixed
//     box                          dimension = 3, boundary = ["periodic" x 3] (or "none" x 3)
//       edges                      float64 [frames, 3, 3], rows are edge vectors:
//                                  [[Lx, 0, 0], [tilt, Ly, 0], [0, 0, Lz]]
//   /observables
//     strain, eta_r                float64 [frames], unit "1"
//     lees_edwards_offset          float64 [frames], unit "length"
//     stress                       float64 [frames, 3, 3], unit "force length-2", [i][j] = Sigma_ij
//     eta_r_parts                  float64 [frames, parts], unit "1"; the element group's attribute
//                                  `names` names the columns (solvent, stresslet, lubrication, ...).
//                                  One element, not a subgroup per part: MDAnalysis' reader needs
//                                  every child of /observables to be an element.
//     particle_stress              float32 [frames, N, 3, 3], unit "force length-2" (optional)
//     <scalar observable>          float64 [frames], unit "1" (e.g. q6_mean)
//     <particle observable>        float32 [frames, N], unit "1" (e.g. q6)
//
// Unwrapping: with L = (Lx, Ly, Lz) the diagonal of box/edges,
//   unwrapped = position + image * L + (lees_edwards_shift, 0, 0)
// (element-wise product): a crossing of y also shifts x by the Lees-Edwards offset of that moment,
// which lees_edwards_shift accumulates (LeesEdwardsBox::wrap). The tilt in edges is the offset
// flipped into [-Lx/2, Lx/2); it describes the image lattice, not the unwrapping.
//
// The set of elements is fixed by the first frame written to a file; later frames must provide the
// same velocities/images/shift/particle_stress/observable names, or write_frame throws.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/core/vec.hpp"

namespace froth {

// The file name of a run's trajectory in its output folder, and the name runs before .h5md used.
inline constexpr const char* trajectory_file_name = "trajectory.h5md";
inline constexpr const char* legacy_trajectory_file_name = "trajectory.h5";
// The attribute naming a dataset's unit in the case's unit system (not H5MD's `unit`, see above).
inline constexpr const char* froth_unit_attribute = "froth_unit";
inline constexpr const char* units_system = "froth case units";

struct TrajectoryFrame {
  std::int64_t step = 0;
  double time = 0;
  double strain = 0;
  double lees_edwards_offset = 0;
  Vec3 box_lengths{0, 0, 0};
  double tilt = 0;
  const Positions* positions = nullptr;  // required
  const Positions* velocities = nullptr;
  const std::vector<Eigen::Vector3i>* images = nullptr;
  const std::vector<double>* lees_edwards_shift = nullptr;
  Mat3 stress = Mat3::Zero();  // particle stress Sigma_p (physics.md 7)
  double eta_r = 1;
  std::vector<std::pair<std::string, double>> eta_r_parts;
  const std::vector<Mat3>* particle_stress = nullptr;
  // Extension point: extra per-frame scalars (q6_mean...) and per-particle scalars (q6, g_eta...).
  std::vector<std::pair<std::string, double>> scalar_observables;
  std::vector<std::pair<std::string, const std::vector<double>*>> particle_observables;
};

struct H5mdOptions {
  bool periodic = true;       // false for the squeeze scene's open box: boundary "none"
  int deflate_level = 1;      // fast; shuffle does most of the work on float32
  std::string author = "froth";
};

class H5mdWriter {
 public:
  // Creates `path` (replacing it) or, with `append`, reopens it to continue after a restart (creating
  // it if missing, setting an unreadable one aside). Appending checks the particle count; frames whose
  // step is >= the first new frame's step (written after the checkpoint the run resumed from) are
  // dropped before it is written. A file written before froth_unit (H5MD `unit` attributes) is
  // brought to the current layout when appended to.
  H5mdWriter(const std::string& path, std::size_t particle_count, const std::vector<double>& radius,
             const std::vector<int>& species, const std::string& creator_version, bool append,
             const H5mdOptions& options = {});
  H5mdWriter(const H5mdWriter&) = delete;
  H5mdWriter& operator=(const H5mdWriter&) = delete;
  H5mdWriter(H5mdWriter&&) noexcept;
  H5mdWriter& operator=(H5mdWriter&&) noexcept;
  ~H5mdWriter();

  void write_frame(const TrajectoryFrame& frame);
  // Pushes everything written so far to the file, so a crash keeps the frames written before it.
  void flush();
  // Frames currently in the file.
  std::size_t frame_count() const;
  // Set when appending found a file HDF5 could not open or read (a run killed mid-write): it was
  // renamed to this path and a new trajectory started, which the caller should report as a warning.
  // (A frame torn between its datasets is dropped instead, keeping the file: see TimeSeries.)
  const std::optional<std::string>& set_aside_path() const { return set_aside_path_; }

 private:
  struct State;
  // Opens `path` to append to it; false (every handle closed) when HDF5 cannot open or read it.
  bool reopen(const std::string& path);
  std::unique_ptr<State> state_;
  std::optional<std::string> set_aside_path_;
};

}  // namespace froth
