#pragma once
/// \file
/// The scan file (`scan.h5`): grid, per-configuration results and provenance in one HDF5 file
/// that h5py and xarray (netCDF-4) read with named dimensions. See README.md for its layout.
#include <cstdint>
#include <string>

#include <slipwalk/scan.hpp>

#include <slipwalk/io/dataset.hpp>
#include <slipwalk/io/integrators.hpp>
#include <slipwalk/io/provenance.hpp>

namespace slipwalk {

/// The layout version this build writes and reads (root attribute `slipwalk_schema`).
inline constexpr std::int64_t kScanSchemaVersion = 1;

/// What a scan file holds besides the results: how they were made.
struct ScanRun {
  ScanSpec spec;
  Integrator integrator;
  std::int64_t begin = 0; ///< the index range computed, [begin, end)
  std::int64_t end = 0;
  double wall_seconds = 0.0;
  int threads = 1;
};

/// The scan file's whole content: the root attributes (the header with `provenance`, the
/// settings, the configuration text), the grid's dimensions and the variables. The
/// per-configuration variables refer to `results`' arrays, so it must not outlive them.
Dataset scan_dataset(const ScanRun& run, const ScanResults& results, const Provenance& provenance);

/// Writes scan_dataset(run, results, provenance) to `path` (a temporary name: see PendingOutput).
void write_scan_file(const std::string& path, const ScanRun& run, const ScanResults& results,
                     const Provenance& provenance);

/// A scan file read back.
struct ScanFile {
  ScanRun run;
  ScanResults results;
  std::string configuration; ///< the TOML text of the scan
};

/// Reads a scan file written by scan_grid; throws Error naming the problem if `path` is not one
/// (missing, not HDF5, truncated, a schema this build does not know, missing variables).
ScanFile read_scan_file(const std::string& path);

} // namespace slipwalk
