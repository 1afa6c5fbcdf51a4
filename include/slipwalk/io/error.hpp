#pragma once
/// \file
/// The exception types of the compiled parts: a problem with input or files, in one line, and
/// the stop of a long operation on SIGINT, SIGTERM or SIGHUP.
#include <stdexcept>
#include <string>
#include <string_view>

namespace slipwalk {

/// What the apps print after "<program>: error: " before exiting non-zero.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// Thrown where a long operation (a file's write) stops because an interrupt arrived; the apps
/// report it as an interruption (exit 130), not as an error.
class Interrupted : public Error {
 public:
  Interrupted() : Error("interrupted") {}
};

/// `text` for a message: control characters (a newline, an escape sequence) shown as '?' so
/// the message stays one line, and cut after `limit` characters, with its length, so that a
/// hostile argument cannot flood the terminal.
inline std::string excerpt(std::string_view text, std::size_t limit = 500, std::string_view quote = "") {
  std::string out(quote);
  for (std::size_t i = 0; i < text.size() && i < limit; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    out += c < 0x20 || c == 0x7f ? '?' : static_cast<char>(c);
  }
  out += quote;
  if (text.size() > limit) out += "... (" + std::to_string(text.size()) + " characters)";
  return out;
}

/// A name from the input quoted for a message: excerpt() of its first `limit` characters.
inline std::string quote(std::string_view text, std::size_t limit = 60) { return excerpt(text, limit, "'"); }

} // namespace slipwalk
