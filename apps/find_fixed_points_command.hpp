#pragma once
/// \file
/// find_fixed_points' command line, parsed and validated apart from its run, for the app and its
/// fuzzer.
#include <string>

#include <slipwalk/fixed_points.hpp>

#include <slipwalk/io/integrators.hpp>

namespace slipwalk {

/// What find_fixed_points is asked to do, validated.
struct FindFixedPointsCommand {
  bool point_mode = false;
  std::string scan_path; ///< scan mode: the scan file
  std::string output;    ///< empty for none (point mode without -o)
  bool overwrite = false;
  bool json = false;
  int threads = 0;      ///< 0: OpenMP's default
  double map_dt = 1e-4; ///< [s]
  WalkSettings point;   ///< point mode: the angle, model and rules; dt = map_dt
  double energy = 0.0;  ///< point mode [J]
  PointSearch search;   ///< point mode: with the --guess starts
  NewtonOptions newton;
  Integrator integrator;
};

/// Parses and validates find_fixed_points' arguments into `command`: -1 when the search should
/// go on, else the exit code, with the help or a one-line error printed. Reads no scan; touches
/// the file system only to check the output (check_output_path).
int parse_find_fixed_points_command(int argc, const char* const* argv, FindFixedPointsCommand& command);

} // namespace slipwalk
