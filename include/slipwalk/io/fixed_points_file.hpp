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

/// The layout version this build writes and reads (root attribute `slipwalk_schema`).
inline constexpr std::int64_t kFixedPointsSchemaVersion = 3; // 2: near_bifurcation; 3: gait

/// The RK4 step of the stride map find_fixed_points (and the Python module) take unless told
/// otherwise [s]: a tenth of the scan's, so that the map's error stays far below Newton's
/// tolerance.
inline constexpr double kDefaultMapDt = 1e-4;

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

/// The variables on `fixed_point`: one gait each.
inline constexpr std::array<Field<FixedPoint>, 16> kFixedPointFields{{
    {"energy", "J", "total energy", FieldType::float64, [](const FixedPoint& g, int) { return g.energy; },
     [](FixedPoint& g, int, double v) { g.energy = v; }},
    {"alpha", "rad", "touchdown angle", FieldType::float64, [](const FixedPoint& g, int) { return g.alpha; },
     [](FixedPoint& g, int, double v) { g.alpha = v; }},
    {"y", "m", "height at the VLO", FieldType::float64, [](const FixedPoint& g, int) { return g.z.y; },
     [](FixedPoint& g, int, double v) { g.z.y = v; }},
    {"vy", "m s-1", "vertical velocity at the VLO", FieldType::float64,
     [](const FixedPoint& g, int) { return g.z.vy; }, [](FixedPoint& g, int, double v) { g.z.vy = v; }},
    {"vx", "m s-1", "horizontal velocity at the VLO", FieldType::float64,
     [](const FixedPoint& g, int) { return g.vx; }, [](FixedPoint& g, int, double v) { g.vx = v; }},
    {"stable", "", "both eigenvalues inside the unit circle", FieldType::int8,
     [](const FixedPoint& g, int) { return double(g.stable); },
     [](FixedPoint& g, int, double v) { g.stable = v != 0.0; }, nullptr,
     [] { return yes_no("unstable", "stable"); }},
    {"near_bifurcation", "",
     "an eigenvalue within 1e-3 of +1 or -1, or of modulus within 1e-3 of 1 (a complex pair)",
     FieldType::int8, [](const FixedPoint& g, int) { return double(near_bifurcation(g)); },
     [](FixedPoint&, int, double) {}, // follows from the eigenvalues, which the reader reads
     nullptr, [] { return yes_no("far", "near"); }},
    {"max_modulus", "1", "largest eigenvalue modulus of the one-stride map", FieldType::float64,
     [](const FixedPoint& g, int) { return g.eig.max_modulus; },
     [](FixedPoint& g, int, double v) { g.eig.max_modulus = v; }},
    {"step_length", "m", "step length", FieldType::float64,
     [](const FixedPoint& g, int) { return g.step_length; },
     [](FixedPoint& g, int, double v) { g.step_length = v; }},
    {"step_time", "s", "time from VLO to VLO", FieldType::float64,
     [](const FixedPoint& g, int) { return g.step_time; },
     [](FixedPoint& g, int, double v) { g.step_time = v; }},
    {"speed", "m s-1", "mean forward speed, step length over step time", FieldType::float64,
     [](const FixedPoint& g, int) { return g.speed; }, [](FixedPoint& g, int, double v) { g.speed = v; }},
    {"newton_iterations", "", "Newton iterations", FieldType::int32,
     [](const FixedPoint& g, int) { return double(g.iterations); },
     [](FixedPoint& g, int, double v) { g.iterations = int(v); }},
    {"residual", "", "max |P(z*) - z*| over (y [m], vy [m/s])", FieldType::float64,
     [](const FixedPoint& g, int) { return g.residual; },
     [](FixedPoint& g, int, double v) { g.residual = v; }, nullptr, nullptr, nullptr, 3},
    {"eig_re", "1", "eigenvalue of dP/dz, real part", FieldType::float64,
     [](const FixedPoint& g, int i) { return g.eig.values[i].real(); },
     [](FixedPoint& g, int i, double v) { g.eig.values[i].real(v); }, "eig", nullptr, "/eigenvalues/#/re"},
    {"eig_im", "1", "eigenvalue of dP/dz, imaginary part", FieldType::float64,
     [](const FixedPoint& g, int i) { return g.eig.values[i].imag(); },
     [](FixedPoint& g, int i, double v) { g.eig.values[i].imag(v); }, "eig", nullptr, "/eigenvalues/#/im"},
    {"gait", "", "the gait, by the contact sequence of its stride", FieldType::int8,
     [](const FixedPoint& g, int) { return double(g.gait); },
     [](FixedPoint& g, int, double v) { g.gait = Gait(int(v)); }, nullptr,
     [] { return flag_set(kGaitNames); }},
}};

/// The variables on `candidate`: the grid configurations of a scan that met the seed's
/// criterion (none in point mode).
inline constexpr std::array<Field<Candidate>, 4> kCandidateFields{{
    {"candidate_energy", "J", "energy of the configuration", FieldType::float64,
     [](const Candidate& c, int) { return c.energy; }, [](Candidate& c, int, double v) { c.energy = v; }},
    {"candidate_alpha", "rad", "touchdown angle of the configuration", FieldType::float64,
     [](const Candidate& c, int) { return c.alpha; }, [](Candidate& c, int, double v) { c.alpha = v; }},
    {"candidate_y0", "m", "initial height of the configuration", FieldType::float64,
     [](const Candidate& c, int) { return c.y0; }, [](Candidate& c, int, double v) { c.y0 = v; }},
    {"candidate_fixed_point", "", "fixed point Newton reached from the configuration (-1: none)",
     FieldType::int32, [](const Candidate& c, int) { return double(c.gait); },
     [](Candidate& c, int, double v) { c.gait = int(v); }},
}};

/// The fixed-points file's whole content for `report`: the root attributes (the header with
/// `provenance`, the mode, source and settings), the dimensions and the variables.
Dataset fixed_points_dataset(const FixedPointsReport& report, const Provenance& provenance);

/// Writes fixed_points_dataset(report, p) to `path` (a temporary name: see PendingOutput).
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
