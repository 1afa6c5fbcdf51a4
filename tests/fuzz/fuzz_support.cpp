#include "fuzz_support.hpp"

#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>

namespace slipwalk::fuzz {
namespace {

/// The most values a variable of the text gets written (more are declared, left unwritten), and
/// the most an attribute holds.
constexpr hsize_t kMaxWritten = 1 << 16;
constexpr hsize_t kMaxDeclared = hsize_t{1} << 40;

struct Silence {
  Silence() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};

/// A type of the text: f32, f64, i8 ... i64, u8 ... u64, str, strpad, vstr.
struct Type {
  hid_t id = -1; ///< a predefined type, or a string type to close
  bool is_float = false;
  bool is_string = false;
};

Type type_named(const std::string& name, std::size_t string_size) {
  static const struct {
    const char* name;
    hid_t (*id)();
    bool is_float;
  } numbers[] = {
      {"f32", [] { return H5T_IEEE_F32LE; }, true},   {"f64", [] { return H5T_IEEE_F64LE; }, true},
      {"i8", [] { return H5T_STD_I8LE; }, false},     {"i16", [] { return H5T_STD_I16LE; }, false},
      {"i32", [] { return H5T_STD_I32LE; }, false},   {"i64", [] { return H5T_STD_I64LE; }, false},
      {"u8", [] { return H5T_STD_U8LE; }, false},     {"u16", [] { return H5T_STD_U16LE; }, false},
      {"u32", [] { return H5T_STD_U32LE; }, false},   {"u64", [] { return H5T_STD_U64LE; }, false},
      {"f64be", [] { return H5T_IEEE_F64BE; }, true}, {"i8be", [] { return H5T_STD_I8BE; }, false},
  };
  for (const auto& n : numbers) {
    if (name == n.name) return {n.id(), n.is_float, false};
  }
  if (name != "str" && name != "strpad" && name != "vstr") return {};
  const hid_t id = H5Tcopy(H5T_C_S1);
  H5Tset_size(id, name == "vstr" ? H5T_VARIABLE : std::max<std::size_t>(string_size, 1));
  H5Tset_strpad(id, name == "strpad" ? H5T_STR_NULLPAD : H5T_STR_NULLTERM);
  return {id, false, true};
}

std::string unescape(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\\' && i + 1 < text.size()) {
      ++i;
      out += text[i] == 'n' ? '\n' : text[i] == '0' ? '\0' : text[i];
    } else {
      out += text[i];
    }
  }
  return out;
}

/// Makes what one line describes: `attr NAME TYPE SHAPE VALUES`, `var NAME TYPE SHAPE VALUES` or
/// `link NAME TARGET soft`; a line HDF5 refuses makes nothing.
void make(hid_t file, const std::string& line) {
  std::istringstream words(line);
  std::string what, name, type_name, shape_text;
  if (!(words >> what >> name >> type_name >> shape_text)) return;
  std::string rest;
  std::getline(words, rest);
  if (!rest.empty() && rest[0] == ' ') rest.erase(0, 1);
  if (what == "link") { // link NAME soft|external TARGET: SHAPE is the kind, TYPE the target
    if (shape_text == "soft") H5Lcreate_soft(type_name.c_str(), file, name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
    return;
  }
  std::vector<hsize_t> dims;
  hsize_t count = 1;
  if (shape_text != "-") {
    std::istringstream parts(shape_text);
    for (std::string part; std::getline(parts, part, ',');) {
      const unsigned long long n = std::strtoull(part.c_str(), nullptr, 10);
      if (n > kMaxDeclared || dims.size() == 4) return;
      dims.push_back(n);
      count = n == 0 ? 0 : count;
      if (n > 0 && count > kMaxDeclared / n) return;
      count *= n;
    }
  }
  const std::string text = unescape(rest);
  const Type type = type_named(type_name, text.size());
  if (type.id < 0) return;
  const hid_t space = dims.empty() ? H5Screate(H5S_SCALAR)
                                   : H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  // The values, zeros after those given, for a variable of at most kMaxWritten values; none:
  // declared only, its storage never allocated.
  std::vector<double> floats;
  std::vector<long long> ints;
  if (!type.is_string) {
    std::istringstream values(rest);
    for (std::string v; values >> v && floats.size() < kMaxWritten;) {
      floats.push_back(std::strtod(v.c_str(), nullptr));
      ints.push_back(std::strtoll(v.c_str(), nullptr, 0));
    }
  }
  const bool write = type.is_string || (!floats.empty() && count > 0 && count <= kMaxWritten);
  if (write && !type.is_string) {
    floats.resize(count, 0.0);
    ints.resize(count, 0);
  }
  const hid_t memory = type.is_string ? type.id : type.is_float ? H5T_NATIVE_DOUBLE : H5T_NATIVE_LLONG;
  const void* data =
      type.is_string  ? (H5Tis_variable_str(type.id) > 0 ? static_cast<const void*>(nullptr) : text.c_str())
      : type.is_float ? static_cast<const void*>(floats.data())
                      : ints.data();
  const char* text_pointer = text.c_str();
  if (type.is_string && H5Tis_variable_str(type.id) > 0) data = &text_pointer;
  if (what == "attr") {
    const std::size_t slash = name.rfind('/');
    const hid_t object =
        slash == std::string::npos ? file : H5Oopen(file, name.substr(0, slash).c_str(), H5P_DEFAULT);
    const std::string attribute = slash == std::string::npos ? name : name.substr(slash + 1);
    // An attribute is held whole in memory by HDF5 (no chunks), so only small ones are made.
    if (object >= 0 && count <= kMaxWritten && (!type.is_string || count == 1)) {
      H5Adelete(object, attribute.c_str());
      const hid_t a = H5Acreate2(object, attribute.c_str(), type.id, space, H5P_DEFAULT, H5P_DEFAULT);
      if (a >= 0 && write) H5Awrite(a, memory, data);
      if (a >= 0) H5Aclose(a);
    }
    if (object >= 0 && object != file) H5Oclose(object);
  } else if (what == "var" && !type.is_string) {
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    if (!dims.empty() && count > 0) {
      std::vector<hsize_t> chunk(dims);
      for (hsize_t& c : chunk) c = std::min<hsize_t>(c, 1024);
      H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data());
    }
    // A name "group/variable" makes the group too (an atlas file's).
    const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(lcpl, 1);
    const hid_t ds = H5Dcreate2(file, name.c_str(), type.id, space, lcpl, dcpl, H5P_DEFAULT);
    if (ds >= 0 && write) H5Dwrite(ds, memory, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
    if (ds >= 0) H5Dclose(ds);
    H5Pclose(lcpl);
    H5Pclose(dcpl);
  }
  H5Sclose(space);
  if (type.is_string) H5Tclose(type.id);
}

} // namespace

std::string scratch(const std::string& name) {
  static const std::string folder = [] {
    std::string pattern = (std::filesystem::temp_directory_path() / "slipwalk-fuzz-XXXXXX").string();
    const std::string made = mkdtemp(pattern.data());
    if (chdir(made.c_str()) != 0) std::abort();
    return made;
  }();
  return folder + "/" + name;
}

Arguments::Arguments(const std::uint8_t* data, std::size_t size, const char* program) {
  words_.emplace_back(program);
  std::string word;
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == '\n') {
      words_.push_back(word);
      word.clear();
    } else {
      word += static_cast<char>(data[i]);
    }
  }
  if (!word.empty()) words_.push_back(word);
  for (const std::string& w : words_) pointers_.push_back(w.c_str());
  pointers_.push_back(nullptr);
}

void write_input_file(const std::uint8_t* data, std::size_t size, const std::string& path) {
  static const Silence silence;
  if (size >= 8 && std::memcmp(data, "\x89HDF\r\n\x1a\n", 8) == 0) {
    FILE* out = std::fopen(path.c_str(), "wb");
    std::fwrite(data, 1, size, out);
    std::fclose(out);
    return;
  }
  const hid_t fcpl = H5Pcreate(H5P_FILE_CREATE);
  H5Pset_link_creation_order(fcpl, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_LATEST);
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl, fapl);
  H5Pclose(fapl);
  H5Pclose(fcpl);
  if (file < 0) std::abort();
  std::string line;
  for (std::size_t i = 0; i <= size; ++i) {
    if (i == size || data[i] == '\n') {
      make(file, line);
      line.clear();
    } else {
      line += static_cast<char>(data[i]);
    }
  }
  H5Fclose(file);
}

} // namespace slipwalk::fuzz
