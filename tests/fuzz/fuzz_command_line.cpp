// Fuzz target: an app's command line (one argument a line of the input), parsed and validated
// as the app does before its run. Built once an app (tests/fuzz/CMakeLists.txt): COMMAND_HEADER
// declares COMMAND, which PARSE fills for PROGRAM.
#include <cstdint>

#include COMMAND_HEADER
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  slipwalk::fuzz::scratch(""); // outputs named relative to it
  const slipwalk::fuzz::Arguments arguments(data, size, PROGRAM);
  slipwalk::COMMAND command;
  slipwalk::PARSE(arguments.argc(), arguments.argv(), command);
  return 0;
}
