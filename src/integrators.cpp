#include <slipwalk/io/integrators.hpp>

#include <cmath>
#include <cstdio>

#include <slipwalk/io/error.hpp>

namespace slipwalk {

bool cvode_built() { return SLIPWALK_WITH_CVODE != 0; }

std::string validate(const Integrator& integrator) {
  if (integrator.name == "rk4") return {};
  if (integrator.name != "cvode") return "unknown integrator '" + integrator.name + "' (choose rk4 or cvode)";
  if (!cvode_built()) {
    return "this build has no CVODE (install SUNDIALS and configure with -DSLIPWALK_WITH_CVODE=ON)";
  }
  const auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  const CvodeOptions& o = integrator.cvode;
  if (!positive(o.relative_tolerance)) return "rtol must be positive and finite";
  if (!positive(o.absolute_tolerance)) return "atol must be positive and finite";
  if (!(o.max_step == 0.0 || positive(o.max_step)))
    return "max step must be positive and finite, or 0 for none";
  return {};
}

std::string describe(const Integrator& integrator, double dt) {
  char text[96];
  if (integrator.name == "cvode") {
    const CvodeOptions& o = integrator.cvode;
    const int n =
        std::snprintf(text, sizeof text, "cvode rtol %g atol %g", o.relative_tolerance, o.absolute_tolerance);
    if (o.max_step > 0.0) std::snprintf(text + n, sizeof text - n, " max step %g s", o.max_step);
  } else {
    std::snprintf(text, sizeof text, "%s dt %g s", integrator.name.c_str(), dt);
  }
  return text;
}

JacobianMethod parse_jacobian(const std::string& name) {
  for (JacobianMethod m : {JacobianMethod::variational, JacobianMethod::differences}) {
    if (name == jacobian_name(m)) return m;
  }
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

ScanFixedPoints fixed_points_from_scan(const Integrator& integrator, const ScanSpec& spec,
                                       const ScanResults& results, double map_dt,
                                       const NewtonOptions& newton) {
  if (const std::string problem = validate(integrator); !problem.empty()) throw Error(problem);
#if SLIPWALK_WITH_CVODE
  if (integrator.name == "cvode") {
    return fixed_points_from_scan(spec, results, map_dt, newton, {}, CvodeWalkers{integrator.cvode});
  }
#endif
  return fixed_points_from_scan(spec, results, map_dt, newton, {}, Rk4Walkers{});
}

std::vector<FixedPoint> fixed_points_at(const Integrator& integrator, const WalkSettings& map, double energy,
                                        const PointSearch& search, const NewtonOptions& newton) {
  if (const std::string problem = validate(integrator); !problem.empty()) throw Error(problem);
#if SLIPWALK_WITH_CVODE
  if (integrator.name == "cvode")
    return fixed_points_at(map, energy, search, newton, CvodeWalkers{integrator.cvode});
#endif
  return fixed_points_at(map, energy, search, newton, Rk4Walkers{});
}

} // namespace slipwalk
