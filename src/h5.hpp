#pragma once
/// \file
/// A thin RAII layer over the HDF5 C API for files laid out as netCDF-4 readers expect:
/// named dimensions as dimension scales, variables attached to them, CF attributes.
/// Every failure throws slipwalk::Error naming the object and the file.
///
/// Reading is strict, as files come from anywhere: a variable must have the type this build
/// writes (int8 is not float64, float64 is not int8: nothing is converted), the shape the reader
/// expects, and storage that can hold its values; an enumeration (CF flags) must carry our
/// `flag_values` and only those values; an attribute must be a single value. Strings are read
/// whatever their padding (h5py pads with NULs, we terminate) or length (fixed or variable).
///
/// Writing builds the file in memory and writes it out in close(): HDF5 itself never meets a
/// full disk (HDF5 1.10 cannot close a file whose flush failed, and crashes at exit: its
/// exit handler closes the file again), so a write error is ours to report, and an interrupt
/// stops the write between pieces of the file.
#include <hdf5.h>

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <slipwalk/io/dataset.hpp>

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
  /// Closes the identifier (if any) and forgets it, whether or not the close succeeds: HDF5's
  /// status of the close.
  herr_t close();
  void reset() { close(); }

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

/// The memory of a file being written (see h5.cpp).
struct FileImage;
struct FileImageDeleter {
  void operator()(FileImage* image) const;
};

/// Where a Writer builds its file: in memory, written out whole by close(); or on disk as it
/// goes, for a file too large for memory (the streamed scan file), whose variables are written
/// a range at a time (streamed_variable, write_range).
enum class Storage : std::int8_t { memory, disk };

/// How a streamed variable is stored: contiguous, or in deflate-compressed chunks (ScanFileWriter
/// says which).
enum class Compression : std::int8_t { none, deflate };

/// A file being written: dimensions first, then variables on them.
class Writer {
 public:
  /// A file that close() writes to `path`, replacing anything there: callers write to a
  /// temporary name (PendingOutput).
  explicit Writer(std::string path, Storage storage = Storage::memory);

  /// A variable on `dims` whose values come later, by write_range(): contiguous, or deflated in
  /// chunks that are each a contiguous range of its row-major values (the chunk cache then
  /// completes chunk after chunk of values written in order).
  template <class T>
  Id streamed_variable(const std::string& name, const std::vector<std::string>& dims,
                       const std::string& long_name, const std::string& units, Compression compression);

  /// Writes the row-major values [first, first + values.size()) of `dataset` (a
  /// streamed_variable).
  template <class T>
  void write_range(hid_t dataset, hsize_t first, std::span<const T> values);

  /// A dimension with a coordinate variable of the same name (in a group: its last part).
  template <class T>
  void dimension(const std::string& name, std::span<const T> values, const std::string& units,
                 const std::string& long_name);

  /// A variable on `dims` (each declared by dimension()), row-major data; returns the dataset so
  /// the caller can add attributes. Chunked and deflate-compressed, and written a chunk at a
  /// time, so that an interrupt stops it (Interrupted) without waiting for the rest; a small one
  /// (under 16 KiB) is stored whole.
  template <class T>
  Id variable(const std::string& name, const std::vector<std::string>& dims, std::span<const T> data,
              const std::string& long_name, const std::string& units = "");

  /// A group `name` (then "name/variable" names a variable in it, and "name/dimension" a
  /// dimension: netCDF-4 readers open each group as a dataset of its own); returns it, for its
  /// attributes.
  Id group(const std::string& name);

  hid_t root() const { return file_.get(); }
  const std::string& path() const { return path_; }

  /// Writes the file to `path` and syncs it; throws Error (a full disk, say) or Interrupted,
  /// and the file at `path` is then incomplete: the caller removes it.
  void close();

 private:
  Id create_dataset(const std::string& name, hid_t type, const std::vector<hsize_t>& shape,
                    std::vector<hsize_t>& chunk);
  std::vector<hsize_t> shape_of(const std::vector<std::string>& dims) const;
  /// Attaches `dims`' scales to `dataset` (variable `name`) and writes its long_name and units.
  void describe(hid_t dataset, const std::string& name, const std::vector<std::string>& dims,
                const std::string& long_name, const std::string& units) const;

  /// The file's memory, which the core driver allocates through us and leaves to us at its
  /// close, complete (H5Fget_file_image of the open file gives a superblock whose checksum
  /// does not match: HDF5 1.10 clears its status flags after checksumming it).
  std::unique_ptr<FileImage, FileImageDeleter> image_; ///< for Storage::memory only
  std::string path_;
  Id file_;
};

/// A file being read. Reading an absent, ill-typed or ill-shaped variable throws.
/// Values [first, first + count) of a variable in row-major order; by default all of them.
struct Range {
  hsize_t first = 0;
  hsize_t count = ~hsize_t{0};
};

class Reader {
 public:
  /// Opens `path`; throws if it does not exist, is not a regular file or is not an HDF5 file.
  explicit Reader(const std::string& path);
  /// The group `group` of `file`, read as a file of its own (its variables by their names in
  /// it); throws if there is none. Messages name it `<path>/<group>`.
  Reader(const Reader& file, const std::string& group);

  bool has(const std::string& name) const;
  bool has_attribute(const std::string& name) const;
  /// Root attributes: a string (fixed or variable length, any padding, at most 4 MiB), a
  /// floating-point number, a signed integer.
  std::string string_attribute(const std::string& name) const;
  double double_attribute(const std::string& name) const;
  std::int64_t int_attribute(const std::string& name) const;
  std::vector<hsize_t> shape(const std::string& name) const;
  /// The length of the dimension `name`, whose coordinate must be the int32 indices first,
  /// first + 1, ... (read, so that its length is backed by storage before anything is sized
  /// by it).
  hsize_t index_dimension(const std::string& name, std::int32_t first) const;

  /// The variable `name`, which must be stored as T and have `expected` shape: the whole of it,
  /// or the `range` of its values in row-major order (a reader in bounded memory).
  template <class T>
  std::vector<T> read(const std::string& name, const std::vector<hsize_t>& expected,
                      const Range& range = {}) const;

  /// The int8 enumeration `name` of `expected` shape (or its `range`), whose `flag_values` and
  /// `flag_meanings` must be `flags` and whose every value one of them.
  std::vector<std::int8_t> read_flags(const std::string& name, const std::vector<hsize_t>& expected,
                                      const FlagSet& flags, const Range& range = {}) const;

  const std::string& path() const { return path_; }

 private:
  Id open_dataset(const std::string& name) const;

  std::string path_;
  Id file_;
};

/// Reads each of `fields` (dataset.hpp: the writers' own table) into `records`, sized to the
/// file's dimension before: each variable strictly of its field's type and of shape (records)
/// or (records, extra_size) where the field has an extra dimension, an enumeration only within
/// its flags; then sets the records through the fields, in the table's order.
template <class Record, std::size_t N>
void read_fields(const Reader& file, const std::array<Field<Record>, N>& fields, std::vector<Record>& records,
                 hsize_t extra_size) {
  for (const Field<Record>& f : fields) {
    const hsize_t width = f.extra ? extra_size : 1;
    std::vector<hsize_t> shape{records.size()};
    if (f.extra) shape.push_back(extra_size);
    std::vector<double> v;
    const auto widen = [&v](const auto& raw) { v.assign(raw.begin(), raw.end()); };
    switch (f.type) {
    case FieldType::float64: v = file.read<double>(f.name, shape); break;
    case FieldType::int8:
      if (f.flags) {
        widen(file.read_flags(f.name, shape, f.flags()));
      } else {
        widen(file.read<std::int8_t>(f.name, shape));
      }
      break;
    case FieldType::int32: widen(file.read<std::int32_t>(f.name, shape)); break;
    }
    for (std::size_t r = 0; r < records.size(); ++r) {
      for (hsize_t i = 0; i < width; ++i) f.set(records[r], static_cast<int>(i), v[r * width + i]);
    }
  }
}

} // namespace slipwalk::h5
