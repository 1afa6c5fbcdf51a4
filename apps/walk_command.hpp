#pragma once
/// \file
/// walk's command line, parsed and validated apart from its run, for the app and its fuzzer.
#include <string>

#include <slipwalk/trajectory.hpp>

namespace slipwalk {

/// What walk is asked to do, validated.
struct WalkCommand {
  WalkSpec spec;
  std::string output; ///< the trajectory file; empty for none
  bool overwrite = false;
  bool json = false; ///< the events and samples as JSON on stdout instead of the table
};

/// Parses and validates walk's arguments into `command`: -1 when the walk should go on, else the
/// exit code, with the help or a one-line error printed. Touches the file system only to check
/// the output (check_output_path).
int parse_walk_command(int argc, const char* const* argv, WalkCommand& command);

} // namespace slipwalk
