// Fuzz target: the experiment files (TOML), as scan_grid's --config and a file's configuration
// attribute read them, and gait_atlas's --config. Besides not crashing: a text that parses into a
// valid spec writes back (to_toml) to a text that parses into the same spec.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include <slipwalk/io/atlas_config.hpp>
#include <slipwalk/io/config.hpp>
#include <slipwalk/io/error.hpp>

namespace {

/// Parses `input` with `parse`; where that gives a valid spec, checks that it writes back to
/// a text that parses into the same spec.
template <class Parse>
void check(std::string_view input, Parse parse) {
  using namespace slipwalk;
  decltype(parse(input)) spec;
  try {
    spec = parse(input);
  } catch (const Error&) {
    return;
  }
  if (!validate(spec).empty()) return;
  const std::string text = to_toml(spec);
  if (to_toml(parse(text)) != text) std::abort();
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace slipwalk;
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  check(input, [](std::string_view text) { return parse_scan_config(text, "fuzz.toml"); });
  check(input, [](std::string_view text) { return parse_atlas_config(text, "fuzz.toml"); });
  return 0;
}
