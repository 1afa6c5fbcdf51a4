#pragma once
// What the fuzz targets share: a scratch folder to work in, a command line from the input
// (one argument a line), and an HDF5 file from the input (tests/fuzz/h5_text.cpp).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace slipwalk::fuzz {

/// A folder of its own for this process, made the working directory at the first call, so
/// that the outputs a command line names land there; returns `name` in it.
std::string scratch(const std::string& name);

/// argv of `program` and the input's lines.
class Arguments {
 public:
  Arguments(const std::uint8_t* data, std::size_t size, const char* program);
  int argc() const { return static_cast<int>(pointers_.size()) - 1; }
  const char* const* argv() const { return pointers_.data(); }

 private:
  std::vector<std::string> words_;
  std::vector<const char*> pointers_;
};

/// Writes the HDF5 file the input makes to `path`: the input itself where it begins with the
/// HDF5 signature, else the file its text describes (see describe_h5.py), made with HDF5's own
/// calls so that the reader meets what HDF5 accepts: any types, shapes, values, attributes.
void write_input_file(const std::uint8_t* data, std::size_t size, const std::string& path);

} // namespace slipwalk::fuzz
