#include "engine/case/configuration_file.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace froth::case_file {
namespace {

constexpr std::string_view hdf5_signature("\x89HDF\r\n\x1a\n", 8);

[[noreturn]] void bad_file(const std::string& path, const std::string& why) {
  throw std::runtime_error("configuration file " + path + ": " + why);
}

// Per-particle radii as read: each positive and finite, one per particle. Equal radii are the file's
// radius (where it records none, or the same one), and leave `radii` empty.
void adopt_radii(ConfigurationContent& c, std::vector<double> radii, const std::string& path) {
  if (radii.size() != static_cast<std::size_t>(c.count))
    bad_file(path, "holds " + std::to_string(radii.size()) + " radii for " + std::to_string(c.count) + " particles");
  for (const double r : radii)
    if (!(r > 0) || !std::isfinite(r)) bad_file(path, "a radius is not positive and finite");
  if (radii.empty()) return;
  const bool equal = std::all_of(radii.begin(), radii.end(), [&](double r) { return r == radii.front(); });
  if (!equal) {
    c.radii = std::move(radii);
    return;
  }
  if (c.radius && *c.radius != radii.front())
    bad_file(path, "its radii all equal " + std::to_string(radii.front()) + ", not its radius " + std::to_string(*c.radius));
  c.radius = radii.front();
}

ConfigurationContent read_json(const std::string& bytes, const std::string& path) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(bytes);
  } catch (const nlohmann::json::parse_error& e) {
    bad_file(path, std::string("neither HDF5 nor valid JSON (") + e.what() + ")");
  }
  if (!doc.is_object() || !doc.contains("box_lengths") || !doc.contains("positions") || !doc["positions"].is_array())
    bad_file(path, "a JSON configuration needs box_lengths and positions");
  ConfigurationContent c;
  std::vector<double> radii;
  try {
    c.box_lengths = doc.at("box_lengths").get<std::vector<double>>();
    for (const auto& p : doc.at("positions")) {
      const auto xyz = p.get<std::vector<double>>();
      if (xyz.size() != 3) bad_file(path, "each position needs 3 numbers");
      c.positions.push_back({xyz[0], xyz[1], xyz[2]});
    }
    c.count = static_cast<int>(doc.at("positions").size());
    if (doc.contains("radius")) c.radius = doc.at("radius").get<double>();
    if (doc.contains("radii")) radii = doc.at("radii").get<std::vector<double>>();
  } catch (const nlohmann::json::exception& e) {
    bad_file(path, e.what());
  }
  if (doc.contains("radii")) adopt_radii(c, std::move(radii), path);
  return c;
}
// RAII for HDF5 identifiers.
class H5Handle {
 public:
  H5Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~H5Handle() {
    if (id_ >= 0) close_(id_);
  }
  H5Handle(const H5Handle&) = delete;
  H5Handle& operator=(const H5Handle&) = delete;
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

// HDF5 prints its error stack by default; here a failure is reported once, as an exception.
class QuietHdf5Errors {
 public:
  QuietHdf5Errors() {
    H5Eget_auto2(H5E_DEFAULT, &function_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5Errors() { H5Eset_auto2(H5E_DEFAULT, function_, data_); }
  QuietHdf5Errors(const QuietHdf5Errors&) = delete;
  QuietHdf5Errors& operator=(const QuietHdf5Errors&) = delete;

 private:
  H5E_auto2_t function_ = nullptr;
  void* data_ = nullptr;
};

bool link_exists(hid_t location, const std::string& name) {
  // Check each component: H5Lexists fails on a missing intermediate group.
  std::size_t pos = 0;
  while ((pos = name.find('/', pos + 1)) != std::string::npos)
    if (H5Lexists(location, name.substr(0, pos).c_str(), H5P_DEFAULT) <= 0) return false;
  return H5Lexists(location, name.c_str(), H5P_DEFAULT) > 0;
}

bool is_group(hid_t file, const std::string& name) {
  H5O_info_t info;
  return H5Oget_info_by_name(file, name.c_str(), &info, H5P_DEFAULT) >= 0 && info.type == H5O_TYPE_GROUP;
}

std::vector<hsize_t> dataset_dims(hid_t file, const std::string& name, const std::string& path) {
  const H5Handle dataset(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!dataset.valid()) bad_file(path, "cannot open dataset " + name);
  const H5Handle space(H5Dget_space(dataset.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) bad_file(path, "cannot read the shape of " + name);
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

// The last frame of a dataset of `frame_rank` dimensions, or of frames of them (rank + 1).
std::vector<double> read_last_frame(hid_t file, const std::string& name, int frame_rank, const std::string& path) {
  const auto dims = dataset_dims(file, name, path);
  const int rank = static_cast<int>(dims.size());
  if (rank != frame_rank && rank != frame_rank + 1) bad_file(path, name + " has an unexpected rank");
  std::vector<hsize_t> start(dims.size(), 0), count = dims;
  if (rank == frame_rank + 1) {
    if (dims[0] == 0) bad_file(path, name + " holds no frame");
    start[0] = dims[0] - 1;
    count[0] = 1;
  }
  const std::vector<hsize_t> frame_dims(count.end() - frame_rank, count.end());
  hsize_t total = 1;
  for (const auto n : frame_dims) total *= n;
  std::vector<double> values(total);
  const H5Handle dataset(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose);
  const H5Handle space(H5Dget_space(dataset.get()), H5Sclose);
  H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  const H5Handle memory(H5Screate_simple(frame_rank, frame_dims.data(), nullptr), H5Sclose);
  if (total > 0 &&
      H5Dread(dataset.get(), H5T_NATIVE_DOUBLE, memory.get(), space.get(), H5P_DEFAULT, values.data()) < 0)
    bad_file(path, "cannot read " + name);
  return values;
}

// Dimensions of the last frame of a time-dependent element, or of a fixed one.
std::vector<hsize_t> frame_dims(hid_t file, const std::string& name, int frame_rank, const std::string& path) {
  auto dims = dataset_dims(file, name, path);
  if (static_cast<int>(dims.size()) == frame_rank + 1) dims.erase(dims.begin());
  if (static_cast<int>(dims.size()) != frame_rank) bad_file(path, name + " has an unexpected rank");
  return dims;
}

std::vector<double> read_attribute(hid_t file, const char* name, std::size_t size, const std::string& path) {
  if (H5Aexists(file, name) <= 0) bad_file(path, std::string("no attribute ") + name);
  const H5Handle attribute(H5Aopen(file, name, H5P_DEFAULT), H5Aclose);
  const H5Handle space(H5Aget_space(attribute.get()), H5Sclose);
  if (H5Sget_simple_extent_npoints(space.get()) != static_cast<hssize_t>(size))
    bad_file(path, std::string("attribute ") + name + " has the wrong size");
  std::vector<double> values(size);
  if (H5Aread(attribute.get(), H5T_NATIVE_DOUBLE, values.data()) < 0)
    bad_file(path, std::string("cannot read attribute ") + name);
  return values;
}

std::string element_dataset(hid_t file, const std::string& name) {
  return is_group(file, name) ? name + "/value" : name;
}

herr_t first_group_name(hid_t, const char* name, const H5L_info_t*, void* out) {
  *static_cast<std::string*>(out) = name;
  return 1;  // stop at the first
}

int particle_count(hsize_t n, const std::string& path) {
  if (n > static_cast<hsize_t>(std::numeric_limits<int>::max())) bad_file(path, "too many particles");
  return static_cast<int>(n);
}

std::vector<std::array<double, 3>> as_positions(const std::vector<double>& flat) {
  std::vector<std::array<double, 3>> positions(flat.size() / 3);
  for (std::size_t i = 0; i < positions.size(); ++i) positions[i] = {flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]};
  return positions;
}

ConfigurationContent read_froth_hdf5(hid_t file, const std::string& path) {
  const auto dims = dataset_dims(file, "positions", path);
  if (dims.size() != 2 || dims[1] != 3) bad_file(path, "positions must be N x 3");
  ConfigurationContent c;
  c.count = particle_count(dims[0], path);
  c.positions = as_positions(read_last_frame(file, "positions", 2, path));
  c.box_lengths = read_attribute(file, "box_lengths", 3, path);
  c.radius = read_attribute(file, "radius", 1, path)[0];
  if (link_exists(file, "radii")) adopt_radii(c, read_last_frame(file, "radii", 1, path), path);
  return c;
}

ConfigurationContent read_h5md(hid_t file, const std::string& path) {
  std::string group = "all";
  if (!link_exists(file, "/particles/all")) {
    group.clear();
    const H5Handle particles(H5Gopen2(file, "/particles", H5P_DEFAULT), H5Gclose);
    H5Literate(particles.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, first_group_name, &group);
    if (group.empty()) bad_file(path, "/particles holds no particle group");
  }
  const std::string root = "/particles/" + group;
  if (!link_exists(file, root + "/position") || !link_exists(file, root + "/box/edges"))
    bad_file(path, root + " needs position and box/edges");
  const std::string position = element_dataset(file, root + "/position");
  const auto dims = frame_dims(file, position, 2, path);
  if (dims[1] != 3) bad_file(path, "positions need 3 components");
  ConfigurationContent c;
  c.count = particle_count(dims[0], path);
  c.positions = as_positions(read_last_frame(file, position, 2, path));
  c.box_lengths = read_last_frame(file, element_dataset(file, root + "/box/edges"), 1, path);
  if (c.box_lengths.size() != 3) bad_file(path, "box/edges needs 3 numbers");
  if (link_exists(file, root + "/radius"))
    adopt_radii(c, read_last_frame(file, element_dataset(file, root + "/radius"), 1, path), path);
  return c;
}

ConfigurationContent read_hdf5(const std::string& path) {
  const QuietHdf5Errors quiet;
  const H5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.valid()) bad_file(path, "cannot open as HDF5");
  if (H5Aexists(file.get(), "format") > 0) return read_froth_hdf5(file.get(), path);
  if (link_exists(file.get(), "/particles")) return read_h5md(file.get(), path);
  bad_file(path, "HDF5 but neither a froth configuration (attribute format) nor H5MD (/particles)");
}

}  // namespace

std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t hash = 14695981039346656037ULL;
  for (const unsigned char byte : bytes) {
    hash ^= byte;
    hash *= 1099511628211ULL;
  }
  return hash;
}

std::string hex16(std::uint64_t value) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(value));
  return text;
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) throw std::runtime_error("cannot read " + path);
  return bytes.str();
}

ConfigurationContent read_configuration(const std::string& path, const std::string& bytes) {
  ConfigurationContent c = bytes.compare(0, hdf5_signature.size(), hdf5_signature) == 0 ? read_hdf5(path)
                                                                                        : read_json(bytes, path);
  if (c.box_lengths.size() != 3) bad_file(path, "box_lengths needs 3 numbers");
  return c;
}

ConfigurationSummary summarize_configuration(const std::string& path, const std::string& bytes) {
  return read_configuration(path, bytes);
}

bool is_froth_configuration(const std::string& path, const std::string& bytes) {
  if (bytes.compare(0, hdf5_signature.size(), hdf5_signature) != 0) return false;
  const QuietHdf5Errors quiet;
  const H5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  return file.valid() && H5Aexists(file.get(), "format") > 0;
}

}  // namespace froth::case_file
