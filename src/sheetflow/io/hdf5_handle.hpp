// A thin C++ layer over the HDF5 C API: handles that close themselves, errors as exceptions naming the file,
// and the few dataset operations the snapshot file needs (fixed datasets, and datasets growing by frames).
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace sheetflow::h5 {

// An HDF5 identifier with its close function; moves, never copies.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer close, const std::string& what);  // throws std::runtime_error if id < 0
  ~Handle() { reset(); }
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&& o) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  explicit operator bool() const { return id_ >= 0; }
  void reset();

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer close_ = nullptr;
};

// Throws std::runtime_error("<what>") if status < 0.
void check(herr_t status, const std::string& what);

// HDF5 prints its own error stack to stderr by default; the project reports errors itself.
void silence_library_errors();

Handle create_group(hid_t parent, const std::string& name);
void write_string_attribute(hid_t object, const std::string& name, const std::string& value);
std::string read_string_attribute(hid_t object, const std::string& name);
void write_int_attribute(hid_t object, const std::string& name, std::int64_t value);
std::int64_t read_int_attribute(hid_t object, const std::string& name);

// A whole dataset written once (dims: its shape). type: H5T_NATIVE_DOUBLE, H5T_NATIVE_INT32 or H5T_NATIVE_UINT8.
void write_fixed(hid_t parent, const std::string& name, hid_t type, const std::vector<hsize_t>& dims,
                 const void* data, const std::string& units, const std::string& description);

// A dataset of shape [frames, frame_dims...], empty at creation, chunked one frame per chunk.
Handle create_growing(hid_t parent, const std::string& name, hid_t type, const std::vector<hsize_t>& frame_dims,
                      const std::string& units, const std::string& description);
// Writes `data` (one frame) as frame `index`, growing the dataset to index + 1 frames.
void write_frame(hid_t dataset, hid_t type, hsize_t index, const void* data);
// Reads frame `index` of a growing dataset into `data` (sized by the caller).
void read_frame(hid_t dataset, hid_t type, hsize_t index, void* data);
// The dataset's shape.
std::vector<hsize_t> shape(hid_t dataset);

}  // namespace sheetflow::h5
