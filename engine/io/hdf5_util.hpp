#pragma once
// Small typed helpers over the HDF5 C API shared by the trajectory and checkpoint files.
#include <string>
#include <vector>

#include "engine/io/hdf5_handle.hpp"

namespace froth::hdf5 {

// True when every component of the '/'-separated `path` below `location` exists (H5Lexists alone
// fails on a missing intermediate group).
bool link_exists(hid_t location, const std::string& path);

Group open_group(hid_t location, const std::string& name);
// Creates missing intermediate groups of `name` too.
Group create_group(hid_t location, const std::string& name);
Group open_or_create_group(hid_t location, const std::string& name);
Dataset open_dataset(hid_t location, const std::string& name);

// File access for froth's files: HDF5 1.8+ format (checksummed metadata, readable by h5py), and file
// locking that is skipped where the file system does not support it (NFS, Lustre on clusters).
PropertyList file_access();

// Variable-length UTF-8 strings: h5py reads them as str.
Datatype variable_string_type();

void write_string_attribute(hid_t object, const std::string& name, const std::string& value);
void write_string_array_attribute(hid_t object, const std::string& name,
                                  const std::vector<std::string>& values);
void write_int_array_attribute(hid_t object, const std::string& name, const std::vector<int>& values);
std::string read_string_attribute(hid_t object, const std::string& name);
std::vector<int> read_int_array_attribute(hid_t object, const std::string& name);
std::vector<std::string> read_string_array_attribute(hid_t object, const std::string& name);

// Current extent of a dataset, one entry per dimension.
std::vector<hsize_t> dataset_dims(hid_t dataset);

// A contiguous dataset of `dims` holding `data` (may be null when the extent is empty).
void write_dataset(hid_t location, const std::string& name, hid_t file_type, hid_t memory_type,
                   const std::vector<hsize_t>& dims, const void* data);
// Reads the whole dataset into `data` as `memory_type`; the caller sized the buffer from dataset_dims.
void read_dataset(hid_t dataset, hid_t memory_type, void* data);

// Frame `index` of the dataset `name` (leading dimension = frames), every value converted to double.
std::vector<double> read_frame_values(hid_t location, const std::string& name, std::size_t index);

// The whole dataset `name` as `memory_type` (T must match it), flattened in row-major order.
template <typename T>
std::vector<T> read_whole(hid_t location, const std::string& name, hid_t memory_type) {
  const Dataset dataset = open_dataset(location, name);
  hsize_t elements = 1;
  for (hsize_t extent : dataset_dims(dataset.id())) elements *= extent;
  std::vector<T> values(elements);
  read_dataset(dataset.id(), memory_type, values.data());
  return values;
}

// A scalar dataset holding one string (no embedded NUL: HDF5 strings end at the first one).
void write_string_dataset(hid_t location, const std::string& name, const std::string& value);
std::string read_string_dataset(hid_t location, const std::string& name);

}  // namespace froth::hdf5
