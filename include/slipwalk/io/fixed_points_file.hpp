#pragma once
/// \file
/// Reporting fixed points: the `fixed_points.h5` file, the table on stdout and the JSON.
#include <cstdint>
#include <string>
#include <vector>

#include <slipwalk/fixed_points.hpp>

#include <slipwalk/io/integrators.hpp>
#include <slipwalk/io/provenance.hpp>

namespace slipwalk {

/// The layout version this build writes and reads (root attribute `slipwalk_schema`).
inline constexpr std::int64_t kFixedPointsSchemaVersion = 1;

/// One grid configuration the seed's criterion picked, and the gait it led to.
struct Candidate {
  double energy;   ///< [J]
  double alpha;    ///< [rad]
  double y0;       ///< [m]
  GridIndex index; ///< on the scan's grid (not in the file: -1s when read back)
  int gait;        ///< index into the gaits, -1 where Newton did not converge
};

/// Everything find_fixed_points reports.
struct FixedPointsReport {
  std::string mode; ///< "scan" or "point"
  ModelParameters model;
  Rules rules = Rules::physical;
  Integrator integrator;
  double map_dt = 0.0; ///< [s]
  NewtonOptions newton;
  std::string source; ///< scan mode: the scan file and its git revision
  std::vector<FixedPoint> gaits;
  std::vector<Candidate> candidates; ///< scan mode only
  double wall_seconds = 0.0;
};

/// Writes the report to `path` (a temporary name: see PendingOutput).
void write_fixed_points_file(const std::string& path, const FixedPointsReport& report, const Provenance& p);

/// A fixed-point file read back.
struct FixedPointsFile {
  FixedPointsReport report; ///< the gaits as stored: no Jacobian, no eigenvectors
  Provenance provenance;
};

/// Reads a file written by write_fixed_points_file; throws Error naming the problem if `path`
/// is not one (missing, not HDF5, truncated, a schema this build does not know, a missing or
/// ill-typed variable, invalid settings, a candidate's gait that is not one of the file's).
FixedPointsFile read_fixed_points_file(const std::string& path);

/// The human-readable table of the gaits, with the grid configurations that led to each.
std::string fixed_points_table(const FixedPointsReport& report);

/// {"fixed_points": [{"energy": ..., "alpha": ..., "y": ..., "vy": ..., "eigenvalues": [...], ...}]}
std::string fixed_points_json(const FixedPointsReport& report);

} // namespace slipwalk
