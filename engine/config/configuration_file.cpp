// HDF5 storage of configurations (format described in configuration.hpp).
#include <hdf5.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/config/configuration.hpp"

namespace froth {
namespace {

constexpr const char* format_name = "froth-configuration";
constexpr std::int64_t format_version = 1;

// Owns one HDF5 identifier.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t), const std::string& what) : id_(id), close_(close) {
    if (id_ < 0) throw std::runtime_error("configuration file: " + what);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { close_(id_); }
  hid_t get() const { return id_; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

// HDF5 prints its error stack by default; our exceptions already say what failed.
class QuietErrors {
 public:
  QuietErrors() {
    H5Eget_auto2(H5E_DEFAULT, &function_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;
  ~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, function_, data_); }

 private:
  H5E_auto2_t function_ = nullptr;
  void* data_ = nullptr;
};

void check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("configuration file: " + what);
}

void write_attribute(hid_t file, const char* name, hid_t type, const void* data, hsize_t length = 1) {
  Handle space(H5Screate_simple(1, &length, nullptr), H5Sclose, "dataspace");
  Handle attribute(H5Acreate2(file, name, type, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                   std::string("cannot create attribute ") + name);
  check(H5Awrite(attribute.get(), type, data), std::string("cannot write attribute ") + name);
}

void write_double(hid_t file, const char* name, double value) {
  write_attribute(file, name, H5T_NATIVE_DOUBLE, &value);
}
void write_int(hid_t file, const char* name, std::int64_t value) {
  write_attribute(file, name, H5T_NATIVE_INT64, &value);
}

void write_string(hid_t file, const char* name, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
  check(H5Tset_size(type.get(), value.size()), "string size");
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "dataspace");
  Handle attribute(H5Acreate2(file, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose, std::string("cannot create attribute ") + name);
  check(H5Awrite(attribute.get(), type.get(), value.data()), "cannot write attribute");
}

std::vector<double> read_doubles(hid_t file, const char* name, hsize_t expected_length) {
  Handle attribute(H5Aopen(file, name, H5P_DEFAULT), H5Aclose, std::string("no attribute ") + name);
  Handle space(H5Aget_space(attribute.get()), H5Sclose, "dataspace");
  const hssize_t length = H5Sget_simple_extent_npoints(space.get());
  if (length != static_cast<hssize_t>(expected_length))
    throw std::runtime_error(std::string("configuration file: attribute ") + name + " has " +
                             std::to_string(length) + " values, expected " +
                             std::to_string(expected_length));
  std::vector<double> values(expected_length);
  check(H5Aread(attribute.get(), H5T_NATIVE_DOUBLE, values.data()),
        std::string("cannot read attribute ") + name);
  return values;
}

double read_double(hid_t file, const char* name) { return read_doubles(file, name, 1)[0]; }

std::int64_t read_int(hid_t file, const char* name) {
  Handle attribute(H5Aopen(file, name, H5P_DEFAULT), H5Aclose, std::string("no attribute ") + name);
  std::int64_t value = 0;
  check(H5Aread(attribute.get(), H5T_NATIVE_INT64, &value), std::string("cannot read ") + name);
  return value;
}

std::string read_string(hid_t file, const char* name) {
  Handle attribute(H5Aopen(file, name, H5P_DEFAULT), H5Aclose, std::string("no attribute ") + name);
  Handle type(H5Aget_type(attribute.get()), H5Tclose, "attribute type");
  if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) > 0)
    throw std::runtime_error(std::string("configuration file: attribute ") + name +
                             " is not a fixed-length string");
  std::string value(H5Tget_size(type.get()), '\0');
  check(H5Aread(attribute.get(), type.get(), value.data()), std::string("cannot read ") + name);
  while (!value.empty() && value.back() == '\0') value.pop_back();
  return value;
}

// Everything a reader uses, in a fixed byte order: a changed bit anywhere changes it.
std::string content_checksum(const InitialConfiguration& c) {
  std::uint64_t hash = 14695981039346656037ull;
  auto add = [&hash](const void* data, std::size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) hash = (hash ^ bytes[i]) * 1099511628211ull;
  };
  for (const auto& x : c.positions) {
    const double xyz[3] = {x.x(), x.y(), x.z()};
    add(xyz, sizeof xyz);
  }
  const double numbers[6] = {c.box_lengths.x(), c.box_lengths.y(), c.box_lengths.z(), c.radius, c.phi,
                             c.min_centre_distance};
  add(numbers, sizeof numbers);
  // Only files with radii hash them (and their min_surface_gap): files of one radius keep their checksum.
  if (!c.radii.empty()) {
    add(c.radii.data(), c.radii.size() * sizeof(double));
    add(&c.min_surface_gap, sizeof c.min_surface_gap);
  }
  const std::int64_t integers[3] = {static_cast<std::int64_t>(c.seed), c.base_count, c.replicate};
  add(integers, sizeof integers);
  add(c.cache_key.data(), c.cache_key.size());
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

// Dataset `radii` [N] (a size distribution's configuration only).
void write_radii(hid_t file, const InitialConfiguration& c, hid_t dataset_creation) {
  if (c.radii.size() != c.positions.size())
    throw std::runtime_error("configuration file: " + std::to_string(c.radii.size()) + " radii for " +
                             std::to_string(c.positions.size()) + " positions");
  const hsize_t n = c.radii.size();
  Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose, "dataspace");
  Handle dataset(H5Dcreate2(file, "radii", H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, dataset_creation, H5P_DEFAULT),
                 H5Dclose, "cannot create dataset radii");
  check(H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, c.radii.data()),
        "cannot write radii");
}

std::vector<double> read_radii(hid_t file, std::size_t count) {
  Handle dataset(H5Dopen2(file, "radii", H5P_DEFAULT), H5Dclose, "cannot open dataset radii");
  Handle space(H5Dget_space(dataset.get()), H5Sclose, "dataspace");
  hsize_t n = 0;
  if (H5Sget_simple_extent_ndims(space.get()) != 1 || H5Sget_simple_extent_dims(space.get(), &n, nullptr) < 0 ||
      n != count)
    throw std::runtime_error("configuration file: radii must hold one radius per position");
  std::vector<double> radii(n);
  if (n > 0)
    check(H5Dread(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, radii.data()),
          "cannot read radii");
  return radii;
}

void write_file(const std::string& path, const InitialConfiguration& c) {
  // Every object's creation time would otherwise be stored: keep the bytes a function of the content.
  Handle file_creation(H5Pcreate(H5P_FILE_CREATE), H5Pclose, "property list");
  check(H5Pset_obj_track_times(file_creation.get(), false), "track times");
  Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, file_creation.get(), H5P_DEFAULT), H5Fclose,
              "cannot create " + path);
  const hid_t f = file.get();
  const hsize_t dims[2] = {static_cast<hsize_t>(c.positions.size()), 3};
  Handle space(H5Screate_simple(2, dims, nullptr), H5Sclose, "dataspace");
  Handle dataset_creation(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "property list");
  check(H5Pset_obj_track_times(dataset_creation.get(), false), "track times");
  Handle dataset(H5Dcreate2(f, "positions", H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                            dataset_creation.get(), H5P_DEFAULT),
                 H5Dclose, "cannot create dataset positions");
  std::vector<double> flat;
  flat.reserve(3 * c.positions.size());
  for (const auto& x : c.positions) flat.insert(flat.end(), {x.x(), x.y(), x.z()});
  if (!flat.empty())
    check(H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, flat.data()),
          "cannot write positions");
  if (!c.radii.empty()) write_radii(f, c, dataset_creation.get());
  // The same dataset under H5MD's names, so readers of H5MD (particles.from) take the file as is.
  Handle group_creation(H5Pcreate(H5P_GROUP_CREATE), H5Pclose, "property list");
  check(H5Pset_obj_track_times(group_creation.get(), false), "track times");
  for (const char* name : {"particles", "particles/all", "particles/all/box"})
    Handle(H5Gcreate2(f, name, H5P_DEFAULT, group_creation.get(), H5P_DEFAULT), H5Gclose,
           std::string("cannot create group ") + name);
  check(H5Lcreate_hard(dataset.get(), ".", f, "particles/all/position", H5P_DEFAULT, H5P_DEFAULT),
        "cannot link particles/all/position");
  if (!c.radii.empty())
    check(H5Lcreate_hard(f, "radii", f, "particles/all/radius", H5P_DEFAULT, H5P_DEFAULT),
          "cannot link particles/all/radius");
  {
    const hsize_t three = 3;
    Handle edge_space(H5Screate_simple(1, &three, nullptr), H5Sclose, "dataspace");
    Handle edges(H5Dcreate2(f, "particles/all/box/edges", H5T_IEEE_F64LE, edge_space.get(),
                            H5P_DEFAULT, dataset_creation.get(), H5P_DEFAULT),
                 H5Dclose, "cannot create particles/all/box/edges");
    const double lengths[3] = {c.box_lengths.x(), c.box_lengths.y(), c.box_lengths.z()};
    check(H5Dwrite(edges.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, lengths),
          "cannot write box edges");
  }
  write_string(f, "format", format_name);
  write_int(f, "format_version", format_version);
  const double box[3] = {c.box_lengths.x(), c.box_lengths.y(), c.box_lengths.z()};
  write_attribute(f, "box_lengths", H5T_NATIVE_DOUBLE, box, 3);
  write_double(f, "radius", c.radius);
  write_double(f, "phi", c.phi);
  write_attribute(f, "seed", H5T_NATIVE_UINT64, &c.seed);
  write_int(f, "base_count", c.base_count);
  write_int(f, "replicate", c.replicate);
  write_double(f, "min_centre_distance", c.min_centre_distance);
  write_double(f, "mean_displacement_diameters", c.mean_displacement_diameters);
  write_int(f, "randomise_sweeps", c.randomise_sweeps);
  write_double(f, "acceptance", c.acceptance);
  write_int(f, "minimiser_iterations", c.minimiser_iterations);
  write_double(f, "mean_q6", c.mean_q6);
  write_double(f, "crystalline_fraction", c.crystalline_fraction);
  if (!c.radii.empty()) write_double(f, "min_surface_gap", c.min_surface_gap);
  if (!c.cache_key.empty()) write_string(f, "cache_key", c.cache_key);
  write_string(f, "content_checksum", content_checksum(c));
  check(H5Fflush(f, H5F_SCOPE_GLOBAL), "cannot flush " + path);
}

}  // namespace

void write_initial_configuration(const std::string& path, const InitialConfiguration& configuration) {
  const QuietErrors quiet;
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  try {
    write_file(temporary, configuration);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::filesystem::remove(temporary, error);
    throw std::runtime_error("configuration file: cannot rename into " + path);
  }
}

InitialConfiguration read_initial_configuration(const std::string& path) {
  const QuietErrors quiet;
  if (!std::filesystem::is_regular_file(path))
    throw std::runtime_error("configuration file: no such file " + path);
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
              path + " is not an HDF5 file");
  const hid_t f = file.get();
  if (H5Aexists(f, "format") <= 0 || read_string(f, "format") != format_name)
    throw std::runtime_error("configuration file: " + path + " is not a froth configuration");
  if (read_int(f, "format_version") != format_version)
    throw std::runtime_error("configuration file: " + path + " has an unknown format version");
  InitialConfiguration c;
  Handle dataset(H5Dopen2(f, "positions", H5P_DEFAULT), H5Dclose, "no dataset positions");
  Handle space(H5Dget_space(dataset.get()), H5Sclose, "dataspace");
  hsize_t dims[2] = {0, 0};
  if (H5Sget_simple_extent_ndims(space.get()) != 2 ||
      H5Sget_simple_extent_dims(space.get(), dims, nullptr) < 0 || dims[1] != 3)
    throw std::runtime_error("configuration file: positions must be N x 3");
  std::vector<double> flat(dims[0] * 3);
  if (!flat.empty())
    check(H5Dread(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, flat.data()),
          "cannot read positions");
  c.positions.resize(dims[0]);
  for (std::size_t i = 0; i < dims[0]; ++i)
    c.positions[i] = Vec3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
  const auto box = read_doubles(f, "box_lengths", 3);
  c.box_lengths = Vec3(box[0], box[1], box[2]);
  c.radius = read_double(f, "radius");
  c.phi = read_double(f, "phi");
  {
    Handle seed(H5Aopen(f, "seed", H5P_DEFAULT), H5Aclose, "no attribute seed");
    check(H5Aread(seed.get(), H5T_NATIVE_UINT64, &c.seed), "cannot read seed");
  }
  c.base_count = static_cast<int>(read_int(f, "base_count"));
  c.replicate = static_cast<int>(read_int(f, "replicate"));
  c.min_centre_distance = read_double(f, "min_centre_distance");
  c.mean_displacement_diameters = read_double(f, "mean_displacement_diameters");
  c.randomise_sweeps = static_cast<int>(read_int(f, "randomise_sweeps"));
  c.acceptance = read_double(f, "acceptance");
  c.minimiser_iterations = static_cast<int>(read_int(f, "minimiser_iterations"));
  c.mean_q6 = read_double(f, "mean_q6");
  c.crystalline_fraction = read_double(f, "crystalline_fraction");
  c.setup_seconds = 0;
  if (H5Lexists(f, "radii", H5P_DEFAULT) > 0) {
    c.radii = read_radii(f, c.positions.size());
    c.min_surface_gap = read_double(f, "min_surface_gap");
  } else {
    c.min_surface_gap = c.min_centre_distance - 2 * c.radius;
  }
  if (H5Aexists(f, "cache_key") > 0) c.cache_key = read_string(f, "cache_key");
  if (H5Aexists(f, "content_checksum") > 0) {
    if (read_string(f, "content_checksum") != content_checksum(c))
      throw std::runtime_error("configuration file: " + path + " is corrupt (its content checksum does not match)");
    c.checksum_verified = true;
  }
  return c;
}

}  // namespace froth
