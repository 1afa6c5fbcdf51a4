#include <slipwalk/io/integrators.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>

#include <slipwalk/limits.hpp>

#include <slipwalk/io/error.hpp>

namespace slipwalk {

bool cvode_built() { return SLIPWALK_WITH_CVODE != 0; }

std::string validate_record(const Integrator& integrator) {
  if (integrator.name == "rk4") return {};
  if (integrator.name != "cvode")
    return "unknown integrator " + quote(integrator.name) + " (choose rk4 or cvode)";
  const CvodeOptions& o = integrator.cvode;
  for (const auto& [p, v] :
       {std::pair{Parameter::rtol, o.relative_tolerance}, std::pair{Parameter::atol, o.absolute_tolerance}}) {
    if (std::string problem = check_parameter(p, v); !problem.empty()) return problem;
  }
  if (o.max_step != 0.0) return check_parameter(Parameter::max_step, o.max_step); // 0: none
  return {};
}

std::string validate(const Integrator& integrator) {
  if (std::string problem = validate_record(integrator); !problem.empty()) return problem;
  if (integrator.name == "cvode" && !cvode_built()) {
    return "this build has no CVODE (install SUNDIALS and configure with -DSLIPWALK_WITH_CVODE=ON)";
  }
  return {};
}

double map_accuracy(const Integrator& integrator, double map_dt) {
  // Measured at the seed's example gait: the RK4 map's rounding noise grows as the square root
  // of its steps, about 1e-16 sqrt(1 s / dt); CVODE's stays near 1e-12 at any tighter tolerance.
  if (integrator.name == "cvode") return std::max(1e-2 * integrator.cvode.relative_tolerance, 1e-12);
  return 1e-16 * std::sqrt(1.0 / map_dt);
}

std::string validate_difference_step(const Integrator& integrator, double map_dt, double h) {
  // The eigenvalues' error is about the map's noise over h: 1e5 times the noise keeps it near
  // 1e-5. Above 1e-3 the differences span more than the map's curvature allows (1e-2: 0.4).
  if (std::string problem = check_parameter(Parameter::difference_step, h); !problem.empty()) return problem;
  const double least = 1e5 * map_accuracy(integrator, map_dt);
  if (h >= least) return {};
  char text[240];
  std::snprintf(text, sizeof text,
                "difference step %g is below %.2g, 1e5 times the accuracy of the stride map by %s: its "
                "differences would be rounding noise",
                h, least, describe(integrator, map_dt).c_str());
  return text;
}

std::string validate_jacobian(const Integrator& integrator, double map_dt, const DerivativeOptions& d) {
  if (d.method != JacobianMethod::differences) return {};
  return validate_difference_step(integrator, map_dt, d.difference_step);
}

std::string describe(const Integrator& integrator, double dt) {
  // %g, with as many more digits as it takes to read back the same double: a journal's
  // identity holds this text, and 1e-06 and 1.000004e-06 must differ in it.
  const auto number = [](double v) {
    char text[32];
    for (int digits = 6;; ++digits) {
      std::snprintf(text, sizeof text, "%.*g", digits, v);
      if (digits == 17 || std::strtod(text, nullptr) == v) return std::string(text);
    }
  };
  if (integrator.name != "cvode") return integrator.name + " dt " + number(dt) + " s";
  const CvodeOptions& o = integrator.cvode;
  std::string text = "cvode rtol " + number(o.relative_tolerance) + " atol " + number(o.absolute_tolerance);
  if (o.max_step > 0.0) text += " max step " + number(o.max_step) + " s";
  return text;
}

Parameter parse_parameter_name(const std::string& name) {
  if (const std::optional<Parameter> p = parse_parameter(name)) return *p;
  std::string choices;
  for (Parameter p : kParameters) choices += (choices.empty() ? "" : ", ") + std::string(parameter_name(p));
  throw Error("unknown parameter '" + name.substr(0, 40) + "' (choose " + choices + ")");
}

JacobianMethod parse_jacobian(const std::string& name) {
  if (const std::optional<JacobianMethod> m = kJacobianNames.parse(name)) return *m;
  throw Error("unknown Jacobian method '" + name.substr(0, 40) + "' (choose variational or differences)");
}

void choose_jacobian(NewtonOptions& newton, const Integrator& integrator,
                     const std::optional<std::string>& method, std::optional<double> difference_step) {
  newton.jacobian = method ? parse_jacobian(*method) : JacobianMethod::variational;
  if (integrator.name == "cvode") {
    if (method && newton.jacobian == JacobianMethod::variational) {
      throw Error("--jacobian variational is for rk4; CVODE maps are differentiated by differences");
    }
    newton.jacobian = JacobianMethod::differences;
    if (!difference_step) newton.difference_step = 1e-5;
  }
  if (difference_step) {
    if (newton.jacobian != JacobianMethod::differences) {
      throw Error("--difference-step applies to --jacobian differences only");
    }
    newton.difference_step = *difference_step;
  }
}

std::string describe(const NewtonOptions& newton) {
  if (newton.jacobian == JacobianMethod::variational) return "variational";
  char text[64];
  std::snprintf(text, sizeof text, "differences, step %g", newton.difference_step);
  return text;
}

bool run_scan(const Integrator& integrator, const ScanSpec& spec, std::int64_t begin, std::int64_t end,
              ScanResults& results, const ScanOptions& options) {
  if (const std::string problem = validate(integrator); !problem.empty()) throw Error(problem);
#if SLIPWALK_WITH_CVODE
  if (integrator.name == "cvode") {
    return run_scan(spec, begin, end, results, options, CvodeWalkers{integrator.cvode});
  }
#endif
  return run_scan(spec, begin, end, results, options, Rk4Walkers{});
}

ScanFixedPoints fixed_points_from_candidates(const Integrator& integrator, const ScanSpec& spec,
                                             const SeedCandidates& found, double map_dt,
                                             const NewtonOptions& newton, const StopRequest& stop) {
  if (const std::string problem = validate(integrator); !problem.empty()) throw Error(problem);
#if SLIPWALK_WITH_CVODE
  if (integrator.name == "cvode") {
    return fixed_points_from_candidates(spec, found, map_dt, newton, CvodeWalkers{integrator.cvode}, stop);
  }
#endif
  return fixed_points_from_candidates(spec, found, map_dt, newton, Rk4Walkers{}, stop);
}

std::vector<FixedPoint> fixed_points_at(const Integrator& integrator, const WalkSettings& map, double energy,
                                        const PointSearch& search, const NewtonOptions& newton,
                                        const StopRequest& stop) {
  if (const std::string problem = validate(integrator); !problem.empty()) throw Error(problem);
#if SLIPWALK_WITH_CVODE
  if (integrator.name == "cvode")
    return fixed_points_at(map, energy, search, newton, CvodeWalkers{integrator.cvode}, stop);
#endif
  return fixed_points_at(map, energy, search, newton, Rk4Walkers{}, stop);
}

} // namespace slipwalk
