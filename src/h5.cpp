#include "h5.hpp"

#include <hdf5_hl.h>

#include <algorithm>
#include <filesystem>

#include <slipwalk/io/error.hpp>

namespace slipwalk::h5 {
namespace {

// HDF5 prints its error stack to stderr by default; we report one line of our own instead.
struct SilenceHdf5 {
  SilenceHdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};
const SilenceHdf5 silence_hdf5;

hid_t check(hid_t id, const std::string& what) {
  if (id < 0) throw Error("HDF5: could not " + what);
  return id;
}

void check(herr_t status, const std::string& what) {
  if (status < 0) throw Error("HDF5: could not " + what);
}

Id string_type(std::size_t length) {
  Id type(check(H5Tcopy(H5T_C_S1), "copy the string type"), H5Tclose);
  check(H5Tset_size(type.get(), std::max<std::size_t>(length, 1)), "size a string type");
  check(H5Tset_strpad(type.get(), H5T_STR_NULLTERM), "pad a string type");
  return type;
}

void write_attribute_raw(hid_t object, const std::string& name, hid_t type, hsize_t count, const void* data) {
  if (H5Aexists(object, name.c_str()) > 0) H5Adelete(object, name.c_str());
  Id space(count == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &count, nullptr), H5Sclose);
  check(space.get(), "create a dataspace for attribute " + name);
  Id attribute(check(H5Acreate2(object, name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                     "create attribute " + name),
               H5Aclose);
  check(H5Awrite(attribute.get(), type, data), "write attribute " + name);
}

} // namespace

Id& Id::operator=(Id&& o) noexcept {
  if (this != &o) {
    reset();
    id_ = o.id_;
    close_ = o.close_;
    o.id_ = -1;
  }
  return *this;
}

void Id::reset() {
  if (id_ >= 0 && close_ != nullptr) close_(id_);
  id_ = -1;
}

void write_attribute(hid_t object, const std::string& name, const std::string& value) {
  const Id type = string_type(value.size());
  write_attribute_raw(object, name, type.get(), 0, value.c_str());
}

void write_attribute(hid_t object, const std::string& name, double value) {
  write_attribute_raw(object, name, H5T_NATIVE_DOUBLE, 0, &value);
}

void write_attribute(hid_t object, const std::string& name, std::int64_t value) {
  write_attribute_raw(object, name, H5T_NATIVE_INT64, 0, &value);
}

void write_attribute(hid_t object, const std::string& name, std::span<const std::int8_t> values) {
  write_attribute_raw(object, name, H5T_NATIVE_INT8, values.size(), values.data());
}

Writer::Writer(const std::string& path) : path_(path) {
  // Creation order tracked, as netCDF-4 writes its own files: readers then list variables in
  // the order they were written.
  Id fcpl(check(H5Pcreate(H5P_FILE_CREATE), "create file properties"), H5Pclose);
  check(H5Pset_link_creation_order(fcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED),
        "track creation order");
  Id fapl(check(H5Pcreate(H5P_FILE_ACCESS), "create file access properties"), H5Pclose);
  check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_LATEST), "set the file format");
  file_ = Id(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()), H5Fclose);
  check(file_.get(), "create " + path);
}

std::vector<hsize_t> Writer::shape_of(const std::vector<std::string>& dims) const {
  std::vector<hsize_t> shape;
  for (const std::string& d : dims) {
    Id ds(H5Dopen2(file_.get(), d.c_str(), H5P_DEFAULT), H5Dclose);
    check(ds.get(), "find dimension " + d + " in " + path_);
    Id space(H5Dget_space(ds.get()), H5Sclose);
    hsize_t n = 0;
    H5Sget_simple_extent_dims(space.get(), &n, nullptr);
    shape.push_back(n);
  }
  return shape;
}

Id Writer::create_dataset(const std::string& name, hid_t type, const std::vector<hsize_t>& shape) {
  Id space(H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr), H5Sclose);
  check(space.get(), "create the dataspace of " + name);
  Id dcpl(check(H5Pcreate(H5P_DATASET_CREATE), "create dataset properties"), H5Pclose);
  // Chunks of whole trailing dimensions, as many leading rows as fit in about 1 MiB. An empty
  // variable (no fixed points found, say) cannot be chunked: it stays contiguous.
  if (std::find(shape.begin(), shape.end(), hsize_t{0}) == shape.end()) {
    std::size_t row_bytes = H5Tget_size(type);
    for (std::size_t d = 1; d < shape.size(); ++d) row_bytes *= shape[d];
    std::vector<hsize_t> chunk = shape;
    chunk[0] = std::clamp<hsize_t>((1u << 20) / row_bytes, 1, shape[0]);
    check(H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()), "chunk " + name);
    check(H5Pset_shuffle(dcpl.get()), "shuffle " + name);
    check(H5Pset_deflate(dcpl.get(), 4), "compress " + name);
  }
  Id ds(H5Dcreate2(file_.get(), name.c_str(), type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
        H5Dclose);
  check(ds.get(), "create " + name + " in " + path_);
  return ds;
}

template <class T>
void Writer::dimension(const std::string& name, std::span<const T> values, const std::string& units,
                       const std::string& long_name) {
  Id ds = create_dataset(name, native_type<T>(), {values.size()});
  check(H5Dwrite(ds.get(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), "write " + name);
  const std::string base = name.substr(name.find_last_of('/') + 1);
  check(H5DSset_scale(ds.get(), base.c_str()), "make " + name + " a dimension");
  if (!units.empty()) write_attribute(ds.get(), "units", units);
  write_attribute(ds.get(), "long_name", long_name);
}

template <class T>
Id Writer::variable(const std::string& name, const std::vector<std::string>& dims, std::span<const T> data,
                    const std::string& long_name, const std::string& units) {
  const std::vector<hsize_t> shape = shape_of(dims);
  hsize_t count = 1;
  for (hsize_t n : shape) count *= n;
  if (count != data.size()) throw Error("internal: " + name + " has the wrong number of values");
  Id ds = create_dataset(name, native_type<T>(), shape);
  check(H5Dwrite(ds.get(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), "write " + name);
  for (unsigned i = 0; i < dims.size(); ++i) {
    Id scale(H5Dopen2(file_.get(), dims[i].c_str(), H5P_DEFAULT), H5Dclose);
    check(H5DSattach_scale(ds.get(), scale.get(), i), "attach " + dims[i] + " to " + name);
  }
  write_attribute(ds.get(), "long_name", long_name);
  if (!units.empty()) write_attribute(ds.get(), "units", units);
  return ds;
}

void Writer::group(const std::string& name) {
  Id gcpl(check(H5Pcreate(H5P_GROUP_CREATE), "create group properties"), H5Pclose);
  check(H5Pset_link_creation_order(gcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED),
        "track creation order in " + name);
  Id g(H5Gcreate2(file_.get(), name.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), H5Gclose);
  check(g.get(), "create group " + name + " in " + path_);
}

void Writer::close() {
  if (file_.get() >= 0) check(H5Fflush(file_.get(), H5F_SCOPE_GLOBAL), "flush " + path_);
  file_.reset();
}

template void Writer::dimension<double>(const std::string&, std::span<const double>, const std::string&,
                                        const std::string&);
template void Writer::dimension<std::int32_t>(const std::string&, std::span<const std::int32_t>,
                                              const std::string&, const std::string&);
template Id Writer::variable<double>(const std::string&, const std::vector<std::string>&,
                                     std::span<const double>, const std::string&, const std::string&);
template Id Writer::variable<std::int8_t>(const std::string&, const std::vector<std::string>&,
                                          std::span<const std::int8_t>, const std::string&,
                                          const std::string&);
template Id Writer::variable<std::int32_t>(const std::string&, const std::vector<std::string>&,
                                           std::span<const std::int32_t>, const std::string&,
                                           const std::string&);

Reader::Reader(const std::string& path) : path_(path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw Error(path + ": no such file");
  if (std::filesystem::is_directory(path, ec)) throw Error(path + ": is a directory, not a file");
  if (H5Fis_hdf5(path.c_str()) <= 0) throw Error(path + ": not an HDF5 file");
  file_ = Id(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (file_.get() < 0) throw Error(path + ": cannot be opened as HDF5 (truncated or damaged?)");
}

bool Reader::has(const std::string& name) const {
  return H5Lexists(file_.get(), name.c_str(), H5P_DEFAULT) > 0;
}

bool Reader::has_attribute(const std::string& name) const { return H5Aexists(file_.get(), name.c_str()) > 0; }

std::string Reader::string_attribute(const std::string& name) const {
  Id attribute(H5Aopen(file_.get(), name.c_str(), H5P_DEFAULT), H5Aclose);
  if (attribute.get() < 0) throw Error(path_ + ": has no attribute " + name);
  Id type(H5Aget_type(attribute.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) > 0) {
    throw Error(path_ + ": attribute " + name + " is not a fixed-length string");
  }
  std::string value(H5Tget_size(type.get()), '\0');
  const Id memory = string_type(value.size());
  if (H5Aread(attribute.get(), memory.get(), value.data()) < 0) {
    throw Error(path_ + ": cannot read attribute " + name);
  }
  value.resize(value.find('\0') == std::string::npos ? value.size() : value.find('\0'));
  return value;
}

double Reader::double_attribute(const std::string& name) const {
  Id attribute(H5Aopen(file_.get(), name.c_str(), H5P_DEFAULT), H5Aclose);
  if (attribute.get() < 0) throw Error(path_ + ": has no attribute " + name);
  double value = 0.0;
  if (H5Aread(attribute.get(), H5T_NATIVE_DOUBLE, &value) < 0) {
    throw Error(path_ + ": attribute " + name + " is not a number");
  }
  return value;
}

std::int64_t Reader::int_attribute(const std::string& name) const {
  Id attribute(H5Aopen(file_.get(), name.c_str(), H5P_DEFAULT), H5Aclose);
  if (attribute.get() < 0) throw Error(path_ + ": has no attribute " + name);
  Id type(H5Aget_type(attribute.get()), H5Tclose);
  std::int64_t value = 0;
  if (H5Tget_class(type.get()) != H5T_INTEGER || H5Aread(attribute.get(), H5T_NATIVE_INT64, &value) < 0) {
    throw Error(path_ + ": attribute " + name + " is not an integer");
  }
  return value;
}

std::vector<hsize_t> Reader::shape(const std::string& name) const {
  if (!has(name)) throw Error(path_ + ": has no variable " + name);
  Id ds(H5Dopen2(file_.get(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (ds.get() < 0) throw Error(path_ + ": " + name + " is not a variable");
  Id space(H5Dget_space(ds.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) throw Error(path_ + ": cannot read the shape of " + name);
  std::vector<hsize_t> shape(rank);
  H5Sget_simple_extent_dims(space.get(), shape.data(), nullptr);
  return shape;
}

template <class T>
std::vector<T> Reader::read(const std::string& name, const std::vector<hsize_t>& expected) const {
  if (shape(name) != expected) throw Error(path_ + ": " + name + " does not have the grid's shape");
  hsize_t count = 1;
  for (hsize_t n : expected) count *= n;
  std::vector<T> values(count);
  Id ds(H5Dopen2(file_.get(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (H5Dread(ds.get(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
    throw Error(path_ + ": cannot read " + name + " (truncated or damaged file?)");
  }
  return values;
}

template std::vector<double> Reader::read<double>(const std::string&, const std::vector<hsize_t>&) const;
template std::vector<std::int8_t> Reader::read<std::int8_t>(const std::string&,
                                                            const std::vector<hsize_t>&) const;
template std::vector<std::int32_t> Reader::read<std::int32_t>(const std::string&,
                                                              const std::vector<hsize_t>&) const;

} // namespace slipwalk::h5
