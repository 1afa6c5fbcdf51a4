#include <slipwalk/io/provenance.hpp>

#include <ctime>

#include <slipwalk/version.hpp>

#include "slipwalk_revision.hpp"

namespace slipwalk {
namespace {

std::string shell_quoted(const std::string& word) {
  if (!word.empty() && word.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                              "0123456789-_=./,:+@%") == std::string::npos) {
    return word;
  }
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

} // namespace

Provenance make_provenance(const std::string& program, int argc, char** argv) {
  Provenance p{program, SLIPWALK_VERSION_STRING, kSlipwalkGitRevision, {}, {}};
  for (int i = 0; i < argc; ++i) {
    if (i > 0) p.command_line += ' ';
    p.command_line += shell_quoted(argv[i]);
  }
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &utc);
  p.created_utc = buffer;
  return p;
}

} // namespace slipwalk
