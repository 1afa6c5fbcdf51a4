// The Python module `slipwalk`: the core's walker, stride map, fixed points and scan, with
// results as numpy arrays and xarray datasets. No logic of its own: each function validates its
// arguments with the core's validate functions (so a bad one raises ValueError with the
// executables' message), calls what the executable calls, and converts the result with the
// file layout the executable writes (dataset.hpp), so that both give the same fields.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include <slipwalk/fixed_points.hpp>
#include <slipwalk/parameters.hpp>
#include <slipwalk/scan.hpp>
#include <slipwalk/stride_map.hpp>
#include <slipwalk/trajectory.hpp>
#include <slipwalk/version.hpp>

#include <slipwalk/io/config.hpp>
#include <slipwalk/io/error.hpp>
#include <slipwalk/io/fixed_points_file.hpp>
#include <slipwalk/io/integrators.hpp>
#include <slipwalk/io/scan_file.hpp>
#include <slipwalk/io/walk_file.hpp>

#include "xarray.hpp"

namespace py = pybind11;
using namespace slipwalk;

namespace {

void check(const std::string& problem) {
  if (!problem.empty()) throw Error(problem);
}

/// Where a result came from: `function` of this module, and the Python process's command line.
Provenance provenance(const std::string& function) {
  const py::module_ sys = py::module_::import("sys");
  std::vector<std::string> words{py::str(sys.attr("executable"))};
  for (const py::handle word : py::getattr(sys, "argv", py::list())) words.push_back(py::str(word));
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  return make_provenance(function, static_cast<int>(argv.size()), argv.data());
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// The OpenMP threads of the calls made while it lives: `threads`, or all cores for none.
class Threads {
 public:
  explicit Threads(std::optional<int> threads) {
    if (threads && *threads < 1) throw Error("threads must be at least 1, got " + std::to_string(*threads));
#ifdef _OPENMP
    if (threads) omp_set_num_threads(*threads);
#endif
    count_ = threads ? *threads : detail::omp_max_threads();
  }
  ~Threads() {
#ifdef _OPENMP
    omp_set_num_threads(before_);
#endif
  }
  Threads(const Threads&) = delete;
  Threads& operator=(const Threads&) = delete;
  int count() const { return count_; }

 private:
  int before_ = detail::omp_max_threads();
  int count_;
};

/// Axis from (min, max, count).
Axis axis(const std::tuple<double, double, int>& a) {
  return {std::get<0>(a), std::get<1>(a), std::get<2>(a)};
}
std::tuple<double, double, int> as_tuple(const Axis& a) { return {a.min, a.max, a.count}; }

py::object walk(double energy, double alpha, double y0, double vy0, int steps, double dt,
                const std::string& rules, const ModelParameters& model, double max_stride_time,
                bool trajectory, int every) {
  const WalkSpec spec{model, parse_rules(rules), energy, alpha, {y0, vy0}, steps, dt, max_stride_time, every};
  check(validate(spec));
  WalkResult result;
  {
    py::gil_scoped_release unlocked;
    result = run_walk(spec, trajectory);
  }
  return python::to_xarray(walk_dataset(spec, result, provenance("slipwalk.walk")));
}

/// P(z) and, when asked for, its derivatives.
struct StrideResult {
  Stride stride;
  std::optional<Eigen::Matrix2d> jacobian;                           ///< dP/dz
  std::vector<std::pair<std::string, Eigen::Vector2d>> by_parameter; ///< dP/dp by name
};

ParameterSet parameter_set(const std::vector<std::string>& names) {
  ParameterSet set;
  for (const std::string& name : names) {
    const std::optional<Parameter> p = parse_parameter(name);
    if (!p) {
      std::string choices;
      for (Parameter q : kParameters)
        choices += (choices.empty() ? "" : ", ") + std::string(parameter_name(q));
      throw Error("unknown parameter '" + name + "' (choose " + choices + ")");
    }
    set.set(index_of(*p));
  }
  return set;
}

StrideResult stride_map(double energy, double alpha, double y, double vy, double dt, const std::string& rules,
                        const ModelParameters& model, double max_stride_time, bool jacobian,
                        const std::vector<std::string>& parameters, double difference_step) {
  // A stride is a walk to its next VLO, and the executables' walk checks its start so.
  const WalkSpec spec{model, parse_rules(rules), energy, alpha, {y, vy}, 1, dt, max_stride_time, 1};
  check(validate(spec));
  const WalkSettings settings = spec.settings();
  const ParameterSet by = parameter_set(parameters);
  const bool derivatives = jacobian || by.any();
  if (derivatives) {
    NewtonOptions newton;
    newton.difference_step = difference_step;
    check(validate_point_search(settings, energy, newton));
  }
  StrideResult r;
  py::gil_scoped_release unlocked;
  if (!derivatives) {
    r.stride = stride(settings, energy, spec.start);
    return r;
  }
  const StrideDerivatives d =
      stride_derivatives(settings, energy, spec.start, by, {JacobianMethod::differences, difference_step});
  r.stride = d.stride;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (jacobian) r.jacobian = d.ok ? d.dz : Eigen::Matrix2d::Constant(nan);
  for (Parameter p : kParameters) {
    if (by.test(index_of(p))) {
      r.by_parameter.emplace_back(
          parameter_name(p), d.ok ? Eigen::Vector2d(d.dp.col(index_of(p))) : Eigen::Vector2d::Constant(nan));
    }
  }
  return r;
}

/// A gait as a record: the fixed-points file's fields, by name.
py::dict record(const FixedPoint& g) {
  py::dict out;
  for (const Field<FixedPoint>& f : kFixedPointFields) {
    const auto value = [&](int i) -> py::object {
      const double v = f.value(g, i);
      if (f.flags) return py::bool_(v != 0.0);
      if (f.type != FieldType::float64) return py::int_(static_cast<long long>(v));
      return py::float_(v);
    };
    out[f.name] = f.extra ? py::object(py::make_tuple(value(0), value(1))) : value(0);
  }
  return out;
}

py::object fixed_points(double energy, double alpha, double dt, const std::string& rules,
                        const ModelParameters& model, double tolerance, double difference_step,
                        const std::vector<std::pair<double, double>>& guesses, std::optional<int> threads,
                        bool records) {
  WalkSettings map;
  map.model = model;
  map.touchdown_angle = alpha;
  map.rules = parse_rules(rules);
  map.dt = dt;
  NewtonOptions newton;
  newton.tolerance = tolerance;
  newton.difference_step = difference_step;
  check(validate_point_search(map, energy, newton));
  PointSearch search;
  for (const auto& [y, vy] : guesses) search.guesses.push_back({y, vy});
  const Threads team(threads);
  FixedPointsReport report{"point", model, map.rules, Integrator{}, dt, newton, "", {}, {}, 0.0};
  {
    py::gil_scoped_release unlocked;
    const auto start = std::chrono::steady_clock::now();
    report.gaits = fixed_points_at(report.integrator, map, energy, search, newton);
    report.wall_seconds = seconds_since(start);
  }
  if (!records) return python::to_xarray(fixed_points_dataset(report, provenance("slipwalk.fixed_points")));
  py::list out;
  for (const FixedPoint& g : report.gaits) out.append(record(g));
  return out;
}

/// A scan file read back as xarray reads it, after the executables' checks of it.
py::object open_scan(const std::string& path) {
  {
    py::gil_scoped_release unlocked;
    read_scan_file(path);
  }
  const py::object ds = py::module_::import("xarray").attr("open_dataset")(path);
  const py::object loaded = ds.attr("load")();
  ds.attr("close")();
  return loaded;
}

/// The scan's progress callback: every 50 ms, Python's signal handlers (with the GIL, briefly),
/// so that Ctrl-C cancels the scan; the KeyboardInterrupt stays set for the caller to raise.
class SignalCheck {
 public:
  bool operator()(std::int64_t) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(50)) return true;
    last_ = now;
    py::gil_scoped_acquire locked;
    return PyErr_CheckSignals() == 0;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

py::object scan(const std::tuple<double, double, int>& energy, const std::tuple<double, double, int>& alpha,
                const std::tuple<double, double, int>& y0_fraction, int strides, double dt,
                int survival_steps, double survival_dt, double max_stride_time, const std::string& rules,
                const ModelParameters& model, bool locate_events, std::optional<int> threads) {
  ScanSpec spec;
  spec.model = model;
  spec.grid = {axis(energy), axis(alpha), axis(y0_fraction)};
  spec.rules = parse_rules(rules);
  spec.strides = strides;
  spec.dt = dt;
  spec.survival_steps = survival_steps;
  spec.survival_dt = survival_dt;
  spec.max_stride_time = max_stride_time;
  spec.locate_events = locate_events;
  check(validate(spec));
  const Threads team(threads);
  ScanRun run{spec, Integrator{}, 0, spec.grid.size(), 0.0, team.count()};
  ScanResults results(spec);
  bool complete = false;
  {
    py::gil_scoped_release unlocked;
    SignalCheck signals;
    const auto start = std::chrono::steady_clock::now();
    complete = run_scan(run.integrator, spec, run.begin, run.end, results, {run.threads, std::ref(signals)});
    run.wall_seconds = seconds_since(start);
  }
  if (!complete) throw py::error_already_set(); // only SignalCheck cancels, with KeyboardInterrupt set
  return python::to_xarray(scan_dataset(run, results, provenance("slipwalk.scan")));
}

} // namespace

PYBIND11_MODULE(slipwalk, m) {
  m.doc() = R"(slipwalk: the bipedal spring-mass walker (Geyer, Seyfarth & Blickhan 2006) from Python.

The same core as the executables scan_grid, find_fixed_points and walk, at the same speed:
walk() follows one configuration, stride_map() is the stride map P(z) and its Jacobian,
fixed_points() finds the periodic gaits at one (energy, alpha) and their stability, and scan()
walks a whole grid. Results are xarray Datasets with the variables and attributes of the files
the executables write (walk.h5, fixed_points.h5, scan.h5). SI units; angles in radians from
the horizontal. Bad arguments raise slipwalk.Error, a ValueError, with the executables' message.)";
  m.attr("__version__") = SLIPWALK_VERSION_STRING;
  py::register_exception<Error>(m, "Error", PyExc_ValueError);
  m.attr("RULE_SETS") = py::make_tuple(rules_name(Rules::physical), rules_name(Rules::seed));

  const ModelParameters model;
  py::class_<ModelParameters>(m, "Model", "Fixed parameters of the model; defaults are the seed's.")
      .def(py::init([](double mass, double leg_length, double stiffness, double gravity) {
             const ModelParameters p{mass, leg_length, stiffness, gravity};
             check(validate(p));
             return p;
           }),
           py::arg("mass") = model.mass, py::arg("leg_length") = model.leg_length,
           py::arg("stiffness") = model.stiffness, py::arg("gravity") = model.gravity,
           "mass m [kg], leg rest length l0 [m], leg stiffness k [N/m], gravity g [m/s^2]")
      .def_readonly("mass", &ModelParameters::mass, "m [kg]")
      .def_readonly("leg_length", &ModelParameters::leg_length, "l0, rest length of each leg [m]")
      .def_readonly("stiffness", &ModelParameters::stiffness, "k, leg spring stiffness [N/m]")
      .def_readonly("gravity", &ModelParameters::gravity, "g [m/s^2]")
      .def("__repr__",
           [](const ModelParameters& p) {
             return "Model(mass=" + py::repr(py::float_(p.mass)).cast<std::string>() +
                    ", leg_length=" + py::repr(py::float_(p.leg_length)).cast<std::string>() +
                    ", stiffness=" + py::repr(py::float_(p.stiffness)).cast<std::string>() +
                    ", gravity=" + py::repr(py::float_(p.gravity)).cast<std::string>() + ")";
           })
      .def("__eq__", [](const ModelParameters& a, const ModelParameters& b) {
        return a.mass == b.mass && a.leg_length == b.leg_length && a.stiffness == b.stiffness &&
               a.gravity == b.gravity;
      });

  const WalkSpec walk_defaults;
  m.def("walk", &walk, py::arg("energy"), py::arg("alpha"), py::arg("y0") = walk_defaults.start.y,
        py::arg("vy0") = walk_defaults.start.vy, py::arg("steps") = walk_defaults.steps,
        py::arg("dt") = walk_defaults.dt, py::arg("rules") = std::string(rules_name(walk_defaults.rules)),
        py::arg("model") = model, py::arg("max_stride_time") = walk_defaults.max_stride_time,
        py::arg("trajectory") = false, py::arg("every") = walk_defaults.sample_every,
        R"(Walks one configuration from a VLO of leg 1 for `steps` touchdowns or until it fails, as
the executable `walk` does.

energy [J], alpha (touchdown angle) [rad]; the start: height y0 [m] and vertical velocity
vy0 [m/s] at the VLO; RK4 step dt [s]; rules "physical" or "seed"; a walk with no VLO for
max_stride_time [s] ends in timeout. With trajectory=True, the trajectory is sampled every
`every` RK4 steps and at every event.

Returns an xarray.Dataset with the variables and attributes of walk.h5 (README, "walk.h5"):
the events on `event` (event_kind 1 is a VLO: event_time, event_y, event_vy, ...), the
trajectory on `sample` (empty without trajectory=True), the outcome as attributes (status,
steps_taken, strides, ...). The VLOs are those a scan records for the configuration, to the bit.)");

  py::class_<StrideResult>(m, "Stride", "One stride of the map P, from a VLO to the next.")
      .def_property_readonly(
          "status", [](const StrideResult& r) { return std::string(status_name(r.stride.status)); },
          "ok where the next VLO was reached, else how the stride failed")
      .def_property_readonly(
          "z", [](const StrideResult& r) { return py::make_tuple(r.stride.next.y, r.stride.next.vy); },
          "P(z): (y [m], vy [m/s]) at the next VLO (meaningful where status is ok)")
      .def_property_readonly(
          "step_length", [](const StrideResult& r) { return r.stride.step_length; }, "[m]")
      .def_property_readonly(
          "step_time", [](const StrideResult& r) { return r.stride.step_time; }, "VLO to VLO [s]")
      .def_property_readonly(
          "jacobian", [](const StrideResult& r) { return r.jacobian; },
          "dP/dz, 2x2 over (y, vy), with jacobian=True (NaN where a stride it needs fails); else None")
      .def_property_readonly(
          "parameter_derivatives",
          [](const StrideResult& r) {
            py::dict out;
            for (const auto& [name, column] : r.by_parameter) out[py::str(name)] = column;
            return out;
          },
          "dP/dp for each of `parameters`, by name: (dy/dp, dvy/dp) per unit of p")
      .def("__repr__", [](const StrideResult& r) {
        return "Stride(status='" + std::string(status_name(r.stride.status)) +
               "', z=" + py::repr(py::make_tuple(r.stride.next.y, r.stride.next.vy)).cast<std::string>() +
               ")";
      });

  const NewtonOptions newton;
  m.def("stride_map", &stride_map, py::arg("energy"), py::arg("alpha"), py::arg("y"), py::arg("vy") = 0.0,
        py::arg("dt") = kDefaultMapDt, py::arg("rules") = std::string(rules_name(Rules::physical)),
        py::arg("model") = model, py::arg("max_stride_time") = walk_defaults.max_stride_time,
        py::arg("jacobian") = false, py::arg("parameters") = std::vector<std::string>{},
        py::arg("difference_step") = newton.difference_step,
        R"(The stride map P at z = (y, vy): one stride from a VLO of height y [m] and vertical
velocity vy [m/s] at energy [J] and touchdown angle alpha [rad] to the next VLO, by RK4 at
dt [s] (find_fixed_points' map step by default).

With jacobian=True, also dP/dz, the 2x2 Jacobian over (y, vy); with parameters (names among
energy, alpha, stiffness, mass, leg_length, gravity), dP/dp for each. Both by the core's
stride_derivatives, as find_fixed_points takes its eigenvalues (central differences with step
difference_step [m, m/s], Richardson-extrapolated from it and its half).

Returns a Stride: status, z (P(z) as (y, vy)), step_length [m], step_time [s], jacobian,
parameter_derivatives.)");

  m.def("fixed_points", &fixed_points, py::arg("energy"), py::arg("alpha"), py::arg("dt") = kDefaultMapDt,
        py::arg("rules") = std::string(rules_name(Rules::physical)), py::arg("model") = model,
        py::arg("tolerance") = newton.tolerance, py::arg("difference_step") = newton.difference_step,
        py::arg("guesses") = std::vector<std::pair<double, double>>{}, py::arg("threads") = py::none(),
        py::arg("records") = false,
        R"(All the fixed points of the stride map (periodic gaits) at one energy [J] and touchdown
angle alpha [rad], with their stability, as `find_fixed_points --energy E --alpha A` finds
them: symmetric gaits by bracketing along vy = 0, asymmetric ones by Newton from a grid of
starts, and from any guesses [(y [m], vy [m/s]), ...]. The map is RK4 at dt [s]; Newton stops
at max |P(z) - z| < tolerance; the Jacobian's central differences take difference_step.
threads: OpenMP threads (None: all cores).

Returns an xarray.Dataset with the variables and attributes of fixed_points.h5 in point mode
(y, vy, stable, max_modulus, eig_re, eig_im, ... on `fixed_point`), or with records=True a list
of dicts with the same fields.)");

  const ScanSpec scan_defaults;
  m.def("scan", &scan, py::arg("energy") = as_tuple(scan_defaults.grid.energy),
        py::arg("alpha") = as_tuple(scan_defaults.grid.alpha),
        py::arg("y0_fraction") = as_tuple(scan_defaults.grid.y0_fraction),
        py::arg("strides") = scan_defaults.strides, py::arg("dt") = scan_defaults.dt,
        py::arg("survival_steps") = scan_defaults.survival_steps,
        py::arg("survival_dt") = scan_defaults.survival_dt,
        py::arg("max_stride_time") = scan_defaults.max_stride_time,
        py::arg("rules") = std::string(rules_name(scan_defaults.rules)), py::arg("model") = model,
        py::arg("locate_events") = scan_defaults.locate_events, py::arg("threads") = py::none(),
        R"(A scan of the walker over (energy, alpha, y0) as scan_grid runs it; by default the seed's.

Each axis is (min, max, count): the left ends of `count` equal subdivisions of [min, max];
energy [J], alpha [rad], y0_fraction as fractions of [l0 sin(alpha), l0]. Each configuration
walks `strides` strides from its VLO at RK4 step dt [s]; those that complete them get the
survival test (touchdowns survived, up to survival_steps, at survival_dt [s]).
locate_events=False takes events at the end of the first step past their guard, as the seed
did. threads: OpenMP threads (None: all cores). Ctrl-C interrupts it (KeyboardInterrupt).

Returns an xarray.Dataset equal in content to scan.h5 opened with xarray.open_dataset.)");

  m.def("open_scan", &open_scan, py::arg("path"),
        R"(A scan file written by scan_grid (or this module), checked as find_fixed_points checks it
(its kind, schema, configuration and variables; a problem raises slipwalk.Error), read whole
into an xarray.Dataset.)");
}
