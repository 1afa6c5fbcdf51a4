#include "h5.hpp"

#include <fcntl.h>
#include <hdf5_hl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <new>
#include <numeric>
#include <type_traits>

#include <slipwalk/io/error.hpp>
#include <slipwalk/io/output_file.hpp>

namespace slipwalk::h5 {
namespace {

// HDF5 prints its error stack to stderr by default; we report one line of our own instead.
// Nor does it close files at exit: a file on disk whose write failed (a full disk, for the
// streamed scan file) cannot be closed, and HDF5 1.10's exit handler crashes trying again. Every
// file is closed by its Id before then, or has failed and is removed.
struct SilenceHdf5 {
  SilenceHdf5() {
    H5dont_atexit();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
};
const SilenceHdf5 silence_hdf5;

/// The longest string attribute a reader accepts [bytes]: a configuration or a command line is
/// a few kilobytes; this bounds what a hostile file can make us allocate.
constexpr std::size_t kMaxStringAttribute = 4u << 20;

/// The size below which a variable is stored whole, uncompressed [bytes].
constexpr std::size_t kSmallVariableBytes = 16u << 10;

/// The most a byte of stored data can expand to when read [bytes]: deflate's limit is 1032:1,
/// shuffling does not change the size. A variable that claims more values than its storage
/// could hold is refused before anything is allocated for it.
constexpr hsize_t kMaxExpansion = 1100;

/// Pieces in which close() writes the file, checking for an interrupt between them [bytes].
constexpr std::size_t kWritePiece = 1u << 20;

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

/// A type's name for messages: float64, int8, string, ...
std::string type_name(hid_t type) {
  const std::string bits = std::to_string(8 * H5Tget_size(type));
  switch (H5Tget_class(type)) {
  case H5T_FLOAT: return "float" + bits;
  case H5T_INTEGER: return (H5Tget_sign(type) == H5T_SGN_NONE ? "uint" : "int") + bits;
  case H5T_STRING: return "string";
  case H5T_COMPOUND: return "compound";
  case H5T_ENUM: return "enum";
  case H5T_ARRAY: return "array";
  default: return "another type";
  }
}

/// Whether a file's `type` is exactly what this build writes for T, in either byte order.
/// Selects values [first, first + count) of `space` in row-major order: at most 2 rank boxes.
void select_range(hid_t space, hsize_t first, hsize_t count) {
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> shape(rank);
  H5Sget_simple_extent_dims(space, shape.data(), nullptr);
  // The values after one index of dimension d: block[d].
  std::vector<hsize_t> block(rank, 1);
  for (int d = rank - 1; d > 0; --d) block[d - 1] = block[d] * shape[d];
  // The range as at most 2 rank boxes: from `at`, the largest aligned blocks that fit, as many of
  // them as reach the next boundary of the dimension above or the range's end.
  const hsize_t end = first + count;
  for (hsize_t at = first; at < end;) {
    int d = 0;
    while (d < rank - 1 && (at % block[d] != 0 || at + block[d] > end)) ++d;
    const hsize_t above = d == 0 ? shape[0] * block[0] : block[d - 1];
    const hsize_t boxes = std::min((end - at) / block[d], (above - at % above) / block[d]);
    std::vector<hsize_t> start(rank), size(rank);
    hsize_t rest = at;
    for (int e = 0; e < rank; ++e) {
      start[e] = rest / block[e];
      rest %= block[e];
      size[e] = e < d ? 1 : e == d ? boxes : shape[e];
    }
    const H5S_seloper_t op = at == first ? H5S_SELECT_SET : H5S_SELECT_OR;
    check(H5Sselect_hyperslab(space, op, start.data(), nullptr, size.data(), nullptr), "select a range");
    at += boxes * block[d];
  }
}

template <class T>
bool is_stored_as(hid_t type) {
  if constexpr (std::is_same_v<T, double>) {
    return H5Tequal(type, H5T_IEEE_F64LE) > 0 || H5Tequal(type, H5T_IEEE_F64BE) > 0;
  } else if constexpr (std::is_same_v<T, std::int8_t>) {
    return H5Tequal(type, H5T_STD_I8LE) > 0 || H5Tequal(type, H5T_STD_I8BE) > 0;
  } else {
    static_assert(std::is_same_v<T, std::int32_t>);
    return H5Tequal(type, H5T_STD_I32LE) > 0 || H5Tequal(type, H5T_STD_I32BE) > 0;
  }
}

template <class T>
const char* stored_name() {
  if constexpr (std::is_same_v<T, double>) return "float64";
  if constexpr (std::is_same_v<T, std::int8_t>) return "int8";
  return "int32";
}

/// An attribute of `object` that must hold one value; `where` names the object in messages.
Id open_single_attribute(hid_t object, const std::string& name, const std::string& where) {
  if (H5Aexists(object, name.c_str()) <= 0) throw Error(where + ": has no attribute " + name);
  Id attribute(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose);
  if (attribute.get() < 0) throw Error(where + ": cannot open attribute " + name);
  const Id space(H5Aget_space(attribute.get()), H5Sclose);
  if (space.get() < 0 || H5Sget_simple_extent_npoints(space.get()) != 1) {
    throw Error(where + ": attribute " + name + " is not a single value");
  }
  return attribute;
}

std::string read_string_attribute(hid_t object, const std::string& name, const std::string& where) {
  const Id attribute = open_single_attribute(object, name, where);
  const Id type(H5Aget_type(attribute.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING) throw Error(where + ": attribute " + name + " is not a string");
  const std::string cannot = where + ": cannot read attribute " + name;
  Id memory(check(H5Tcopy(type.get()), "copy a string type"), H5Tclose);
  if (H5Tis_variable_str(type.get()) > 0) {
    char* text = nullptr;
    if (H5Aread(attribute.get(), memory.get(), &text) < 0) throw Error(cannot);
    const std::size_t length = text == nullptr ? 0 : strnlen(text, kMaxStringAttribute + 1);
    const std::string value = length > kMaxStringAttribute ? std::string() : std::string(text, length);
    H5free_memory(text);
    if (length > kMaxStringAttribute) throw Error(where + ": attribute " + name + " is too long");
    return value;
  }
  const std::size_t size = H5Tget_size(type.get());
  if (size == 0 || size > kMaxStringAttribute) throw Error(where + ": attribute " + name + " is too long");
  // Read with NUL padding whatever the file's padding: a NUL-terminated memory type of the
  // same size would drop the last character of an exactly filled, NUL-padded string.
  check(H5Tset_strpad(memory.get(), H5T_STR_NULLPAD), "pad a string type");
  std::string value(size, '\0');
  if (H5Aread(attribute.get(), memory.get(), value.data()) < 0) throw Error(cannot);
  value.resize(std::min(value.find('\0'), value.size()));
  if (H5Tget_strpad(type.get()) == H5T_STR_SPACEPAD) value.erase(value.find_last_not_of(' ') + 1);
  return value;
}

/// Writes `size` bytes to `path` (created or truncated; a symbolic link there is refused), in
/// pieces with an interrupt check between them, and syncs it to the disk.
void write_file(const std::string& path, const char* bytes, std::size_t size) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0666);
  if (fd < 0) throw Error("cannot create " + path + ": " + std::strerror(errno));
  const auto fail = [&](const char* what) {
    const int error = errno;
    ::close(fd);
    throw Error(std::string("cannot ") + what + " " + path + ": " + std::strerror(error));
  };
  std::size_t done = 0;
  while (done < size) {
    if (interrupted()) {
      ::close(fd);
      throw Interrupted();
    }
    const ssize_t n = ::write(fd, bytes + done, std::min(kWritePiece, size - done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("write");
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 && errno != EINVAL) fail("sync");
  if (::close(fd) != 0) throw Error("cannot write " + path + ": " + std::strerror(errno));
}

} // namespace

/// The memory of a file the core driver builds: the buffer it grows through image_realloc and
/// hands back, at the file's close, to image_free, which keeps it for close() to write out.
struct FileImage {
  void* memory = nullptr;
  std::size_t allocated = 0; // [bytes]
};

void FileImageDeleter::operator()(FileImage* image) const {
  std::free(image->memory);
  delete image;
}

namespace {

using Image = FileImage;

extern "C" void* image_malloc(std::size_t size, H5FD_file_image_op_t, void* udata) {
  Image& image = *static_cast<Image*>(udata);
  std::free(image.memory);
  image.memory = std::malloc(size);
  image.allocated = image.memory != nullptr ? size : 0;
  return image.memory;
}

extern "C" void* image_memcpy(void* destination, const void* source, std::size_t size, H5FD_file_image_op_t,
                              void*) {
  return std::memcpy(destination, source, size);
}

extern "C" void* image_realloc(void* memory, std::size_t size, H5FD_file_image_op_t, void* udata) {
  Image& image = *static_cast<Image*>(udata);
  // A new file's first buffer. Where a file is already at the path, H5Fcreate has first opened
  // it tentatively (to see whether it is open already), read it in through image_malloc and
  // closed it, and image_free kept that buffer as if it were the file's: it is ours to free.
  if (memory == nullptr && image.memory != nullptr) {
    std::free(image.memory);
    image = {};
  }
  void* grown = std::realloc(memory, size);
  if (grown == nullptr) return nullptr; // HDF5 reports it; `memory` is still ours
  image.memory = grown;
  image.allocated = size;
  return grown;
}

extern "C" herr_t image_free(void* memory, H5FD_file_image_op_t op, void* udata) {
  Image& image = *static_cast<Image*>(udata);
  if (op == H5FD_FILE_IMAGE_OP_FILE_CLOSE && memory == image.memory) return 0; // kept for close()
  if (memory == image.memory) image = {};
  std::free(memory);
  return 0;
}

// HDF5 copies the callbacks' data with the file access properties; ours is the Writer's Image.
extern "C" void* image_udata_copy(void* udata) { return udata; }
extern "C" herr_t image_udata_free(void*) { return 0; }

/// The end of the file written in `image`'s superblock, which a file of ours has in version 2
/// (the 1.8 format: libver bounds V18): 8 bytes of signature, 4 of versions, sizes and flags,
/// then the base, extension and end-of-file addresses, 8 bytes each. 0 if it is not so.
std::size_t end_of_file(const Image& image) {
  const auto* bytes = static_cast<const unsigned char*>(image.memory);
  if (bytes == nullptr || image.allocated < 48 || std::memcmp(bytes, "\x89HDF\r\n\x1a\n", 8) != 0 ||
      (bytes[8] != 2 && bytes[8] != 3) || bytes[9] != 8) {
    return 0;
  }
  std::uint64_t eof = 0;
  for (int i = 7; i >= 0; --i) eof = eof << 8 | bytes[28 + i]; // little-endian
  return eof <= image.allocated ? static_cast<std::size_t>(eof) : 0;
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

herr_t Id::close() {
  const herr_t status = id_ >= 0 && close_ != nullptr ? close_(id_) : 0;
  id_ = -1;
  return status;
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

Writer::Writer(std::string path, Storage storage)
    : image_(storage == Storage::memory ? new FileImage : nullptr), path_(std::move(path)) {
  // Creation order tracked, as netCDF-4 writes its own files: readers then list variables in
  // the order they were written.
  Id fcpl(check(H5Pcreate(H5P_FILE_CREATE), "create file properties"), H5Pclose);
  check(H5Pset_link_creation_order(fcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED),
        "track creation order");
  Id fapl(check(H5Pcreate(H5P_FILE_ACCESS), "create file access properties"), H5Pclose);
  check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_LATEST), "set the file format");
  if (image_) {
    // In memory (the core driver, no backing store, its memory ours): close() writes it out.
    check(H5Pset_fapl_core(fapl.get(), 4u << 20, 0), "keep the file in memory");
    H5FD_file_image_callbacks_t callbacks{image_malloc,     image_memcpy,     image_realloc, image_free,
                                          image_udata_copy, image_udata_free, image_.get()};
    check(H5Pset_file_image_callbacks(fapl.get(), &callbacks), "keep the file's memory");
  }
  // close() closes the file at once, with any dataset a caller still holds: the image is then
  // complete.
  check(H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG), "close the file with its objects");
  file_ = Id(H5Fcreate(path_.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()), H5Fclose);
  check(file_.get(), "create " + path_);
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

Id Writer::create_dataset(const std::string& name, hid_t type, const std::vector<hsize_t>& shape,
                          std::vector<hsize_t>& chunk) {
  Id space(H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr), H5Sclose);
  check(space.get(), "create the dataspace of " + name);
  Id dcpl(check(H5Pcreate(H5P_DATASET_CREATE), "create dataset properties"), H5Pclose);
  // Chunks of whole trailing dimensions, as many leading rows as fit in about 1 MiB. An empty
  // variable (no fixed points found, say) cannot be chunked, and a small one (a coordinate, say)
  // is not worth compressing (setting deflate up costs more than writing it whole): they stay
  // contiguous.
  chunk.clear();
  const std::size_t bytes = std::accumulate(shape.begin(), shape.end(), H5Tget_size(type),
                                            [](std::size_t a, hsize_t b) { return a * b; });
  if (bytes >= kSmallVariableBytes) {
    std::size_t row_bytes = H5Tget_size(type);
    for (std::size_t d = 1; d < shape.size(); ++d) row_bytes *= shape[d];
    chunk = shape;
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
  std::vector<hsize_t> chunk;
  Id ds = create_dataset(name, native_type<T>(), {values.size()}, chunk);
  if (!values.empty()) {
    check(H5Dwrite(ds.get(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
          "write " + name);
  }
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
  std::vector<hsize_t> chunk;
  Id ds = create_dataset(name, native_type<T>(), shape, chunk);
  if (!chunk.empty()) {
    // A chunk's rows at a time: compressing a large variable takes seconds.
    const hsize_t row = count / shape[0];
    const Id file_space(check(H5Dget_space(ds.get()), "get the dataspace of " + name), H5Sclose);
    std::vector<hsize_t> start(shape.size(), 0);
    std::vector<hsize_t> rows = shape;
    for (hsize_t first = 0; first < shape[0]; first += chunk[0]) {
      if (interrupted()) throw Interrupted();
      start[0] = first;
      rows[0] = std::min(chunk[0], shape[0] - first);
      check(
          H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, rows.data(), nullptr),
          "select rows of " + name);
      const hsize_t values = rows[0] * row;
      const Id memory_space(check(H5Screate_simple(1, &values, nullptr), "create a dataspace"), H5Sclose);
      check(H5Dwrite(ds.get(), native_type<T>(), memory_space.get(), file_space.get(), H5P_DEFAULT,
                     data.data() + first * row),
            "write " + name);
    }
  } else if (count > 0) {
    // Small, and stored whole.
    check(H5Dwrite(ds.get(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), "write " + name);
  }
  describe(ds.get(), name, dims, long_name, units);
  return ds;
}

void Writer::describe(hid_t dataset, const std::string& name, const std::vector<std::string>& dims,
                      const std::string& long_name, const std::string& units) const {
  for (unsigned i = 0; i < dims.size(); ++i) {
    Id scale(H5Dopen2(file_.get(), dims[i].c_str(), H5P_DEFAULT), H5Dclose);
    check(H5DSattach_scale(dataset, scale.get(), i), "attach " + dims[i] + " to " + name);
  }
  write_attribute(dataset, "long_name", long_name);
  if (!units.empty()) write_attribute(dataset, "units", units);
}

Id Writer::group(const std::string& name) {
  Id gcpl(check(H5Pcreate(H5P_GROUP_CREATE), "create group properties"), H5Pclose);
  check(H5Pset_link_creation_order(gcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED),
        "track creation order in " + name);
  Id g(H5Gcreate2(file_.get(), name.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), H5Gclose);
  check(g.get(), "create group " + name + " in " + path_);
  return g;
}

template <class T>
Id Writer::streamed_variable(const std::string& name, const std::vector<std::string>& dims,
                             const std::string& long_name, const std::string& units,
                             Compression compression) {
  const std::vector<hsize_t> shape = shape_of(dims);
  Id space(H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr), H5Sclose);
  check(space.get(), "create the dataspace of " + name);
  Id dcpl(check(H5Pcreate(H5P_DATASET_CREATE), "create dataset properties"), H5Pclose);
  if (compression == Compression::none) {
    // Contiguous, its space never filled before its values are written.
    check(H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_NEVER), "set the fill time of " + name);
  } else if (std::find(shape.begin(), shape.end(), hsize_t{0}) == shape.end()) {
    // Whole trailing dimensions while they fit in kStreamChunk, then as many of the next as fit,
    // ones before: a chunk is a contiguous range of the values.
    constexpr hsize_t kStreamChunk = 256u << 10;
    std::vector<hsize_t> chunk(shape.size(), 1);
    hsize_t bytes = H5Tget_size(native_type<T>());
    for (std::size_t d = shape.size(); d-- > 0;) {
      chunk[d] = std::clamp<hsize_t>(kStreamChunk / bytes, 1, shape[d]);
      bytes *= chunk[d];
      if (chunk[d] < shape[d]) break;
    }
    check(H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()), "chunk " + name);
    check(H5Pset_shuffle(dcpl.get()), "shuffle " + name);
    check(H5Pset_deflate(dcpl.get(), 4), "compress " + name);
  }
  // A cache of a few chunks: the one being filled, and its neighbour where a range straddles two.
  Id dapl(check(H5Pcreate(H5P_DATASET_ACCESS), "create dataset access properties"), H5Pclose);
  check(H5Pset_chunk_cache(dapl.get(), 521, 4u << 20, 1.0), "size the chunk cache of " + name);
  Id ds(H5Dcreate2(file_.get(), name.c_str(), native_type<T>(), space.get(), H5P_DEFAULT, dcpl.get(),
                   dapl.get()),
        H5Dclose);
  check(ds.get(), "create " + name + " in " + path_);
  describe(ds.get(), name, dims, long_name, units);
  return ds;
}

template <class T>
void Writer::write_range(hid_t dataset, hsize_t first, std::span<const T> values) {
  if (values.empty()) return;
  const Id file_space(check(H5Dget_space(dataset), "get a dataspace"), H5Sclose);
  if (first == 0 && hsize_t(H5Sget_simple_extent_npoints(file_space.get())) == values.size()) {
    // The whole variable: no selection, which HDF5 copies chunk by chunk rather than value by
    // value.
    check(H5Dwrite(dataset, native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
          "write " + path_);
    return;
  }
  select_range(file_space.get(), first, values.size());
  const hsize_t n = values.size();
  const Id memory_space(check(H5Screate_simple(1, &n, nullptr), "create a dataspace"), H5Sclose);
  check(H5Dwrite(dataset, native_type<T>(), memory_space.get(), file_space.get(), H5P_DEFAULT, values.data()),
        "write " + path_);
}

void Writer::close() {
  if (file_.get() < 0) return;
  check(file_.close(), "close " + path_);
  if (!image_) {
    // On disk already; synced, so that a file renamed into place survives a crash.
    const int fd = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
    const bool synced = fd >= 0 && ::fsync(fd) == 0;
    if (fd >= 0) ::close(fd);
    if (!synced) throw Error("cannot sync " + path_ + ": " + std::strerror(errno));
    return;
  }
  const std::size_t size = end_of_file(*image_);
  if (size == 0) throw Error("HDF5: could not find the end of " + path_ + " in its image");
  write_file(path_, static_cast<const char*>(image_->memory), size);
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
template Id Writer::streamed_variable<double>(const std::string&, const std::vector<std::string>&,
                                              const std::string&, const std::string&, Compression);
template Id Writer::streamed_variable<std::int8_t>(const std::string&, const std::vector<std::string>&,
                                                   const std::string&, const std::string&, Compression);
template Id Writer::streamed_variable<std::int32_t>(const std::string&, const std::vector<std::string>&,
                                                    const std::string&, const std::string&, Compression);
template void Writer::write_range<double>(hid_t, hsize_t, std::span<const double>);
template void Writer::write_range<std::int8_t>(hid_t, hsize_t, std::span<const std::int8_t>);
template void Writer::write_range<std::int32_t>(hid_t, hsize_t, std::span<const std::int32_t>);

Reader::Reader(const std::string& path) : path_(path) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) {
    throw Error(path + (errno == ENOENT ? ": no such file"
                                        : ": cannot be read: " + std::string(std::strerror(errno))));
  }
  if (S_ISDIR(info.st_mode)) throw Error(path + ": is a directory, not a file");
  // A FIFO would block the open, a device would be read without end.
  if (!S_ISREG(info.st_mode)) throw Error(path + ": is not a regular file");
  if (H5Fis_hdf5(path.c_str()) <= 0) throw Error(path + ": not an HDF5 file");
  file_ = Id(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (file_.get() < 0) throw Error(path + ": cannot be opened as HDF5 (truncated or damaged?)");
}

Reader::Reader(const Reader& file, const std::string& group) : path_(file.path_ + "/" + group) {
  if (!file.has(group)) throw Error(file.path_ + ": no group " + group);
  {
    const Id object(H5Oopen(file.file_.get(), group.c_str(), H5P_DEFAULT), H5Oclose);
    if (object.get() < 0 || H5Iget_type(object.get()) != H5I_GROUP)
      throw Error(file.path_ + ": " + group + " is not a group");
  }
  file_ = Id(H5Gopen2(file.file_.get(), group.c_str(), H5P_DEFAULT), H5Gclose);
  if (file_.get() < 0) throw Error(file.path_ + ": the group " + group + " cannot be opened");
}

bool Reader::has(const std::string& name) const {
  return H5Lexists(file_.get(), name.c_str(), H5P_DEFAULT) > 0;
}

bool Reader::has_attribute(const std::string& name) const { return H5Aexists(file_.get(), name.c_str()) > 0; }

std::string Reader::string_attribute(const std::string& name) const {
  return read_string_attribute(file_.get(), name, path_);
}

double Reader::double_attribute(const std::string& name) const {
  const Id attribute = open_single_attribute(file_.get(), name, path_);
  const Id type(H5Aget_type(attribute.get()), H5Tclose);
  double value = 0.0;
  // float32 widens exactly; anything wider than float64 would not.
  if (H5Tget_class(type.get()) != H5T_FLOAT || H5Tget_size(type.get()) > sizeof(double) ||
      H5Aread(attribute.get(), H5T_NATIVE_DOUBLE, &value) < 0) {
    throw Error(path_ + ": attribute " + name + " is not a floating-point number");
  }
  return value;
}

std::int64_t Reader::int_attribute(const std::string& name) const {
  const Id attribute = open_single_attribute(file_.get(), name, path_);
  const Id type(H5Aget_type(attribute.get()), H5Tclose);
  std::int64_t value = 0;
  // Every signed integer fits in int64; an unsigned one only below 64 bits.
  const bool fits = H5Tget_class(type.get()) == H5T_INTEGER &&
                    (H5Tget_sign(type.get()) != H5T_SGN_NONE || H5Tget_size(type.get()) < sizeof(value)) &&
                    H5Tget_size(type.get()) <= sizeof(value);
  if (!fits || H5Aread(attribute.get(), H5T_NATIVE_INT64, &value) < 0) {
    throw Error(path_ + ": attribute " + name + " is not an integer");
  }
  return value;
}

Id Reader::open_dataset(const std::string& name) const {
  if (!has(name)) throw Error(path_ + ": has no variable " + name);
  // Only the file's own data: an external or soft link, external storage or a virtual dataset
  // would make us read another file (a FIFO, a device) that the user never named.
  H5L_info_t link{};
  if (H5Lget_info(file_.get(), name.c_str(), &link, H5P_DEFAULT) < 0 || link.type != H5L_TYPE_HARD) {
    throw Error(path_ + ": " + name + " is a link, not a variable of this file");
  }
  Id ds(H5Dopen2(file_.get(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (ds.get() < 0) throw Error(path_ + ": " + name + " is not a variable");
  const Id dcpl(H5Dget_create_plist(ds.get()), H5Pclose);
  const H5D_layout_t layout = H5Pget_layout(dcpl.get());
  if (layout == H5D_VIRTUAL || layout < 0 || H5Pget_external_count(dcpl.get()) != 0) {
    throw Error(path_ + ": " + name + " keeps its data outside this file");
  }
  return ds;
}

std::vector<hsize_t> Reader::shape(const std::string& name) const {
  const Id ds = open_dataset(name);
  Id space(H5Dget_space(ds.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) throw Error(path_ + ": cannot read the shape of " + name);
  std::vector<hsize_t> shape(rank);
  H5Sget_simple_extent_dims(space.get(), shape.data(), nullptr);
  return shape;
}

hsize_t Reader::index_dimension(const std::string& name, std::int32_t first) const {
  const std::vector<hsize_t> s = shape(name);
  if (s.size() != 1) throw Error(path_ + ": " + name + " is not one-dimensional");
  const std::vector<std::int32_t> values = read<std::int32_t>(name, s);
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (values[i] != first + static_cast<std::int64_t>(i)) {
      throw Error(path_ + ": " + name + " is not numbered " + std::to_string(first) + ", " +
                  std::to_string(first + 1) + ", ...");
    }
  }
  return s[0];
}

template <class T>
std::vector<T> Reader::read(const std::string& name, const std::vector<hsize_t>& expected,
                            const Range& range) const {
  if (shape(name) != expected) throw Error(path_ + ": " + name + " does not have the expected shape");
  const Id ds = open_dataset(name);
  const Id type(H5Dget_type(ds.get()), H5Tclose);
  if (!is_stored_as<T>(type.get())) {
    throw Error(path_ + ": " + name + " is " + type_name(type.get()) + ", not " + stored_name<T>());
  }
  hsize_t total = 1;
  for (hsize_t n : expected) total *= n;
  const bool whole = range.first == 0 && range.count >= total;
  if (!whole && (range.first > total || range.count > total - range.first)) {
    throw Error("internal: a range beyond the " + std::to_string(total) + " values of " + name);
  }
  const hsize_t count = whole ? total : range.count;
  if (count == 0) return {};
  // Storage that cannot hold the values the shape claims: a damaged or hostile file, which
  // must not make us allocate what it does not have.
  const hsize_t stored = H5Dget_storage_size(ds.get());
  if (total / kMaxExpansion > stored / sizeof(T)) {
    throw Error(path_ + ": " + name + " claims " + std::to_string(total) + " values but stores only " +
                std::to_string(stored) + " bytes (truncated or damaged file?)");
  }
  std::vector<T> values;
  try {
    values.resize(count);
  } catch (const std::bad_alloc&) {
    throw Error(path_ + ": not enough memory for the " + std::to_string(count) + " values of " + name);
  }
  herr_t read = 0;
  if (whole) {
    read = H5Dread(ds.get(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  } else {
    const Id file_space(check(H5Dget_space(ds.get()), "get the dataspace of " + name), H5Sclose);
    select_range(file_space.get(), range.first, count);
    const Id memory_space(check(H5Screate_simple(1, &count, nullptr), "create a dataspace"), H5Sclose);
    read =
        H5Dread(ds.get(), native_type<T>(), memory_space.get(), file_space.get(), H5P_DEFAULT, values.data());
  }
  if (read < 0) throw Error(path_ + ": cannot read " + name + " (truncated or damaged file?)");
  return values;
}

std::vector<std::int8_t> Reader::read_flags(const std::string& name, const std::vector<hsize_t>& expected,
                                            const FlagSet& flags, const Range& range) const {
  std::vector<std::int8_t> values = read<std::int8_t>(name, expected, range);
  const Id ds = open_dataset(name);
  const std::string where = path_ + ": " + name;
  const auto different = [&] {
    return Error(where + " has flags other than this build's (" + flags.meanings + ")");
  };
  if (H5Aexists(ds.get(), "flag_values") <= 0) throw Error(where + " has no flag_values");
  {
    const Id attribute(H5Aopen(ds.get(), "flag_values", H5P_DEFAULT), H5Aclose);
    const Id type(H5Aget_type(attribute.get()), H5Tclose);
    const Id space(H5Aget_space(attribute.get()), H5Sclose);
    if (H5Tget_class(type.get()) != H5T_INTEGER ||
        H5Sget_simple_extent_npoints(space.get()) != static_cast<hssize_t>(flags.values.size())) {
      throw different();
    }
    std::vector<std::int64_t> stored(flags.values.size());
    if (H5Aread(attribute.get(), H5T_NATIVE_INT64, stored.data()) < 0 ||
        !std::equal(stored.begin(), stored.end(), flags.values.begin())) {
      throw different();
    }
  }
  if (read_string_attribute(ds.get(), "flag_meanings", where) != flags.meanings) throw different();
  std::array<bool, 256> known{};
  for (std::int8_t v : flags.values) known[static_cast<std::uint8_t>(v)] = true;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!known[static_cast<std::uint8_t>(values[i])]) {
      throw Error(where + " holds " + std::to_string(values[i]) + " at index " +
                  std::to_string(range.first + i) + ", which is not one of its flag_values (" +
                  flags.meanings + ")");
    }
  }
  return values;
}

template std::vector<double> Reader::read<double>(const std::string&, const std::vector<hsize_t>&,
                                                  const Range&) const;
template std::vector<std::int8_t> Reader::read<std::int8_t>(const std::string&, const std::vector<hsize_t>&,
                                                            const Range&) const;
template std::vector<std::int32_t> Reader::read<std::int32_t>(const std::string&, const std::vector<hsize_t>&,
                                                              const Range&) const;

} // namespace slipwalk::h5
