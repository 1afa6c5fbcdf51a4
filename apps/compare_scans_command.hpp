#pragma once
/// \file
/// compare_scans' command line, parsed apart from its run, for the app and its fuzzer.
#include <string>

namespace slipwalk {

/// The two scan files compare_scans is asked to compare.
struct CompareScansCommand {
  std::string a;
  std::string b;
};

/// Parses compare_scans' arguments into `command`: -1 when the comparison should go on, else the
/// exit code, with the help or a one-line error printed. Reads neither file.
int parse_compare_scans_command(int argc, const char* const* argv, CompareScansCommand& command);

} // namespace slipwalk
