// HDF5 handles and dataset helpers.
#include "sheetflow/io/hdf5_handle.hpp"

#include <stdexcept>

namespace sheetflow::h5 {

Handle::Handle(hid_t id, Closer close, const std::string& what) : id_(id), close_(close) {
  if (id < 0) throw std::runtime_error(what);
}

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    reset();
    id_ = o.id_;
    close_ = o.close_;
    o.id_ = H5I_INVALID_HID;
  }
  return *this;
}

void Handle::reset() {
  if (id_ >= 0 && close_) close_(id_);
  id_ = H5I_INVALID_HID;
}

void check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error(what);
}

void silence_library_errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

Handle create_group(hid_t parent, const std::string& name) {
  return Handle(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                "cannot create HDF5 group " + name);
}

void write_string_attribute(hid_t object, const std::string& name, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "cannot make a string type");
  check(H5Tset_size(type.get(), value.empty() ? 1 : value.size()), "cannot size a string type");
  check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "cannot set a string's character set");
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "cannot make a scalar space");
  Handle attr(H5Acreate2(object, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
              "cannot create HDF5 attribute " + name);
  const std::string stored = value.empty() ? std::string(1, '\0') : value;
  check(H5Awrite(attr.get(), type.get(), stored.data()), "cannot write HDF5 attribute " + name);
}

std::string read_string_attribute(hid_t object, const std::string& name) {
  Handle attr(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, "no HDF5 attribute " + name);
  Handle type(H5Aget_type(attr.get()), H5Tclose, "cannot read the type of attribute " + name);
  if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) > 0)
    throw std::runtime_error("attribute " + name + " is not a fixed-length string");
  std::string value(H5Tget_size(type.get()), '\0');
  check(H5Aread(attr.get(), type.get(), value.data()), "cannot read HDF5 attribute " + name);
  while (!value.empty() && value.back() == '\0') value.pop_back();
  return value;
}

void write_int_attribute(hid_t object, const std::string& name, std::int64_t value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "cannot make a scalar space");
  Handle attr(H5Acreate2(object, name.c_str(), H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
              "cannot create HDF5 attribute " + name);
  check(H5Awrite(attr.get(), H5T_NATIVE_INT64, &value), "cannot write HDF5 attribute " + name);
}

std::int64_t read_int_attribute(hid_t object, const std::string& name) {
  Handle attr(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, "no HDF5 attribute " + name);
  std::int64_t value = 0;
  check(H5Aread(attr.get(), H5T_NATIVE_INT64, &value), "cannot read HDF5 attribute " + name);
  return value;
}

namespace {

// The file's type for a native memory type: little-endian, the same width.
hid_t file_type(hid_t native) {
  if (H5Tequal(native, H5T_NATIVE_DOUBLE) > 0) return H5T_IEEE_F64LE;
  if (H5Tequal(native, H5T_NATIVE_INT32) > 0) return H5T_STD_I32LE;
  if (H5Tequal(native, H5T_NATIVE_UINT8) > 0) return H5T_STD_U8LE;
  if (H5Tequal(native, H5T_NATIVE_UINT64) > 0) return H5T_STD_U64LE;
  throw std::logic_error("hdf5: unsupported memory type");
}

void describe(hid_t dataset, const std::string& units, const std::string& description) {
  write_string_attribute(dataset, "units", units);
  write_string_attribute(dataset, "description", description);
}

}  // namespace

void write_fixed(hid_t parent, const std::string& name, hid_t type, const std::vector<hsize_t>& dims,
                 const void* data, const std::string& units, const std::string& description) {
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose,
               "cannot make the space of " + name);
  Handle set(H5Dcreate2(parent, name.c_str(), file_type(type), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
             H5Dclose, "cannot create HDF5 dataset " + name);
  check(H5Dwrite(set.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "cannot write HDF5 dataset " + name);
  describe(set.get(), units, description);
}

Handle create_growing(hid_t parent, const std::string& name, hid_t type, const std::vector<hsize_t>& frame_dims,
                      const std::string& units, const std::string& description) {
  std::vector<hsize_t> dims{0}, max{H5S_UNLIMITED}, chunk{1};
  for (hsize_t d : frame_dims) {
    dims.push_back(d);
    max.push_back(d);
    chunk.push_back(d == 0 ? 1 : d);  // a chunk may not be empty
  }
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max.data()), H5Sclose,
               "cannot make the space of " + name);
  Handle props(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "cannot make dataset properties");
  check(H5Pset_chunk(props.get(), static_cast<int>(chunk.size()), chunk.data()), "cannot chunk " + name);
  Handle set(H5Dcreate2(parent, name.c_str(), file_type(type), space.get(), H5P_DEFAULT, props.get(), H5P_DEFAULT),
             H5Dclose, "cannot create HDF5 dataset " + name);
  describe(set.get(), units, description);
  return set;
}

std::vector<hsize_t> shape(hid_t dataset) {
  Handle space(H5Dget_space(dataset), H5Sclose, "cannot read a dataset's space");
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) throw std::runtime_error("cannot read a dataset's rank");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

namespace {

// The file space of frame `index` selected, and the memory space of one frame.
std::pair<Handle, Handle> frame_spaces(hid_t dataset, hsize_t index) {
  Handle file(H5Dget_space(dataset), H5Sclose, "cannot read a dataset's space");
  std::vector<hsize_t> dims = shape(dataset);
  std::vector<hsize_t> start(dims.size(), 0), count = dims;
  start[0] = index;
  count[0] = 1;
  check(H5Sselect_hyperslab(file.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
        "cannot select a frame");
  Handle memory(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), H5Sclose,
                "cannot make a frame's space");
  return {std::move(file), std::move(memory)};
}

}  // namespace

void write_frame(hid_t dataset, hid_t type, hsize_t index, const void* data) {
  std::vector<hsize_t> dims = shape(dataset);
  if (dims[0] < index + 1) {
    dims[0] = index + 1;
    check(H5Dset_extent(dataset, dims.data()), "cannot grow a snapshot dataset");
  }
  auto [file, memory] = frame_spaces(dataset, index);
  check(H5Dwrite(dataset, type, memory.get(), file.get(), H5P_DEFAULT, data), "cannot write a snapshot frame");
}

void read_frame(hid_t dataset, hid_t type, hsize_t index, void* data) {
  auto [file, memory] = frame_spaces(dataset, index);
  check(H5Dread(dataset, type, memory.get(), file.get(), H5P_DEFAULT, data), "cannot read a snapshot frame");
}

}  // namespace sheetflow::h5
