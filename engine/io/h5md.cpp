#include "engine/io/h5md.hpp"

#include <algorithm>
#include <array>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>

#include "engine/io/hdf5_util.hpp"

namespace froth {

namespace {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "Positions are written as packed doubles");
static_assert(sizeof(Eigen::Vector3i) == 3 * sizeof(int), "images are written as packed ints");

constexpr const char* particles_path = "particles/all";
constexpr const char* position_path = "particles/all/position";
constexpr const char* eta_r_parts_path = "observables/eta_r_parts";

// Small elements share chunks across frames (one chunk per ~64 KiB); per-particle elements get one
// chunk per frame, so appending a frame never rewrites an earlier one.
hsize_t chunk_frames_for(std::size_t frame_bytes) {
  const std::size_t target = 64 * 1024;
  return static_cast<hsize_t>(std::clamp<std::size_t>(target / std::max<std::size_t>(frame_bytes, 1), 1, 256));
}

std::vector<hsize_t> with_frames(hsize_t frames, const std::vector<hsize_t>& frame_shape) {
  std::vector<hsize_t> dims{frames};
  dims.insert(dims.end(), frame_shape.begin(), frame_shape.end());
  return dims;
}

hdf5::Dataset create_extensible(hid_t group, const std::string& name, hid_t file_type,
                                const std::vector<hsize_t>& frame_shape, int deflate_level) {
  const std::vector<hsize_t> dims = with_frames(0, frame_shape);
  std::vector<hsize_t> max_dims = dims;
  max_dims[0] = H5S_UNLIMITED;
  hsize_t frame_elements = 1;
  for (hsize_t extent : frame_shape) frame_elements *= extent;
  std::vector<hsize_t> chunk = with_frames(chunk_frames_for(frame_elements * H5Tget_size(file_type)), frame_shape);
  const int rank = static_cast<int>(dims.size());
  const hdf5::Dataspace space(H5Screate_simple(rank, dims.data(), max_dims.data()), "create a dataspace");
  const hdf5::PropertyList creation(H5Pcreate(H5P_DATASET_CREATE), "create a dataset creation list");
  hdf5::check(H5Pset_chunk(creation.id(), rank, chunk.data()), "set chunking of " + name);
  if (deflate_level > 0) {
    hdf5::check(H5Pset_shuffle(creation.id()), "set the shuffle filter");
    hdf5::check(H5Pset_deflate(creation.id(), static_cast<unsigned>(deflate_level)), "set deflate");
  }
  return hdf5::Dataset(
      H5Dcreate2(group, name.c_str(), file_type, space.id(), H5P_DEFAULT, creation.id(), H5P_DEFAULT),
      "create dataset " + name);
}

// Writes one frame at index `frame` of an extensible dataset, growing it by one frame.
void append_to(hid_t dataset, hsize_t frame, const std::vector<hsize_t>& frame_shape, hid_t memory_type,
               const void* data) {
  const std::vector<hsize_t> new_dims = with_frames(frame + 1, frame_shape);
  hdf5::check(H5Dset_extent(dataset, new_dims.data()), "extend a dataset");
  const hdf5::Dataspace file_space(H5Dget_space(dataset), "get a dataspace");
  std::vector<hsize_t> start(new_dims.size(), 0);
  start[0] = frame;
  const std::vector<hsize_t> count = with_frames(1, frame_shape);
  hdf5::check(H5Sselect_hyperslab(file_space.id(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
              "select a frame");
  const hdf5::Dataspace memory_space(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr),
                                     "create a dataspace");
  hdf5::check(H5Dwrite(dataset, memory_type, memory_space.id(), file_space.id(), H5P_DEFAULT, data),
              "write a frame");
}

void set_frames(hid_t dataset, hsize_t frames) {
  std::vector<hsize_t> dims = hdf5::dataset_dims(dataset);
  dims[0] = frames;
  hdf5::check(H5Dset_extent(dataset, dims.data()), "truncate a dataset");
}

// One H5MD time-dependent element: a group with step, time and value.
class TimeSeries {
 public:
  static TimeSeries create(hid_t file, const std::string& path, hid_t file_type,
                           const std::vector<hsize_t>& frame_shape, const std::string& unit, int deflate_level) {
    hdf5::Group group = hdf5::create_group(file, path);
    hdf5::Dataset step = create_extensible(group.id(), "step", H5T_STD_I64LE, {}, deflate_level);
    hdf5::Dataset time = create_extensible(group.id(), "time", H5T_IEEE_F64LE, {}, deflate_level);
    hdf5::write_string_attribute(time.id(), froth_unit_attribute, "time");
    hdf5::Dataset value = create_extensible(group.id(), "value", file_type, frame_shape, deflate_level);
    if (!unit.empty()) hdf5::write_string_attribute(value.id(), froth_unit_attribute, unit);
    return TimeSeries(std::move(group), std::move(step), std::move(time), std::move(value));
  }

  static TimeSeries open(hid_t file, const std::string& path) {
    hdf5::Group group = hdf5::open_group(file, path);
    hdf5::Dataset step = hdf5::open_dataset(group.id(), "step");
    hdf5::Dataset time = hdf5::open_dataset(group.id(), "time");
    hdf5::Dataset value = hdf5::open_dataset(group.id(), "value");
    return TimeSeries(std::move(group), std::move(step), std::move(time), std::move(value));
  }

  hsize_t frames() const { return frames_; }
  const std::vector<hsize_t>& frame_shape() const { return frame_shape_; }

  // Drops every frame whose step is >= `step`, so a resumed run never duplicates frames.
  void drop_from_step(std::int64_t step) {
    if (frames_ == 0 || last_step_ < step) return;
    const std::vector<std::int64_t> steps = read_steps();
    const auto first_dropped = std::find_if(steps.begin(), steps.end(), [step](std::int64_t s) { return s >= step; });
    const auto kept = static_cast<hsize_t>(first_dropped - steps.begin());
    for (const hdf5::Dataset* dataset : {&step_, &time_, &value_}) set_frames(dataset->id(), kept);
    frames_ = kept;
    last_step_ = kept == 0 ? 0 : steps[kept - 1];
  }

  void append(std::int64_t step, double time, hid_t memory_type, const void* data) {
    append_to(step_.id(), frames_, {}, H5T_NATIVE_INT64, &step);
    append_to(time_.id(), frames_, {}, H5T_NATIVE_DOUBLE, &time);
    append_to(value_.id(), frames_, frame_shape_, memory_type, data);
    ++frames_;
    last_step_ = step;
  }

 private:
  TimeSeries(hdf5::Group group, hdf5::Dataset step, hdf5::Dataset time, hdf5::Dataset value)
      : group_(std::move(group)), step_(std::move(step)), time_(std::move(time)), value_(std::move(value)) {
    const std::vector<hsize_t> dims = hdf5::dataset_dims(value_.id());
    frame_shape_.assign(dims.begin() + 1, dims.end());
    frames_ = dims[0];
    const hsize_t step_frames = hdf5::dataset_dims(step_.id())[0];
    const hsize_t time_frames = hdf5::dataset_dims(time_.id())[0];
    if (step_frames != frames_ || time_frames != frames_)
      keep_whole_frames(std::min({frames_, step_frames, time_frames}));
    if (frames_ > 0) last_step_ = read_steps().back();
  }

  // A run killed between the appends of one frame (step, then time, then value) leaves the element's
  // datasets of different lengths: the frames all three hold are whole, the torn one goes. It was
  // written after the checkpoint the run resumes from (frames are appended in step order), so the
  // resumed run writes it again.
  void keep_whole_frames(hsize_t whole) {
    for (const hdf5::Dataset* dataset : {&step_, &time_, &value_}) set_frames(dataset->id(), whole);
    frames_ = whole;
  }

  std::vector<std::int64_t> read_steps() const {
    std::vector<std::int64_t> steps(frames_);
    hdf5::read_dataset(step_.id(), H5T_NATIVE_INT64, steps.data());
    return steps;
  }

  hdf5::Group group_;
  hdf5::Dataset step_;
  hdf5::Dataset time_;
  hdf5::Dataset value_;
  std::vector<hsize_t> frame_shape_;
  hsize_t frames_ = 0;
  std::int64_t last_step_ = 0;
};

// What one element receives in one frame.
struct Entry {
  std::string path;
  hid_t file_type;
  std::vector<hsize_t> frame_shape;
  std::string unit;
  hid_t memory_type;
  const void* data;
};

std::array<double, 9> row_major(const Mat3& m) {
  std::array<double, 9> values{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) values[static_cast<std::size_t>(3 * i + j)] = m(i, j);
  return values;
}

// Paths of every time-dependent element in the file (groups holding both `step` and `value`).
std::vector<std::string> existing_series(hid_t file) {
  std::set<std::string> links;
  const auto collect = [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
    static_cast<std::set<std::string>*>(data)->insert(name);
    return 0;
  };
  hdf5::check(H5Lvisit(file, H5_INDEX_NAME, H5_ITER_INC, collect, &links), "list the objects of a trajectory");
  std::vector<std::string> paths;
  const std::string suffix = "/value";
  for (const std::string& link : links) {
    if (link.size() <= suffix.size() || link.compare(link.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    const std::string parent = link.substr(0, link.size() - suffix.size());
    if (links.count(parent + "/step") != 0) paths.push_back(parent);
  }
  return paths;
}

// Files written before froth_unit carried H5MD `unit` attributes that readers refuse; appending
// moves them to froth_unit so that the whole file follows one layout.
void move_unit_attribute(hid_t dataset) {
  if (H5Aexists(dataset, "unit") <= 0) return;
  const std::string unit = hdf5::read_string_attribute(dataset, "unit");
  hdf5::check(H5Adelete(dataset, "unit"), "remove a unit attribute");
  if (H5Aexists(dataset, froth_unit_attribute) <= 0) hdf5::write_string_attribute(dataset, froth_unit_attribute, unit);
}

void require_per_particle(std::size_t size, std::size_t particle_count, const std::string& what) {
  if (size != particle_count)
    throw std::invalid_argument("H5MD: " + what + " has " + std::to_string(size) + " entries for " +
                                std::to_string(particle_count) + " particles");
}

void require_observable_name(const std::string& name, std::set<std::string>& seen) {
  static const std::set<std::string> reserved{"strain", "stress", "eta_r", "eta_r_parts", "lees_edwards_offset",
                                              "particle_stress"};
  if (name.empty() || name.find('/') != std::string::npos || reserved.count(name) != 0 || !seen.insert(name).second)
    throw std::invalid_argument("H5MD: observable name '" + name + "' is empty, reserved, repeated or has a '/'");
}

}  // namespace

struct H5mdWriter::State {
  hdf5::File file;
  std::size_t particle_count = 0;
  H5mdOptions options;
  std::map<std::string, TimeSeries> series;
  // Names of the columns of eta_r_parts, fixed by the first frame (attribute `names` in the file).
  std::vector<std::string> eta_r_part_names;

  void create_layout(const std::vector<double>& radius, const std::vector<int>& species,
                     const std::string& creator_version) const {
    const hid_t root = file.id();
    const hdf5::Group h5md = hdf5::create_group(root, "h5md");
    hdf5::write_int_array_attribute(h5md.id(), "version", {1, 1});
    const hdf5::Group author = hdf5::create_group(h5md.id(), "author");
    hdf5::write_string_attribute(author.id(), "name", options.author);
    const hdf5::Group creator = hdf5::create_group(h5md.id(), "creator");
    hdf5::write_string_attribute(creator.id(), "name", "froth");
    hdf5::write_string_attribute(creator.id(), "version", creator_version);
    const hdf5::Group modules = hdf5::create_group(h5md.id(), "modules");
    const hdf5::Group units = hdf5::create_group(modules.id(), "units");
    hdf5::write_int_array_attribute(units.id(), "version", {1, 0});
    // Not SI: the case's absolute units (physics.md 1); "length" is the unit of particles.radius.
    // No dataset carries the H5MD `unit` attribute (readers such as MDAnalysis refuse unit strings
    // they cannot convert); each carries froth_unit instead, in the notation of this system.
    hdf5::write_string_attribute(units.id(), "system", units_system);
    hdf5::write_string_attribute(units.id(), "froth_units",
                                 "length, time, force: the case's own consistent units (length = the unit of "
                                 "particles.radius); 1: dimensionless. Per dataset in the attribute froth_unit.");

    const hdf5::Group particles = hdf5::create_group(root, "particles");
    const hdf5::Group all = hdf5::create_group(particles.id(), "all");
    const hsize_t n = particle_count;
    hdf5::write_dataset(all.id(), "species", H5T_STD_I32LE, H5T_NATIVE_INT, {n}, species.data());
    hdf5::write_dataset(all.id(), "radius", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n}, radius.data());
    const hdf5::Dataset radius_dataset = hdf5::open_dataset(all.id(), "radius");
    hdf5::write_string_attribute(radius_dataset.id(), froth_unit_attribute, "length");
    const hdf5::Group box = hdf5::create_group(all.id(), "box");
    hdf5::write_int_array_attribute(box.id(), "dimension", {3});
    const std::string boundary = options.periodic ? "periodic" : "none";
    hdf5::write_string_array_attribute(box.id(), "boundary", {boundary, boundary, boundary});
    hdf5::write_string_attribute(all.id(), "unwrapping",
                                 "unwrapped = position + image * diag(box/edges) + (lees_edwards_shift, 0, 0)");
  }

  void open_existing(const std::string& path) {
    if (!hdf5::link_exists(file.id(), "h5md") || !hdf5::link_exists(file.id(), std::string(particles_path) + "/species"))
      throw std::runtime_error("H5MD: '" + path + "' is not a froth trajectory");
    const hdf5::Dataset species = hdf5::open_dataset(file.id(), std::string(particles_path) + "/species");
    const std::vector<hsize_t> dims = hdf5::dataset_dims(species.id());
    if (dims.size() != 1 || dims[0] != particle_count)
      throw std::runtime_error("H5MD: '" + path + "' holds a different number of particles");
    for (const std::string& series_path : existing_series(file.id())) {
      for (const char* part : {"/time", "/value"})
        move_unit_attribute(hdf5::open_dataset(file.id(), series_path + part).id());
      series.emplace(series_path, TimeSeries::open(file.id(), series_path));
    }
    move_unit_attribute(hdf5::open_dataset(file.id(), std::string(particles_path) + "/radius").id());
    const hdf5::Group units = hdf5::open_group(file.id(), "h5md/modules/units");
    if (H5Aexists(units.id(), "system") <= 0) hdf5::write_string_attribute(units.id(), "system", units_system);
    if (series.count(eta_r_parts_path) != 0) {
      const hdf5::Group parts = hdf5::open_group(file.id(), eta_r_parts_path);
      eta_r_part_names = hdf5::read_string_array_attribute(parts.id(), "names");
    }
  }

  std::vector<Entry> entries(const TrajectoryFrame& frame, const std::array<double, 9>& edges,
                             const std::array<double, 9>& stress, const std::vector<double>& parts,
                             const std::vector<double>& particle_stress) const {
    const hsize_t n = particle_count;
    std::vector<Entry> list;
    const auto add = [&list](std::string path, hid_t file_type, std::vector<hsize_t> shape, std::string unit,
                             hid_t memory_type, const void* data) {
      list.push_back({std::move(path), file_type, std::move(shape), std::move(unit), memory_type, data});
    };
    const std::string all = particles_path;
    add(all + "/position", H5T_IEEE_F32LE, {n, 3}, "length", H5T_NATIVE_DOUBLE, frame.positions->data());
    if (frame.velocities != nullptr)
      add(all + "/velocity", H5T_IEEE_F32LE, {n, 3}, "length time-1", H5T_NATIVE_DOUBLE, frame.velocities->data());
    if (frame.images != nullptr) add(all + "/image", H5T_STD_I32LE, {n, 3}, "", H5T_NATIVE_INT, frame.images->data());
    if (frame.lees_edwards_shift != nullptr)
      add(all + "/lees_edwards_shift", H5T_IEEE_F64LE, {n}, "length", H5T_NATIVE_DOUBLE,
          frame.lees_edwards_shift->data());
    add(all + "/box/edges", H5T_IEEE_F64LE, {3, 3}, "length", H5T_NATIVE_DOUBLE, edges.data());
    add("observables/strain", H5T_IEEE_F64LE, {}, "1", H5T_NATIVE_DOUBLE, &frame.strain);
    add("observables/lees_edwards_offset", H5T_IEEE_F64LE, {}, "length", H5T_NATIVE_DOUBLE,
        &frame.lees_edwards_offset);
    add("observables/stress", H5T_IEEE_F64LE, {3, 3}, "force length-2", H5T_NATIVE_DOUBLE, stress.data());
    add("observables/eta_r", H5T_IEEE_F64LE, {}, "1", H5T_NATIVE_DOUBLE, &frame.eta_r);
    if (!parts.empty())
      add(eta_r_parts_path, H5T_IEEE_F64LE, {parts.size()}, "1", H5T_NATIVE_DOUBLE, parts.data());
    if (frame.particle_stress != nullptr)
      add("observables/particle_stress", H5T_IEEE_F32LE, {n, 3, 3}, "force length-2", H5T_NATIVE_DOUBLE,
          particle_stress.data());
    std::set<std::string> observable_names;
    for (const auto& [name, value] : frame.scalar_observables) {
      require_observable_name(name, observable_names);
      add("observables/" + name, H5T_IEEE_F64LE, {}, "1", H5T_NATIVE_DOUBLE, &value);
    }
    for (const auto& [name, values] : frame.particle_observables) {
      require_observable_name(name, observable_names);
      if (values == nullptr) throw std::invalid_argument("H5MD: particle observable '" + name + "' has no data");
      require_per_particle(values->size(), particle_count, "particle observable " + name);
      add("observables/" + name, H5T_IEEE_F32LE, {n}, "1", H5T_NATIVE_DOUBLE, values->data());
    }
    return list;
  }

  // The values of eta_r_parts in the order of eta_r_part_names; the first frame sets the names.
  std::vector<double> eta_r_part_values(const TrajectoryFrame& frame) {
    std::vector<std::string> names;
    std::vector<double> values;
    for (const auto& [name, value] : frame.eta_r_parts) {
      if (name.empty() || std::find(names.begin(), names.end(), name) != names.end())
        throw std::invalid_argument("H5MD: eta_r part name '" + name + "' is empty or repeated");
      names.push_back(name);
      values.push_back(value);
    }
    if (series.empty()) eta_r_part_names = names;
    else if (names != eta_r_part_names)
      throw std::invalid_argument("H5MD: the frame's eta_r_parts differ from the file's (names or order)");
    return values;
  }

  void validate(const TrajectoryFrame& frame) const {
    if (frame.positions == nullptr) throw std::invalid_argument("H5MD: a frame needs positions");
    require_per_particle(frame.positions->size(), particle_count, "positions");
    if (frame.velocities != nullptr) require_per_particle(frame.velocities->size(), particle_count, "velocities");
    if (frame.images != nullptr) require_per_particle(frame.images->size(), particle_count, "images");
    if (frame.lees_edwards_shift != nullptr)
      require_per_particle(frame.lees_edwards_shift->size(), particle_count, "lees_edwards_shift");
    if (frame.particle_stress != nullptr)
      require_per_particle(frame.particle_stress->size(), particle_count, "particle_stress");
  }

  // The first frame of a file fixes its elements; every later frame must fill exactly those.
  void match_layout(const std::vector<Entry>& list) {
    if (series.empty()) {
      for (const Entry& entry : list)
        series.emplace(entry.path, TimeSeries::create(file.id(), entry.path, entry.file_type, entry.frame_shape,
                                                      entry.unit, options.deflate_level));
      if (!eta_r_part_names.empty()) {
        const hdf5::Group parts = hdf5::open_group(file.id(), eta_r_parts_path);
        hdf5::write_string_array_attribute(parts.id(), "names", eta_r_part_names);
      }
      return;
    }
    std::set<std::string> wanted;
    for (const Entry& entry : list) wanted.insert(entry.path);
    for (const auto& [path, element] : series)
      if (wanted.count(path) == 0) throw std::invalid_argument("H5MD: the frame lacks '" + path + "', which the file has");
    for (const Entry& entry : list) {
      const auto found = series.find(entry.path);
      if (found == series.end())
        throw std::invalid_argument("H5MD: the frame has '" + entry.path + "', which the file lacks");
      if (found->second.frame_shape() != entry.frame_shape)
        throw std::invalid_argument("H5MD: '" + entry.path + "' has a different shape in the file");
    }
  }
};

H5mdWriter::H5mdWriter(const std::string& path, std::size_t particle_count, const std::vector<double>& radius,
                       const std::vector<int>& species, const std::string& creator_version, bool append,
                       const H5mdOptions& options)
    : state_(std::make_unique<State>()) {
  if (particle_count == 0) throw std::invalid_argument("H5MD: a trajectory needs at least one particle");
  require_per_particle(radius.size(), particle_count, "radius");
  require_per_particle(species.size(), particle_count, "species");
  state_->particle_count = particle_count;
  state_->options = options;
  const hdf5::QuietErrors quiet;
  const hdf5::PropertyList access = hdf5::file_access();
  if (append && std::filesystem::exists(path)) {
    if (reopen(path)) return;
    // A run killed in the middle of a write can leave a file HDF5 cannot open, or one whose
    // datasets it cannot read; keep it for inspection and start a new trajectory at the resumed
    // step rather than failing the restart (every later attempt would fail the same way).
    set_aside_path_ = path + ".unreadable";
    std::filesystem::rename(path, *set_aside_path_);
  }
  state_->file = hdf5::File(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.id()),
                            "create trajectory '" + path + "'");
  state_->create_layout(radius, species, creator_version);
}

bool H5mdWriter::reopen(const std::string& path) {
  const hdf5::QuietErrors quiet;
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDWR, hdf5::file_access().id());
  if (id < 0) return false;
  state_->file = hdf5::File(id, "open trajectory '" + path + "'");
  try {
    state_->open_existing(path);
    return true;
  } catch (const IoError&) {
    // HDF5 could not read part of it: close every handle before the file is set aside. (Another
    // case's trajectory, a different particle count, is not an I/O error and still fails.)
    auto fresh = std::make_unique<State>();
    fresh->particle_count = state_->particle_count;
    fresh->options = state_->options;
    state_ = std::move(fresh);
    return false;
  }
}

H5mdWriter::H5mdWriter(H5mdWriter&&) noexcept = default;
H5mdWriter& H5mdWriter::operator=(H5mdWriter&&) noexcept = default;
H5mdWriter::~H5mdWriter() = default;

void H5mdWriter::write_frame(const TrajectoryFrame& frame) {
  state_->validate(frame);
  const double lx = frame.box_lengths.x();
  const std::array<double, 9> edges{lx, 0, 0, frame.tilt, frame.box_lengths.y(), 0, 0, 0, frame.box_lengths.z()};
  const std::array<double, 9> stress = row_major(frame.stress);
  std::vector<double> particle_stress;
  if (frame.particle_stress != nullptr) {
    particle_stress.reserve(9 * frame.particle_stress->size());
    for (const Mat3& sigma : *frame.particle_stress)
      for (double value : row_major(sigma)) particle_stress.push_back(value);
  }
  const std::vector<double> parts = state_->eta_r_part_values(frame);
  const std::vector<Entry> list = state_->entries(frame, edges, stress, parts, particle_stress);
  const hdf5::QuietErrors quiet;
  state_->match_layout(list);
  for (const Entry& entry : list) {
    TimeSeries& element = state_->series.at(entry.path);
    element.drop_from_step(frame.step);
    element.append(frame.step, frame.time, entry.memory_type, entry.data);
  }
}

void H5mdWriter::flush() { hdf5::check(H5Fflush(state_->file.id(), H5F_SCOPE_LOCAL), "flush a trajectory"); }

std::size_t H5mdWriter::frame_count() const {
  const auto found = state_->series.find(position_path);
  return found == state_->series.end() ? 0 : static_cast<std::size_t>(found->second.frames());
}

}  // namespace froth
