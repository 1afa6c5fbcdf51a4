#pragma once
/// \file
/// The apps' choice of integrator for the walkers: the core's RK4 (at the spec's dt, events
/// located), or CVODE where this build has it (SLIPWALK_WITH_CVODE). Only integrators.cpp
/// knows whether it has; the apps ask it.
#include <cstdint>
#include <optional>
#include <string>

#include <slipwalk/fixed_points.hpp>
#include <slipwalk/scan.hpp>

#include <slipwalk/io/cvode_walker.hpp>

namespace slipwalk {

/// An integrator by name, with CVODE's options (unused by RK4).
struct Integrator {
  std::string name = "rk4"; ///< "rk4" or "cvode"
  CvodeOptions cvode;
};

/// Whether this build has the CVODE walker.
bool cvode_built();

/// A problem with `integrator` as a file may record it, whether or not this build has CVODE,
/// or an empty string: "rk4", or "cvode" with rtol in [1e-15, 1e-2], atol in (0, 1] [m, m/s] and
/// max_step 0 (none) or in [kMinTimeStep, 1] s.
std::string validate_record(const Integrator& integrator);

/// validate_record, and "cvode" only in a build with CVODE: the integrator to run.
std::string validate(const Integrator& integrator);

/// The noise of the stride map computed by `integrator` (RK4 at `map_dt` [s]) [m, m/s].
double map_accuracy(const Integrator& integrator, double map_dt);

/// A problem with the Jacobian's difference step `h` [m, m/s] for the map of `integrator`, or an
/// empty string: h must lie in [1e5 map_accuracy, 1e-3], where differences are a derivative
/// rather than rounding noise (a step of 1e-17 gave lambda = 0, "stable", for |lambda| = 1.118).
std::string validate_difference_step(const Integrator& integrator, double map_dt, double h);

/// validate_difference_step for a map differentiated as `derivatives` says (by differences), or
/// an empty string: what every app and Python check before they differentiate.
std::string validate_jacobian(const Integrator& integrator, double map_dt,
                              const DerivativeOptions& derivatives);

/// "rk4 dt <dt> s" or "cvode rtol <rtol> atol <atol>[ max step <h> s]", for reports; `dt` [s]
/// is RK4's step.
std::string describe(const Integrator& integrator, double dt);

/// A parameter of the stride map (parameters.hpp) by name; throws Error naming the choices
/// otherwise.
Parameter parse_parameter_name(const std::string& name);

/// "variational" or "differences" to JacobianMethod; throws Error naming the choices otherwise.
JacobianMethod parse_jacobian(const std::string& name);

/// Sets newton.jacobian and newton.difference_step from the user's choices (unset: not given):
/// variational by default for rk4, always differences for cvode (at step 1e-5 unless given,
/// its map being smooth only to its tolerance); a difference step only with differences.
/// Throws Error naming the option (as find_fixed_points spells it) otherwise.
void choose_jacobian(NewtonOptions& newton, const Integrator& integrator,
                     const std::optional<std::string>& method, std::optional<double> difference_step);

/// "variational", or "differences, step <h>", for reports.
std::string describe(const NewtonOptions& newton);

/// run_scan (scan.hpp) with the walkers of `integrator`; throws Error if it is not valid.
bool run_scan(const Integrator& integrator, const ScanSpec& spec, std::int64_t begin, std::int64_t end,
              ScanResults& results, const ScanOptions& options);

/// fixed_points_from_candidates (fixed_points.hpp) with the walkers of `integrator`; RK4 at
/// `map_dt`.
ScanFixedPoints fixed_points_from_candidates(const Integrator& integrator, const ScanSpec& spec,
                                             const SeedCandidates& found, double map_dt,
                                             const NewtonOptions& newton, const StopRequest& stop = {});

/// fixed_points_at (fixed_points.hpp) with the walkers of `integrator`; RK4 at `map.dt`.
std::vector<FixedPoint> fixed_points_at(const Integrator& integrator, const WalkSettings& map, double energy,
                                        const PointSearch& search, const NewtonOptions& newton,
                                        const StopRequest& stop = {});

} // namespace slipwalk
