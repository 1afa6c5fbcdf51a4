#pragma once
/// \file
/// Where a file came from: the program, its version and git revision, the command line, the time.
#include <string>

namespace slipwalk {

struct Provenance {
  std::string program;
  std::string version;
  std::string git_revision;
  std::string command_line; ///< the arguments as given, shell-quoted where needed
  std::string created_utc;  ///< ISO 8601
};

/// The provenance of this process, run as `argv`.
Provenance make_provenance(const std::string& program, int argc, char** argv);

} // namespace slipwalk
