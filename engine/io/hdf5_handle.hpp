#pragma once
// RAII ownership of HDF5 C API identifiers: each handle closes its id exactly once, so an exception
// thrown halfway through writing a file never leaks open objects (which would keep the file open).
#include <hdf5.h>

#include <stdexcept>
#include <string>
#include <utility>

#include "engine/io/atomic_file.hpp"

namespace froth::hdf5 {

template <herr_t (*close)(hid_t)>
class Handle {
 public:
  Handle() = default;
  // Takes ownership of `id`; a negative id (HDF5's failure value) throws with `what` in the message.
  Handle(hid_t id, const std::string& what) : id_(id) {
    if (id_ < 0) throw IoError("HDF5: cannot " + what);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, H5I_INVALID_HID)) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
    }
    return *this;
  }
  ~Handle() { reset(); }

  hid_t id() const { return id_; }
  bool valid() const { return id_ >= 0; }
  void reset() {
    if (id_ >= 0) close(id_);
    id_ = H5I_INVALID_HID;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

using File = Handle<H5Fclose>;
using Group = Handle<H5Gclose>;
using Dataset = Handle<H5Dclose>;
using Dataspace = Handle<H5Sclose>;
using Datatype = Handle<H5Tclose>;
using Attribute = Handle<H5Aclose>;
using PropertyList = Handle<H5Pclose>;

// Throws when an HDF5 call that returns herr_t failed.
inline void check(herr_t status, const std::string& what) {
  if (status < 0) throw IoError("HDF5: cannot " + what);
}

// While alive, HDF5 does not print its error stack to stderr: froth reports failures as exceptions
// with its own message, and probing (does this link exist, is this a valid file) must stay quiet.
class QuietErrors {
 public:
  QuietErrors() {
    H5Eget_auto2(H5E_DEFAULT, &previous_function_, &previous_data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;
  ~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, previous_function_, previous_data_); }

 private:
  H5E_auto2_t previous_function_ = nullptr;
  void* previous_data_ = nullptr;
};

}  // namespace froth::hdf5
