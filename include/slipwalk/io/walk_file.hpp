#pragma once
/// \file
/// The walk file (`walk.h5`): one walk's trajectory and events with provenance, in one HDF5
/// file that h5py and xarray (netCDF-4) read with named dimensions. See README.md for its
/// layout.
#include <cstdint>
#include <string>

#include <slipwalk/trajectory.hpp>

#include <slipwalk/io/provenance.hpp>

namespace slipwalk {

/// The layout version this build writes and reads (root attribute `slipwalk_schema`).
inline constexpr std::int64_t kWalkSchemaVersion = 1;

/// Writes the walk `result` of `spec` to `path` (a temporary name: see PendingOutput).
void write_walk_file(const std::string& path, const WalkSpec& spec, const WalkResult& result,
                     const Provenance& provenance);

/// A walk file read back.
struct WalkFile {
  WalkSpec spec;     ///< the walk's settings, validated
  WalkResult result; ///< its outcome, events and samples
  Provenance provenance;
};

/// Reads a walk file written by write_walk_file; throws Error naming the problem if `path` is
/// not one (missing, not HDF5, truncated, a schema this build does not know, a missing or
/// ill-typed variable, invalid settings, an unknown phase or event kind).
WalkFile read_walk_file(const std::string& path);

} // namespace slipwalk
