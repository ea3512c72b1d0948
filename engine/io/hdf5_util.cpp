#include "engine/io/hdf5_util.hpp"

#include <stdexcept>

namespace froth::hdf5 {

bool link_exists(hid_t location, const std::string& path) {
  const QuietErrors quiet;
  // Check each prefix "a", "a/b", "a/b/c" in turn.
  for (std::size_t end = path.find('/', 1);; end = path.find('/', end + 1)) {
    const std::string prefix = path.substr(0, end);
    if (!prefix.empty() && H5Lexists(location, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (end == std::string::npos) return true;
  }
}

Group open_group(hid_t location, const std::string& name) {
  return Group(H5Gopen2(location, name.c_str(), H5P_DEFAULT), "open group '" + name + "'");
}

Group create_group(hid_t location, const std::string& name) {
  const PropertyList link_creation(H5Pcreate(H5P_LINK_CREATE), "create a link creation list");
  check(H5Pset_create_intermediate_group(link_creation.id(), 1), "allow intermediate groups");
  return Group(H5Gcreate2(location, name.c_str(), link_creation.id(), H5P_DEFAULT, H5P_DEFAULT),
               "create group '" + name + "'");
}

Group open_or_create_group(hid_t location, const std::string& name) {
  return link_exists(location, name) ? open_group(location, name) : create_group(location, name);
}

Dataset open_dataset(hid_t location, const std::string& name) {
  return Dataset(H5Dopen2(location, name.c_str(), H5P_DEFAULT), "open dataset '" + name + "'");
}

PropertyList file_access() {
  PropertyList access(H5Pcreate(H5P_FILE_ACCESS), "create a file access list");
  check(H5Pset_libver_bounds(access.id(), H5F_LIBVER_V18, H5F_LIBVER_LATEST), "set the file format bounds");
  check(H5Pset_file_locking(access.id(), true, true), "set file locking");
  return access;
}

Datatype variable_string_type() {
  Datatype type(H5Tcopy(H5T_C_S1), "copy the string type");
  check(H5Tset_size(type.id(), H5T_VARIABLE), "make a variable-length string type");
  check(H5Tset_cset(type.id(), H5T_CSET_UTF8), "set the UTF-8 character set");
  return type;
}

namespace {

void replace_attribute(hid_t object, const std::string& name) {
  if (H5Aexists(object, name.c_str()) > 0) check(H5Adelete(object, name.c_str()), "delete attribute " + name);
}

}  // namespace

void write_string_attribute(hid_t object, const std::string& name, const std::string& value) {
  replace_attribute(object, name);
  const Datatype type = variable_string_type();
  const Dataspace space(H5Screate(H5S_SCALAR), "create a scalar dataspace");
  const Attribute attribute(H5Acreate2(object, name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT),
                            "create attribute " + name);
  const char* text = value.c_str();
  check(H5Awrite(attribute.id(), type.id(), &text), "write attribute " + name);
}

void write_string_array_attribute(hid_t object, const std::string& name,
                                  const std::vector<std::string>& values) {
  replace_attribute(object, name);
  const Datatype type = variable_string_type();
  const hsize_t count = values.size();
  const Dataspace space(H5Screate_simple(1, &count, nullptr), "create a dataspace");
  const Attribute attribute(H5Acreate2(object, name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT),
                            "create attribute " + name);
  std::vector<const char*> texts;
  for (const std::string& value : values) texts.push_back(value.c_str());
  check(H5Awrite(attribute.id(), type.id(), texts.data()), "write attribute " + name);
}

void write_int_array_attribute(hid_t object, const std::string& name, const std::vector<int>& values) {
  replace_attribute(object, name);
  const hsize_t count = values.size();
  const Dataspace space(values.size() == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &count, nullptr),
                        "create a dataspace");
  const Attribute attribute(
      H5Acreate2(object, name.c_str(), H5T_STD_I32LE, space.id(), H5P_DEFAULT, H5P_DEFAULT),
      "create attribute " + name);
  check(H5Awrite(attribute.id(), H5T_NATIVE_INT, values.data()), "write attribute " + name);
}

std::string read_string_attribute(hid_t object, const std::string& name) {
  const Attribute attribute(H5Aopen(object, name.c_str(), H5P_DEFAULT), "open attribute " + name);
  const Datatype type = variable_string_type();
  char* text = nullptr;
  check(H5Aread(attribute.id(), type.id(), &text), "read attribute " + name);
  std::string value = text == nullptr ? "" : text;
  H5free_memory(text);
  return value;
}

std::vector<int> read_int_array_attribute(hid_t object, const std::string& name) {
  const Attribute attribute(H5Aopen(object, name.c_str(), H5P_DEFAULT), "open attribute " + name);
  const Dataspace space(H5Aget_space(attribute.id()), "get the dataspace of attribute " + name);
  const hssize_t count = H5Sget_simple_extent_npoints(space.id());
  std::vector<int> values(static_cast<std::size_t>(count < 0 ? 0 : count));
  check(H5Aread(attribute.id(), H5T_NATIVE_INT, values.data()), "read attribute " + name);
  return values;
}

std::vector<std::string> read_string_array_attribute(hid_t object, const std::string& name) {
  const Attribute attribute(H5Aopen(object, name.c_str(), H5P_DEFAULT), "open attribute " + name);
  const Dataspace space(H5Aget_space(attribute.id()), "get the dataspace of attribute " + name);
  const hssize_t count = H5Sget_simple_extent_npoints(space.id());
  std::vector<char*> texts(static_cast<std::size_t>(count < 0 ? 0 : count), nullptr);
  const Datatype type = variable_string_type();
  check(H5Aread(attribute.id(), type.id(), texts.data()), "read attribute " + name);
  std::vector<std::string> values;
  for (char* text : texts) {
    values.emplace_back(text == nullptr ? "" : text);
    H5free_memory(text);
  }
  return values;
}

std::vector<hsize_t> dataset_dims(hid_t dataset) {
  const Dataspace space(H5Dget_space(dataset), "get a dataspace");
  const int rank = H5Sget_simple_extent_ndims(space.id());
  if (rank < 0) throw std::runtime_error("HDF5: cannot get the rank of a dataset");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  check(H5Sget_simple_extent_dims(space.id(), dims.data(), nullptr), "get the extent of a dataset");
  return dims;
}

void write_dataset(hid_t location, const std::string& name, hid_t file_type, hid_t memory_type,
                   const std::vector<hsize_t>& dims, const void* data) {
  const Dataspace space(dims.empty() ? H5Screate(H5S_SCALAR)
                                     : H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
                        "create the dataspace of " + name);
  const Dataset dataset(
      H5Dcreate2(location, name.c_str(), file_type, space.id(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      "create dataset " + name);
  if (H5Sget_simple_extent_npoints(space.id()) > 0)
    check(H5Dwrite(dataset.id(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write dataset " + name);
}

void read_dataset(hid_t dataset, hid_t memory_type, void* data) {
  const Dataspace space(H5Dget_space(dataset), "get a dataspace");
  if (H5Sget_simple_extent_npoints(space.id()) > 0)
    check(H5Dread(dataset, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "read a dataset");
}

std::vector<double> read_frame_values(hid_t location, const std::string& name, std::size_t index) {
  const Dataset dataset = open_dataset(location, name);
  const std::vector<hsize_t> dims = dataset_dims(dataset.id());
  if (dims.empty() || index >= dims[0]) throw std::runtime_error("'" + name + "' has no frame " + std::to_string(index));
  std::vector<hsize_t> start(dims.size(), 0), count = dims;
  start[0] = index;
  count[0] = 1;
  hsize_t elements = 1;
  for (std::size_t k = 1; k < dims.size(); ++k) elements *= dims[k];
  const Dataspace file_space(H5Dget_space(dataset.id()), "get a dataspace");
  check(H5Sselect_hyperslab(file_space.id(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
        "select frame of " + name);
  const Dataspace memory_space(H5Screate_simple(1, &elements, nullptr), "create a dataspace");
  std::vector<double> values(elements);
  check(H5Dread(dataset.id(), H5T_NATIVE_DOUBLE, memory_space.id(), file_space.id(), H5P_DEFAULT, values.data()),
        "read frame of " + name);
  return values;
}

void write_string_dataset(hid_t location, const std::string& name, const std::string& value) {
  if (value.find('\0') != std::string::npos)
    throw std::invalid_argument("HDF5: string for '" + name + "' contains a NUL character");
  const Datatype type = variable_string_type();
  const char* text = value.c_str();
  write_dataset(location, name, type.id(), type.id(), {}, &text);
}

std::string read_string_dataset(hid_t location, const std::string& name) {
  const Dataset dataset = open_dataset(location, name);
  const Datatype type = variable_string_type();
  char* text = nullptr;
  check(H5Dread(dataset.id(), type.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &text), "read dataset " + name);
  std::string value = text == nullptr ? "" : text;
  H5free_memory(text);
  return value;
}

}  // namespace froth::hdf5
