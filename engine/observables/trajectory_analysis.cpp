#include "engine/observables/trajectory_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "engine/config/size_distribution.hpp"
#include "engine/io/atomic_file.hpp"
#include "engine/io/h5md.hpp"
#include "engine/io/hdf5_util.hpp"
#include "engine/observables/structure.hpp"

namespace froth {

namespace {

constexpr const char* position_path = "particles/all/position";

hdf5::File open_trajectory(const std::string& path, unsigned flags) {
  if (!std::filesystem::is_regular_file(path)) throw std::runtime_error("no trajectory file '" + path + "'");
  const hdf5::QuietErrors quiet;
  const hdf5::PropertyList access = hdf5::file_access();
  hdf5::File file(H5Fopen(path.c_str(), flags, access.id()), "open trajectory '" + path + "'");
  if (!hdf5::link_exists(file.id(), "h5md") || !hdf5::link_exists(file.id(), "particles/all"))
    throw std::runtime_error("'" + path + "' is not an H5MD trajectory with particles/all");
  return file;
}

// Frames of particles/all/position; 0 before the first frame is written (the element is created then).
std::size_t frames_in(hid_t file) {
  if (!hdf5::link_exists(file, std::string(position_path) + "/value")) return 0;
  const hdf5::Dataset value = hdf5::open_dataset(file, std::string(position_path) + "/value");
  return static_cast<std::size_t>(hdf5::dataset_dims(value.id()).at(0));
}

void require_periodic(hid_t file) {
  const hdf5::Group box = hdf5::open_group(file, "particles/all/box");
  const std::vector<std::string> boundary = hdf5::read_string_array_attribute(box.id(), "boundary");
  if (std::any_of(boundary.begin(), boundary.end(), [](const std::string& b) { return b != "periodic"; }))
    throw std::runtime_error("the trajectory's box is not periodic (a squeeze or push run?): no structure measures");
}

std::vector<double> particle_radii(hid_t file) {
  std::vector<double> radius = hdf5::read_whole<double>(file, "particles/all/radius", H5T_NATIVE_DOUBLE);
  if (radius.empty()) throw std::runtime_error("the trajectory has no particles/all/radius");
  for (double r : radius)
    if (!(r > 0) || !std::isfinite(r)) throw std::runtime_error("particles/all/radius holds a radius that is not positive");
  return radius;
}

// 2 a, a the number mean radius (the reference radius; the radius itself when they are equal).
double reference_diameter(const std::vector<double>& radii) {
  if (equal_radii(radii)) return 2 * radii.front();
  double sum = 0;
  for (double r : radii) sum += r;
  return 2 * sum / static_cast<double>(radii.size());
}

double mean_of(const std::vector<double>& values) {
  double sum = 0;
  for (double v : values) sum += v;
  return values.empty() ? 0 : sum / static_cast<double>(values.size());
}

double spread_of(const std::vector<double>& values, double mean) {
  double sum = 0;
  for (double v : values) sum += (v - mean) * (v - mean);
  return values.empty() ? 0 : std::sqrt(sum / static_cast<double>(values.size()));
}

// Replaces /observables/<name> with a fixed-size element: value [frames] or [frames, particles].
void write_element(hid_t file, const std::string& name, const std::vector<std::int64_t>& steps,
                   const std::vector<double>& times, hid_t value_type, std::optional<std::size_t> particles,
                   const std::vector<double>& values) {
  const std::string path = "observables/" + name;
  if (hdf5::link_exists(file, path)) hdf5::check(H5Ldelete(file, path.c_str(), H5P_DEFAULT), "replace " + path);
  const hdf5::Group group = hdf5::create_group(file, path);
  const hsize_t frames = steps.size();
  hdf5::write_dataset(group.id(), "step", H5T_STD_I64LE, H5T_NATIVE_INT64, {frames}, steps.data());
  hdf5::write_dataset(group.id(), "time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {frames}, times.data());
  std::vector<hsize_t> dims{frames};
  if (particles) dims.push_back(*particles);
  hdf5::write_dataset(group.id(), "value", value_type, H5T_NATIVE_DOUBLE, dims, values.data());
  const hdf5::Dataset time = hdf5::open_dataset(group.id(), "time");
  hdf5::write_string_attribute(time.id(), froth_unit_attribute, "time");
  const hdf5::Dataset value = hdf5::open_dataset(group.id(), "value");
  hdf5::write_string_attribute(value.id(), froth_unit_attribute, "1");
}

}  // namespace

std::size_t trajectory_frame_count(const std::string& path) {
  const hdf5::File file = open_trajectory(path, H5F_ACC_RDONLY);
  return frames_in(file.id());
}

TrajectorySnapshot read_trajectory_frame(const std::string& path, std::size_t index) {
  const hdf5::File file = open_trajectory(path, H5F_ACC_RDONLY);
  const hdf5::QuietErrors quiet;
  const std::size_t frames = frames_in(file.id());
  if (index >= frames)
    throw std::out_of_range("frame " + std::to_string(index) + " requested, the trajectory has " +
                            std::to_string(frames));
  require_periodic(file.id());
  TrajectorySnapshot snapshot;
  snapshot.index = index;
  snapshot.radii = particle_radii(file.id());
  snapshot.diameter = reference_diameter(snapshot.radii);
  const std::string position = position_path;
  snapshot.step = static_cast<std::int64_t>(hdf5::read_frame_values(file.id(), position + "/step", index).at(0));
  snapshot.time = hdf5::read_frame_values(file.id(), position + "/time", index).at(0);
  const std::vector<double> edges = hdf5::read_frame_values(file.id(), "particles/all/box/edges/value", index);
  if (edges.size() != 9) throw std::runtime_error("box/edges is not 3 x 3 per frame");
  snapshot.box_lengths = Vec3(edges[0], edges[4], edges[8]);
  const bool has_offset = hdf5::link_exists(file.id(), "observables/lees_edwards_offset/value");
  // Without the stored offset the tilt describes the same image lattice (offset flipped by Lx).
  snapshot.lees_edwards_offset =
      has_offset ? hdf5::read_frame_values(file.id(), "observables/lees_edwards_offset/value", index).at(0) : edges[3];
  if (hdf5::link_exists(file.id(), "observables/strain/value"))
    snapshot.strain = hdf5::read_frame_values(file.id(), "observables/strain/value", index).at(0);
  const std::vector<double> flat = hdf5::read_frame_values(file.id(), position + "/value", index);
  snapshot.positions.resize(flat.size() / 3);
  for (std::size_t i = 0; i < snapshot.positions.size(); ++i)
    snapshot.positions[i] = Vec3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
  if (snapshot.radii.size() != snapshot.positions.size())
    throw std::runtime_error("particles/all/radius holds " + std::to_string(snapshot.radii.size()) + " radii for " +
                             std::to_string(snapshot.positions.size()) + " particles");
  return snapshot;
}

LeesEdwardsBox snapshot_box(const TrajectorySnapshot& snapshot) {
  LeesEdwardsBox box(snapshot.box_lengths, 1.0);
  // offset = strain * Ly mod Lx, so strain = offset / Ly reproduces it (shifted into [0, Lx)).
  box.set_strain(snapshot.lees_edwards_offset / snapshot.box_lengths.y());
  return box;
}

FrameStructure analyze_snapshot(const TrajectorySnapshot& snapshot) {
  const LeesEdwardsBox box = snapshot_box(snapshot);
  const double d = snapshot.diameter;
  FrameStructure s;
  s.index = snapshot.index;
  s.step = snapshot.step;
  s.time = snapshot.time;
  s.strain = snapshot.strain;
  // Neighbour ranges scale with each pair's radii (1.5 d at equal radii, where these are the
  // one-diameter measures exactly).
  const std::vector<double> radii = snapshot.radii.empty() ? std::vector<double>(snapshot.positions.size(), d / 2)
                                                           : snapshot.radii;
  s.g_eta = local_correlation(snapshot.positions, box, radii);
  s.g_eta_mean = mean_of(s.g_eta);
  s.g_eta_std = spread_of(s.g_eta, s.g_eta_mean);
  s.q6 = steinhardt_q(snapshot.positions, box, radii, 6);
  s.q6_mean = mean_of(s.q6);
  s.crystalline_fraction = crystallinity(snapshot.positions, box, radii).fraction;
  // g(r) out to 3 d in bins of d / 50, or to just below half the smallest edge in a small box.
  const double r_max = std::min(3 * d, 0.499 * snapshot.box_lengths.minCoeff());
  const int bins = std::max(1, static_cast<int>(std::lround(50 * r_max / d)));
  const RadialDistribution rdf = radial_distribution(snapshot.positions, box, r_max, bins);
  const auto peak = std::max_element(rdf.g.begin(), rdf.g.end());
  if (peak != rdf.g.end()) {
    s.gr_peak_g = *peak;
    s.gr_peak_r = rdf.r[static_cast<std::size_t>(peak - rdf.g.begin())];
  }
  return s;
}

namespace {

// Values of /observables/<name>/value when it holds `expected` doubles, else all NaN: frames not
// analysed in this or an earlier --write stay NaN.
std::vector<double> existing_or_nan(hid_t file, const std::string& name, std::size_t expected) {
  const std::string path = "observables/" + name + "/value";
  if (hdf5::link_exists(file, path)) {
    std::vector<double> values = hdf5::read_whole<double>(file, path, H5T_NATIVE_DOUBLE);
    if (values.size() == expected) return values;
  }
  return std::vector<double>(expected, std::nan(""));
}

}  // namespace

void write_structure_observables(const std::string& path, const std::vector<FrameStructure>& frames) {
  if (frames.empty()) throw std::invalid_argument("no analysed frames to write");
  const std::size_t n = frames.front().q6.size();
  write_file_atomically(path, [&](const std::string& temporary) {
    std::filesystem::copy_file(path, temporary, std::filesystem::copy_options::overwrite_existing);
    const hdf5::File file = open_trajectory(temporary, H5F_ACC_RDWR);
    const hdf5::QuietErrors quiet;
    // One entry per trajectory frame, with the positions' step and time, so readers that index
    // observables by frame (MDAnalysis) keep working after a partial analysis.
    const std::string position = position_path;
    const auto steps = hdf5::read_whole<std::int64_t>(file.id(), position + "/step", H5T_NATIVE_INT64);
    const auto times = hdf5::read_whole<double>(file.id(), position + "/time", H5T_NATIVE_DOUBLE);
    const std::size_t count = steps.size();
    std::vector<double> g_eta_mean = existing_or_nan(file.id(), "g_eta_mean", count);
    std::vector<double> g_eta_std = existing_or_nan(file.id(), "g_eta_std", count);
    std::vector<double> q6_mean = existing_or_nan(file.id(), "q6_mean", count);
    std::vector<double> crystalline = existing_or_nan(file.id(), "crystalline_fraction", count);
    std::vector<double> q6 = existing_or_nan(file.id(), "q6", count * n);
    std::vector<double> g_eta = existing_or_nan(file.id(), "g_eta", count * n);
    for (const FrameStructure& f : frames) {
      if (f.q6.size() != n) throw std::invalid_argument("analysed frames differ in particle count");
      if (f.index >= count || steps[f.index] != f.step)
        throw std::invalid_argument("frame " + std::to_string(f.index) + " is not in the trajectory");
      g_eta_mean[f.index] = f.g_eta_mean;
      g_eta_std[f.index] = f.g_eta_std;
      q6_mean[f.index] = f.q6_mean;
      crystalline[f.index] = f.crystalline_fraction;
      if (f.g_eta.size() != n) throw std::invalid_argument("analysed frames differ in particle count");
      std::copy(f.q6.begin(), f.q6.end(), q6.begin() + static_cast<std::ptrdiff_t>(f.index * n));
      std::copy(f.g_eta.begin(), f.g_eta.end(), g_eta.begin() + static_cast<std::ptrdiff_t>(f.index * n));
    }
    write_element(file.id(), "g_eta_mean", steps, times, H5T_IEEE_F64LE, std::nullopt, g_eta_mean);
    write_element(file.id(), "g_eta_std", steps, times, H5T_IEEE_F64LE, std::nullopt, g_eta_std);
    write_element(file.id(), "q6_mean", steps, times, H5T_IEEE_F64LE, std::nullopt, q6_mean);
    write_element(file.id(), "crystalline_fraction", steps, times, H5T_IEEE_F64LE, std::nullopt, crystalline);
    write_element(file.id(), "q6", steps, times, H5T_IEEE_F32LE, n, q6);
    write_element(file.id(), "g_eta", steps, times, H5T_IEEE_F32LE, n, g_eta);
    hdf5::check(H5Fflush(file.id(), H5F_SCOPE_LOCAL), "flush the trajectory");
  });
}

}  // namespace froth
