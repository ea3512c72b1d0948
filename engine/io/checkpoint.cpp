#include "engine/io/checkpoint.hpp"

#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <type_traits>

#include "engine/io/atomic_file.hpp"
#include "engine/io/hdf5_util.hpp"

namespace froth {

namespace {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "Positions are read and written as packed doubles");
static_assert(sizeof(Eigen::Vector3i) == 3 * sizeof(int), "images are read and written as packed ints");

constexpr const char* format_name = "froth checkpoint";
constexpr int format_version = 1;

// FNV-1a over every field in a fixed order, lengths included, so a swapped or shortened field fails too.
class ContentChecksum {
 public:
  void add_bytes(const void* data, std::size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    add_length(size);
    for (std::size_t i = 0; i < size; ++i) {
      hash_ ^= bytes[i];
      hash_ *= 1099511628211ULL;
    }
  }
  template <class T>
  void add(const T& value) requires std::is_arithmetic_v<T> { add_bytes(&value, sizeof value); }
  void add(const std::string& text) { add_bytes(text.data(), text.size()); }
  template <class T>
  void add(const std::vector<T>& values) { add_bytes(values.data(), values.size() * sizeof(T)); }
  void add(const Eigen::VectorXd& values) {
    add_bytes(values.data(), static_cast<std::size_t>(values.size()) * sizeof(double));
  }
  std::uint64_t value() const { return hash_; }

 private:
  void add_length(std::uint64_t length) {
    for (int byte = 0; byte < 8; ++byte) {
      hash_ ^= (length >> (8 * byte)) & 0xffU;
      hash_ *= 1099511628211ULL;
    }
  }
  std::uint64_t hash_ = 14695981039346656037ULL;
};

std::uint64_t content_checksum(const Checkpoint& c) {
  ContentChecksum sum;
  sum.add(c.case_id);
  sum.add(c.step);
  sum.add(c.time);
  sum.add(c.strain);
  sum.add(c.lees_edwards_offset);
  sum.add(c.positions);
  sum.add(c.velocities);
  sum.add(c.spins);
  sum.add(c.images);
  sum.add(c.lees_edwards_shift);
  sum.add(c.rng_state);
  sum.add(c.statistics_json);
  sum.add(c.warm_start);
  for (const Eigen::VectorXd& solution : c.solve_history) sum.add(solution);  // none: the old checksum
  return sum.value();
}

void require_consistent(const Checkpoint& c) {
  const std::size_t n = c.positions.size();
  const auto fail = [](const std::string& field) {
    throw std::invalid_argument("checkpoint: " + field + " does not have one entry per particle");
  };
  if (c.images.size() != n) fail("images");
  if (c.lees_edwards_shift.size() != n) fail("lees_edwards_shift");
  if (!c.velocities.empty() && c.velocities.size() != n) fail("velocities");
  if (!c.spins.empty() && c.spins.size() != n) fail("spins");
}

void write_scalar(hid_t file, const std::string& name, double value) {
  hdf5::write_dataset(file, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {}, &value);
}

void write_vectors(hid_t file, const std::string& name, const Positions& values) {
  hdf5::write_dataset(file, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {values.size(), 3}, values.data());
}

std::string solve_history_name(std::size_t k) { return "solve_history_" + std::to_string(k); }

Eigen::VectorXd vector_of(const std::vector<double>& values) {
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

void write_contents(const std::string& path, const Checkpoint& c) {
  const hdf5::PropertyList access = hdf5::file_access();
  const hdf5::File file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.id()),
                        "create checkpoint '" + path + "'");
  const hid_t root = file.id();
  hdf5::write_string_attribute(root, "format", format_name);
  hdf5::write_int_array_attribute(root, "format_version", {format_version});
  hdf5::write_string_dataset(root, "case_id", c.case_id);
  hdf5::write_dataset(root, "step", H5T_STD_I64LE, H5T_NATIVE_INT64, {}, &c.step);
  write_scalar(root, "time", c.time);
  write_scalar(root, "strain", c.strain);
  write_scalar(root, "lees_edwards_offset", c.lees_edwards_offset);
  write_vectors(root, "positions", c.positions);
  write_vectors(root, "velocities", c.velocities);
  write_vectors(root, "spins", c.spins);
  hdf5::write_dataset(root, "images", H5T_STD_I32LE, H5T_NATIVE_INT, {c.images.size(), 3}, c.images.data());
  hdf5::write_dataset(root, "lees_edwards_shift", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                      {c.lees_edwards_shift.size()}, c.lees_edwards_shift.data());
  hdf5::write_string_dataset(root, "rng_state", c.rng_state);
  hdf5::write_string_dataset(root, "statistics_json", c.statistics_json);
  hdf5::write_dataset(root, "warm_start", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                      {static_cast<hsize_t>(c.warm_start.size())}, c.warm_start.data());
  for (std::size_t k = 0; k < c.solve_history.size(); ++k)
    hdf5::write_dataset(root, solve_history_name(k), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                        {static_cast<hsize_t>(c.solve_history[k].size())}, c.solve_history[k].data());
  const std::uint64_t checksum = content_checksum(c);
  hdf5::write_dataset(root, "content_checksum", H5T_STD_U64LE, H5T_NATIVE_UINT64, {}, &checksum);
  hdf5::check(H5Fflush(root, H5F_SCOPE_GLOBAL), "flush checkpoint '" + path + "'");
}

// Opens `name`, checks its shape against `expected` (0 in `expected` = any length) and reads it.
std::vector<hsize_t> checked_dims(hid_t dataset, const std::string& name, std::vector<hsize_t> expected) {
  const std::vector<hsize_t> dims = hdf5::dataset_dims(dataset);
  bool matches = dims.size() == expected.size();
  for (std::size_t d = 0; matches && d < dims.size(); ++d) matches = expected[d] == 0 || dims[d] == expected[d];
  if (!matches) throw std::runtime_error("field '" + name + "' has an unexpected shape");
  return dims;
}

template <class T>
T read_scalar(hid_t file, const std::string& name, hid_t memory_type) {
  const hdf5::Dataset dataset = hdf5::open_dataset(file, name);
  checked_dims(dataset.id(), name, {});
  T value{};
  hdf5::read_dataset(dataset.id(), memory_type, &value);
  return value;
}

template <class Vector>
std::vector<Vector> read_triples(hid_t file, const std::string& name, hid_t memory_type) {
  const hdf5::Dataset dataset = hdf5::open_dataset(file, name);
  const std::vector<hsize_t> dims = checked_dims(dataset.id(), name, {0, 3});
  std::vector<Vector> values(dims[0]);
  hdf5::read_dataset(dataset.id(), memory_type, values.data());
  return values;
}

std::vector<double> read_doubles(hid_t file, const std::string& name) {
  const hdf5::Dataset dataset = hdf5::open_dataset(file, name);
  const std::vector<hsize_t> dims = checked_dims(dataset.id(), name, {0});
  std::vector<double> values(dims[0]);
  hdf5::read_dataset(dataset.id(), H5T_NATIVE_DOUBLE, values.data());
  return values;
}

void require_field(hid_t file, const std::string& name) {
  if (!hdf5::link_exists(file, name)) throw std::runtime_error("field '" + name + "' is missing");
}

Checkpoint read_contents(hid_t file) {
  if (H5Aexists(file, "format") <= 0 || hdf5::read_string_attribute(file, "format") != format_name)
    throw std::runtime_error("not a froth checkpoint (no format attribute '" + std::string(format_name) + "')");
  const std::vector<int> version = hdf5::read_int_array_attribute(file, "format_version");
  if (version.size() != 1 || version[0] != format_version)
    throw std::runtime_error("unsupported checkpoint format version");
  for (const char* name : {"case_id", "step", "time", "strain", "lees_edwards_offset", "positions", "velocities",
                           "spins", "images", "lees_edwards_shift", "rng_state", "statistics_json", "warm_start",
                           "content_checksum"})
    require_field(file, name);
  Checkpoint c;
  c.case_id = hdf5::read_string_dataset(file, "case_id");
  c.step = read_scalar<std::int64_t>(file, "step", H5T_NATIVE_INT64);
  c.time = read_scalar<double>(file, "time", H5T_NATIVE_DOUBLE);
  c.strain = read_scalar<double>(file, "strain", H5T_NATIVE_DOUBLE);
  c.lees_edwards_offset = read_scalar<double>(file, "lees_edwards_offset", H5T_NATIVE_DOUBLE);
  c.positions = read_triples<Vec3>(file, "positions", H5T_NATIVE_DOUBLE);
  c.velocities = read_triples<Vec3>(file, "velocities", H5T_NATIVE_DOUBLE);
  c.spins = read_triples<Vec3>(file, "spins", H5T_NATIVE_DOUBLE);
  c.images = read_triples<Eigen::Vector3i>(file, "images", H5T_NATIVE_INT);
  c.lees_edwards_shift = read_doubles(file, "lees_edwards_shift");
  c.rng_state = hdf5::read_string_dataset(file, "rng_state");
  c.statistics_json = hdf5::read_string_dataset(file, "statistics_json");
  const std::vector<double> warm_start = read_doubles(file, "warm_start");
  c.warm_start = vector_of(warm_start);
  for (std::size_t k = 0; hdf5::link_exists(file, solve_history_name(k)); ++k)
    c.solve_history.push_back(vector_of(read_doubles(file, solve_history_name(k))));
  try {
    require_consistent(c);
  } catch (const std::invalid_argument& error) {
    throw std::runtime_error(error.what());
  }
  if (read_scalar<std::uint64_t>(file, "content_checksum", H5T_NATIVE_UINT64) != content_checksum(c))
    throw std::runtime_error("content checksum mismatch (the file is corrupt)");
  return c;
}

hdf5::File open_for_reading(const std::string& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error("the file does not exist");
  if (H5Fis_hdf5(path.c_str()) <= 0) throw std::runtime_error("not an HDF5 file (truncated or corrupt)");
  const hdf5::PropertyList access = hdf5::file_access();
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, access.id());
  if (id < 0) throw std::runtime_error("HDF5 cannot open it (truncated or corrupt)");
  return hdf5::File(id, "open '" + path + "'");
}

}  // namespace

void write_checkpoint(const std::string& path, const Checkpoint& checkpoint) {
  require_consistent(checkpoint);
  write_file_atomically(path, [&checkpoint](const std::string& temporary) { write_contents(temporary, checkpoint); });
}

Checkpoint read_checkpoint(const std::string& path) {
  const hdf5::QuietErrors quiet;
  try {
    const hdf5::File file = open_for_reading(path);
    return read_contents(file.id());
  } catch (const std::exception& error) {
    throw std::runtime_error("cannot read checkpoint '" + path + "': " + error.what());
  }
}

std::optional<std::string> checkpoint_case_id(const std::string& path) {
  const hdf5::QuietErrors quiet;
  try {
    const hdf5::File file = open_for_reading(path);
    return hdf5::read_string_dataset(file.id(), "case_id");
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace froth
