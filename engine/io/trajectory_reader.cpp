#include "engine/io/trajectory_reader.hpp"

#include <filesystem>
#include <stdexcept>

#include "engine/io/hdf5_util.hpp"

namespace froth {

namespace {

constexpr const char* particles_path = "particles/all";
constexpr const char* observables_path = "observables";

std::vector<std::string> child_names(hid_t group) {
  std::vector<std::string> names;
  const auto collect = [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
    static_cast<std::vector<std::string>*>(data)->emplace_back(name);
    return 0;
  };
  hdf5::check(H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, nullptr, collect, &names), "list a group");
  return names;
}

std::size_t leading_extent(hid_t file, const std::string& dataset) {
  const hdf5::Dataset value = hdf5::open_dataset(file, dataset);
  return static_cast<std::size_t>(hdf5::dataset_dims(value.id()).at(0));
}

// Elements of /observables whose value is [frames, particles]: the per-particle fields.
std::vector<std::string> particle_observables(hid_t file, std::size_t particles) {
  std::vector<std::string> names;
  if (!hdf5::link_exists(file, observables_path)) return names;
  const hdf5::Group observables = hdf5::open_group(file, observables_path);
  for (const std::string& name : child_names(observables.id())) {
    const std::string value = std::string(observables_path) + "/" + name + "/value";
    if (!hdf5::link_exists(file, value)) continue;
    const hdf5::Dataset dataset = hdf5::open_dataset(file, value);
    const std::vector<hsize_t> dims = hdf5::dataset_dims(dataset.id());
    if (dims.size() == 2 && dims[1] == particles) names.push_back(name);
  }
  return names;
}

}  // namespace

TrajectoryReader::TrajectoryReader(const std::string& path) : path_(path) {
  if (!std::filesystem::is_regular_file(path)) throw std::runtime_error("no trajectory file '" + path + "'");
  const hdf5::QuietErrors quiet;
  const hdf5::PropertyList access = hdf5::file_access();
  file_ = hdf5::File(H5Fopen(path.c_str(), H5F_ACC_RDONLY, access.id()), "open trajectory '" + path + "'");
  const std::string all = particles_path;
  if (!hdf5::link_exists(file_.id(), "h5md") || !hdf5::link_exists(file_.id(), all + "/species"))
    throw std::runtime_error("'" + path + "' is not a froth trajectory (no h5md, particles/all/species)");
  species_ = hdf5::read_whole<int>(file_.id(), all + "/species", H5T_NATIVE_INT);
  radius_ = hdf5::read_whole<double>(file_.id(), all + "/radius", H5T_NATIVE_DOUBLE);
  layout_.particles = species_.size();
  const bool started = hdf5::link_exists(file_.id(), all + "/position/value");
  layout_.frames = started ? leading_extent(file_.id(), all + "/position/value") : 0;
  const hdf5::Group box = hdf5::open_group(file_.id(), all + "/box");
  layout_.periodic = hdf5::read_string_array_attribute(box.id(), "boundary").at(0) == "periodic";
  layout_.has_velocity = hdf5::link_exists(file_.id(), all + "/velocity/value");
  layout_.has_particle_stress = hdf5::link_exists(file_.id(), "observables/particle_stress/value");
  layout_.particle_observables = particle_observables(file_.id(), layout_.particles);
}

TrajectoryFrameData TrajectoryReader::frame(std::size_t index) const {
  if (index >= layout_.frames)
    throw std::out_of_range("frame " + std::to_string(index) + " requested, '" + path_ + "' has " +
                            std::to_string(layout_.frames));
  const hdf5::QuietErrors quiet;
  const hid_t file = file_.id();
  const std::string all = particles_path;
  TrajectoryFrameData frame;
  frame.step = static_cast<std::int64_t>(hdf5::read_frame_values(file, all + "/position/step", index).at(0));
  frame.time = hdf5::read_frame_values(file, all + "/position/time", index).at(0);
  const std::vector<double> edges = hdf5::read_frame_values(file, all + "/box/edges/value", index);
  if (edges.size() != 9) throw std::runtime_error("'" + path_ + "': box/edges is not 3 x 3 per frame");
  frame.lengths = {edges[0], edges[4], edges[8]};
  frame.tilt = edges[3];
  frame.position = hdf5::read_frame_values(file, all + "/position/value", index);
  if (layout_.has_velocity) frame.velocity = hdf5::read_frame_values(file, all + "/velocity/value", index);
  if (layout_.has_particle_stress)
    frame.particle_stress = hdf5::read_frame_values(file, "observables/particle_stress/value", index);
  for (const std::string& name : layout_.particle_observables)
    frame.particle_observables.push_back(hdf5::read_frame_values(file, "observables/" + name + "/value", index));
  return frame;
}

}  // namespace froth
