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

inline constexpr std::int64_t kFixedPointsSchemaVersion = 1;

/// One grid configuration the seed's criterion picked, and the gait it led to.
struct Candidate {
  double energy; ///< [J]
  double alpha;  ///< [rad]
  double y0;     ///< [m]
  GridIndex index;
  int gait; ///< index into the gaits, -1 where Newton did not converge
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

/// The human-readable table of the gaits, with the grid configurations that led to each.
std::string fixed_points_table(const FixedPointsReport& report);

/// {"fixed_points": [{"energy": ..., "alpha": ..., "y": ..., "vy": ..., "eigenvalues": [...], ...}]}
std::string fixed_points_json(const FixedPointsReport& report);

} // namespace slipwalk
