// Fuzz target: the experiment file (TOML), as --config and a file's configuration attribute
// read it. Besides not crashing: a text that parses into a valid spec writes back (to_toml) to a
// text that parses into the same spec.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include <slipwalk/io/config.hpp>
#include <slipwalk/io/error.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace slipwalk;
  ScanSpec spec;
  try {
    spec = parse_scan_config(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.toml");
  } catch (const Error&) {
    return 0;
  }
  if (!validate(spec).empty()) return 0;
  const std::string text = to_toml(spec);
  if (to_toml(parse_scan_config(text, "to_toml")) != text) std::abort();
  return 0;
}
