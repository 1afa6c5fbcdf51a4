#pragma once
/// \file
/// The one exception type of the compiled parts: a problem with input or files, in one line.
#include <stdexcept>
#include <string>

namespace slipwalk {

/// What the apps print after "<program>: error: " before exiting non-zero.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

} // namespace slipwalk
