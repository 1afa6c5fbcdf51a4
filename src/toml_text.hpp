#pragma once
/// \file
/// The experiment files' TOML, read and written the same way by the scan's reader (config.cpp)
/// and the atlas's (atlas_config.cpp); private to the I/O library.
#include <toml++/toml.h>

#include <string>
#include <string_view>

namespace slipwalk {

/// "file:line" of a place in a TOML text, for a message.
std::string where(const std::string& source, const toml::source_region& region);

/// A number as TOML reads it back exactly: 17 significant digits, always a float.
std::string number_text(double v);

/// The text of the experiment file `path`: only a regular file (not a directory, a FIFO or
/// /dev/zero), read up to a bound that parse_toml refuses beyond. Error if it cannot be read.
std::string read_config_text(const std::string& path);

/// `text` as a TOML document, `source` naming it in messages. Error, with the line, where it is
/// too long, nests deeper than toml++ can recurse (checked before it parses), or is malformed.
toml::table parse_toml(std::string_view text, const std::string& source);

} // namespace slipwalk
