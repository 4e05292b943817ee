#pragma once
/// @file
/// Closes an HDF5 identifier with the right function (H5Fclose, H5Dclose, ...) when it goes out
/// of scope: the one RAII wrapper of the C API for H5File and for the few batch-index calls
/// H5File does not offer (group listings, string tables); and the one reader of string
/// attributes for both.

#include <hdf5.h>

#include <string>

namespace pdeode {

class H5Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  H5Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  ~H5Handle() {
    if (id_ >= 0) closer_(id_);
  }
  H5Handle(const H5Handle&) = delete;
  H5Handle& operator=(const H5Handle&) = delete;
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_;
  Closer closer_;
};

/// Reads a string attribute of type `type`, variable-length (what pdeode writes) or fixed-length
/// (run files of layout 1), into `value`. False when it is not a string or does not read.
bool ReadStringAttribute(hid_t attribute, hid_t type, std::string* value);

}  // namespace pdeode
