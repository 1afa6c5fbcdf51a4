#pragma once
/// \file
/// gait_atlas's command line, parsed and validated apart from its run, for the app and its fuzzer.
#include <optional>
#include <string>

#include <slipwalk/stride_map.hpp>

#include <slipwalk/io/atlas_config.hpp>

namespace slipwalk {

/// What gait_atlas is asked to do, validated.
struct GaitAtlasCommand {
  AtlasSpec spec;
  std::string start_text;        ///< families: --start as given, for messages; empty for none
  std::optional<VloState> start; ///< families: Newton from it only, instead of the point search
  std::string output;            ///< empty for none (families without -o)
  bool overwrite = false;
  bool json = false;
  bool quiet = false;
  int threads = 0; ///< 0: all cores
};

/// Parses and validates gait_atlas' arguments into `command`: -1 when the atlas should go on,
/// else the exit code, with the help or a one-line error printed. Reads the experiment file if
/// one is named; touches the file system otherwise only to check the output (check_output_path).
int parse_gait_atlas_command(int argc, const char* const* argv, GaitAtlasCommand& command);

} // namespace slipwalk
