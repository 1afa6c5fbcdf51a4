#pragma once
/// \file
/// A thin RAII layer over the HDF5 C API for files laid out as netCDF-4 readers expect:
/// named dimensions as dimension scales, variables attached to them, CF attributes.
/// Every failure throws slipwalk::Error naming the object and the file.
#include <hdf5.h>

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace slipwalk::h5 {

/// An HDF5 identifier, closed with its own close function when it goes out of scope.
class Id {
 public:
  Id() = default;
  Id(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Id(Id&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Id& operator=(Id&& o) noexcept;
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  ~Id() { reset(); }

  hid_t get() const { return id_; }
  void reset();

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

/// The HDF5 memory type of T.
template <class T>
hid_t native_type();
template <>
inline hid_t native_type<double>() {
  return H5T_NATIVE_DOUBLE;
}
template <>
inline hid_t native_type<std::int8_t>() {
  return H5T_NATIVE_INT8;
}
template <>
inline hid_t native_type<std::int32_t>() {
  return H5T_NATIVE_INT32;
}
template <>
inline hid_t native_type<std::int64_t>() {
  return H5T_NATIVE_INT64;
}

/// Attribute writers for any object (the file's root or a dataset): text, a number, or a small
/// integer array (CF `flag_values`).
void write_attribute(hid_t object, const std::string& name, const std::string& value);
void write_attribute(hid_t object, const std::string& name, double value);
void write_attribute(hid_t object, const std::string& name, std::int64_t value);
void write_attribute(hid_t object, const std::string& name, std::span<const std::int8_t> values);

/// CF `flag_values` and `flag_meanings` on `dataset` for an int8 enumeration: every value of
/// `all` and its `name`, space-separated.
template <class Enum, std::size_t N, class Name>
void write_flags(hid_t dataset, const std::array<Enum, N>& all, Name name) {
  std::vector<std::int8_t> values;
  std::string meanings;
  for (Enum e : all) {
    values.push_back(static_cast<std::int8_t>(e));
    if (!meanings.empty()) meanings += ' ';
    meanings += name(e);
  }
  write_attribute(dataset, "flag_values", std::span<const std::int8_t>(values));
  write_attribute(dataset, "flag_meanings", meanings);
}

/// A file being written: dimensions first, then variables on them.
class Writer {
 public:
  /// Creates `path`, replacing anything there: callers write to a temporary name.
  explicit Writer(const std::string& path);

  /// A dimension with a coordinate variable of the same name (in a group: its last part).
  template <class T>
  void dimension(const std::string& name, std::span<const T> values, const std::string& units,
                 const std::string& long_name);

  /// A variable on `dims` (each declared by dimension()), row-major data; returns the dataset so
  /// the caller can add attributes. Chunked and deflate-compressed.
  template <class T>
  Id variable(const std::string& name, const std::vector<std::string>& dims, std::span<const T> data,
              const std::string& long_name, const std::string& units = "");

  /// A group `name` (then "name/variable" names a variable in it, and "name/dimension" a
  /// dimension: netCDF-4 readers open each group as a dataset of its own).
  void group(const std::string& name);

  hid_t root() const { return file_.get(); }
  const std::string& path() const { return path_; }

  /// Flushes and closes; afterwards the file is complete on disk.
  void close();

 private:
  Id create_dataset(const std::string& name, hid_t type, const std::vector<hsize_t>& shape);
  std::vector<hsize_t> shape_of(const std::vector<std::string>& dims) const;

  std::string path_;
  Id file_;
};

/// A file being read. Reading an absent or ill-shaped variable throws.
class Reader {
 public:
  /// Opens `path`; throws if it does not exist or is not an HDF5 file.
  explicit Reader(const std::string& path);

  bool has(const std::string& name) const;
  bool has_attribute(const std::string& name) const;
  std::string string_attribute(const std::string& name) const;
  double double_attribute(const std::string& name) const;
  std::int64_t int_attribute(const std::string& name) const;
  std::vector<hsize_t> shape(const std::string& name) const;

  /// The whole variable `name`, which must have `expected` shape.
  template <class T>
  std::vector<T> read(const std::string& name, const std::vector<hsize_t>& expected) const;

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  Id file_;
};

} // namespace slipwalk::h5
