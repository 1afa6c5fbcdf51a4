#pragma once
/// \file
/// Where a file came from: the program, its version and git revision, the command line, the time.
#include <hdf5.h>

#include <cstdint>
#include <string>

#include <slipwalk/model.hpp>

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

/// The attributes every slipwalk file's root begins with: its kind (`slipwalk_file`) and layout
/// version (`slipwalk_schema`), which readers check, the CF conventions, a title, and the
/// provenance (program, version, git revision, command line, UTC time).
void write_header(hid_t root, const std::string& kind, std::int64_t schema, const std::string& title,
                  const Provenance& p);

/// The model parameters as attributes of `object`: mass, leg_length, stiffness, gravity.
void write_model(hid_t object, const ModelParameters& model);

} // namespace slipwalk
