#pragma once
/// \file
/// Reporting fixed points: the `fixed_points.h5` file, the table on stdout and the JSON. The
/// file's variables are the fields below, on the dimensions `fixed_point` (and `eig`: the two
/// eigenvalues, largest modulus first) and `candidate`; fixed_points_dataset gives the whole
/// file's content, which write_fixed_points_file writes and the Python module returns.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <slipwalk/fixed_points.hpp>

#include <slipwalk/io/dataset.hpp>
#include <slipwalk/io/integrators.hpp>
#include <slipwalk/io/provenance.hpp>

namespace slipwalk {

inline constexpr std::int64_t kFixedPointsSchemaVersion = 1;

/// The RK4 step of the stride map find_fixed_points (and the Python module) take unless told
/// otherwise [s]: a tenth of the scan's, so that the map's error stays far below Newton's
/// tolerance.
inline constexpr double kDefaultMapDt = 1e-4;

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

/// The variables on `fixed_point`: one gait each.
inline constexpr std::array<Field<FixedPoint>, 14> kFixedPointFields{{
    {"energy", "J", "total energy", FieldType::float64, [](const FixedPoint& g, int) { return g.energy; }},
    {"alpha", "rad", "touchdown angle", FieldType::float64, [](const FixedPoint& g, int) { return g.alpha; }},
    {"y", "m", "height at the VLO", FieldType::float64, [](const FixedPoint& g, int) { return g.z.y; }},
    {"vy", "m s-1", "vertical velocity at the VLO", FieldType::float64,
     [](const FixedPoint& g, int) { return g.z.vy; }},
    {"vx", "m s-1", "horizontal velocity at the VLO", FieldType::float64,
     [](const FixedPoint& g, int) { return g.vx; }},
    {"stable", "", "both eigenvalues inside the unit circle", FieldType::int8,
     [](const FixedPoint& g, int) { return double(g.stable); }, nullptr,
     [] {
       return FlagSet{{0, 1}, "unstable stable"};
     }},
    {"max_modulus", "1", "largest eigenvalue modulus of the one-stride map", FieldType::float64,
     [](const FixedPoint& g, int) { return g.eig.max_modulus; }},
    {"step_length", "m", "step length", FieldType::float64,
     [](const FixedPoint& g, int) { return g.step_length; }},
    {"step_time", "s", "time from VLO to VLO", FieldType::float64,
     [](const FixedPoint& g, int) { return g.step_time; }},
    {"speed", "m s-1", "mean forward speed, step length over step time", FieldType::float64,
     [](const FixedPoint& g, int) { return g.speed; }},
    {"newton_iterations", "", "Newton iterations", FieldType::int32,
     [](const FixedPoint& g, int) { return double(g.iterations); }},
    {"residual", "", "max |P(z*) - z*| over (y [m], vy [m/s])", FieldType::float64,
     [](const FixedPoint& g, int) { return g.residual; }},
    {"eig_re", "1", "eigenvalue of dP/dz, real part", FieldType::float64,
     [](const FixedPoint& g, int i) { return g.eig.values[i].real(); }, "eig"},
    {"eig_im", "1", "eigenvalue of dP/dz, imaginary part", FieldType::float64,
     [](const FixedPoint& g, int i) { return g.eig.values[i].imag(); }, "eig"},
}};

/// The variables on `candidate`: the grid configurations of a scan that met the seed's
/// criterion (none in point mode).
inline constexpr std::array<Field<Candidate>, 4> kCandidateFields{{
    {"candidate_energy", "J", "energy of the configuration", FieldType::float64,
     [](const Candidate& c, int) { return c.energy; }},
    {"candidate_alpha", "rad", "touchdown angle of the configuration", FieldType::float64,
     [](const Candidate& c, int) { return c.alpha; }},
    {"candidate_y0", "m", "initial height of the configuration", FieldType::float64,
     [](const Candidate& c, int) { return c.y0; }},
    {"candidate_fixed_point", "", "fixed point Newton reached from the configuration (-1: none)",
     FieldType::int32, [](const Candidate& c, int) { return double(c.gait); }},
}};

/// The fixed-points file's whole content for `report`: the root attributes (the header with
/// `provenance`, the mode, source and settings), the dimensions and the variables.
Dataset fixed_points_dataset(const FixedPointsReport& report, const Provenance& provenance);

/// Writes fixed_points_dataset(report, p) to `path` (a temporary name: see PendingOutput).
void write_fixed_points_file(const std::string& path, const FixedPointsReport& report, const Provenance& p);

/// The human-readable table of the gaits, with the grid configurations that led to each.
std::string fixed_points_table(const FixedPointsReport& report);

/// {"fixed_points": [{"energy": ..., "alpha": ..., "y": ..., "vy": ..., "eigenvalues": [...], ...}]}
std::string fixed_points_json(const FixedPointsReport& report);

} // namespace slipwalk
