// Fuzz target: a file reader, on the HDF5 file the input describes (tests/fuzz/describe_h5.py)
// or, where the input begins with the HDF5 signature, is. Built once a reader
// (tests/fuzz/CMakeLists.txt): READER_HEADER declares READ.
#include <cstdint>

#include <slipwalk/io/error.hpp>
#include READER_HEADER
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = slipwalk::fuzz::scratch("input.h5");
  slipwalk::fuzz::write_input_file(data, size, path);
  try {
    slipwalk::READ(path);
  } catch (const slipwalk::Error&) {
  }
  return 0;
}
