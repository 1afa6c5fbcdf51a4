#include "functions.hpp"

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <slipwalk/fixed_points.hpp>
#include <slipwalk/limits.hpp>
#include <slipwalk/scan.hpp>
#include <slipwalk/trajectory.hpp>

#include <slipwalk/io/atlas_config.hpp>
#include <slipwalk/io/atlas_file.hpp>
#include <slipwalk/io/config.hpp>
#include <slipwalk/io/error.hpp>
#include <slipwalk/io/fixed_points_file.hpp>
#include <slipwalk/io/integrators.hpp>
#include <slipwalk/io/scan_file.hpp>
#include <slipwalk/io/walk_file.hpp>

#include "xarray.hpp"

namespace slipwalk::python {
namespace py = pybind11;

void check(const std::string& problem) {
  if (!problem.empty()) throw Error(problem);
}

CLocale::CLocale() : c_(newlocale(LC_ALL_MASK, "C", locale_t{})), before_(uselocale(c_)) {}

CLocale::~CLocale() {
  uselocale(before_);
  freelocale(c_);
}

namespace {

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

/// The threads of the calls made while it lives: `threads`, or all cores for none.
class Threads {
 public:
  explicit Threads(std::optional<int> threads) {
    if (threads) check(check_parameter(Parameter::threads, *threads));
    if (threads) detail::set_max_threads(*threads);
    count_ = threads ? *threads : detail::max_threads();
  }
  ~Threads() { detail::set_max_threads(before_); }
  Threads(const Threads&) = delete;
  Threads& operator=(const Threads&) = delete;
  int count() const { return count_; }

 private:
  int before_ = detail::max_threads();
  int count_;
};

/// Axis from (min, max, count).
Axis axis(const std::tuple<double, double, int>& a) {
  return {std::get<0>(a), std::get<1>(a), std::get<2>(a)};
}

ParameterSet parameter_set(const std::vector<std::string>& names) {
  ParameterSet set;
  for (const std::string& name : names) set.set(index_of(parse_parameter_name(name)));
  return set;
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

} // namespace

py::object walk(double energy, double alpha, double y0, double vy0, int steps, double dt,
                const std::string& rules, const ModelParameters& model, double max_stride_time,
                bool trajectory, int every) {
  const WalkSpec spec{model, parse_rules(rules), energy, alpha, {y0, vy0}, steps, dt, max_stride_time, every};
  check(validate(spec));
  if (trajectory) check(check_trajectory_memory(spec));
  WalkResult result;
  {
    py::gil_scoped_release unlocked;
    result = run_walk(spec, trajectory);
  }
  return to_xarray(walk_dataset(spec, result, provenance("slipwalk.walk")));
}

StrideResult stride_map(double energy, double alpha, double y, double vy, double dt, const std::string& rules,
                        const ModelParameters& model, double max_stride_time, bool jacobian,
                        const std::vector<std::string>& parameters,
                        const std::optional<std::string>& jacobian_method,
                        std::optional<double> difference_step) {
  // A stride is a walk to its next VLO, and the executables' walk checks its start so.
  const WalkSpec spec{model, parse_rules(rules), energy, alpha, {y, vy}, 1, dt, max_stride_time, 1};
  check(validate(spec));
  const WalkSettings settings = spec.settings();
  const ParameterSet by = parameter_set(parameters);
  const bool derivatives = jacobian || by.any();
  NewtonOptions newton;
  if (derivatives) {
    choose_jacobian(newton, Integrator{}, jacobian_method, difference_step);
    check(validate_point_search(settings, energy, newton));
    check(validate_jacobian(Integrator{}, dt, {newton.jacobian, newton.difference_step}));
  }
  StrideResult r;
  py::gil_scoped_release unlocked;
  if (!derivatives) {
    r.stride = stride(settings, energy, spec.start);
    return r;
  }
  const StrideDerivatives d =
      stride_derivatives(settings, energy, spec.start, by, {newton.jacobian, newton.difference_step});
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

py::object fixed_points(double energy, double alpha, double dt, const std::string& rules,
                        const ModelParameters& model, double tolerance,
                        const std::optional<std::string>& jacobian_method,
                        std::optional<double> difference_step,
                        const std::vector<std::pair<double, double>>& guesses, std::optional<int> threads,
                        bool records) {
  WalkSettings map;
  map.model = model;
  map.touchdown_angle = alpha;
  map.rules = parse_rules(rules);
  map.dt = dt;
  NewtonOptions newton;
  newton.tolerance = tolerance;
  choose_jacobian(newton, Integrator{}, jacobian_method, difference_step);
  check(validate_point_search(map, energy, newton));
  check(validate_jacobian(Integrator{}, dt, {newton.jacobian, newton.difference_step}));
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
  if (!records) return to_xarray(fixed_points_dataset(report, provenance("slipwalk.fixed_points")));
  py::list out;
  for (const FixedPoint& g : report.gaits) out.append(record(g));
  return out;
}

/// A scan file, checked as the executables check it (a chunk of configurations at a time),
/// opened lazily by xarray: its variables are read when used.
py::object open_scan(const std::string& path) {
  {
    py::gil_scoped_release unlocked;
    const ScanFileReader file(path);
    for_each_chunk(file, [](const ScanResults&) {});
  }
  return py::module_::import("xarray").attr("open_dataset")(path, py::arg("engine") = "netcdf4");
}

py::object scan(const std::array<std::optional<ScanAxis>, kScanAxes>& axes, int strides, double dt,
                int survival_steps, double survival_dt, double max_stride_time, const std::string& rules,
                const ModelParameters& model, bool locate_events, std::optional<int> threads) {
  ScanSpec spec;
  spec.model = model;
  // As scan_grid's --<flag>-min, -max and -count make an axis and --<flag> fixes a value.
  for (std::size_t i = 0; i < axes.size(); ++i) {
    if (!axes[i]) continue;
    const Parameter p = kScanParameters[i];
    const bool seed_axis = extra_index(p) < 0;
    if (const auto* a = std::get_if<std::tuple<double, double, int>>(&*axes[i])) {
      if (seed_axis) {
        *spec.grid.axis(p) = axis(*a);
      } else {
        spec.grid.extra_axis(p) = axis(*a);
      }
      continue;
    }
    const double v = std::get<double>(*axes[i]);
    if (seed_axis) {
      *spec.grid.axis(p) = {v, v, 1};
    } else if (p == Parameter::vy0) {
      spec.grid.vy0 = v;
    } else {
      model_field(spec.model, p) = v;
    }
  }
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
  return to_xarray(scan_dataset(run, results, provenance("slipwalk.scan")));
}

py::dict gait_atlas(const std::string& config, std::optional<double> energy, std::optional<double> alpha,
                    const std::optional<ModelParameters>& model, const std::optional<std::string>& vary,
                    const std::optional<std::pair<std::string, std::string>>& region,
                    const std::map<std::string, std::pair<double, double>>& ranges,
                    const std::optional<std::pair<double, double>>& start, std::optional<int> threads) {
  AtlasSpec spec = config.empty() ? default_atlas_spec() : parse_atlas_config(config, "config");
  if (energy) spec.energy = *energy;
  if (alpha) spec.settings.touchdown_angle = *alpha;
  if (model) spec.settings.model = *model;
  if (vary) spec.vary = parse_parameter_name(*vary);
  if (region) {
    spec.region = {parse_parameter_name(region->first), parse_parameter_name(region->second)};
    spec.mode = "region";
  }
  for (const auto& [name, range] : ranges)
    spec.ranges[index_of(parse_parameter_name(name))] = {range.first, range.second};
  if (spec.mode == "region" && start) throw Error("start is for families, not a region");
  check(validate(spec));
  const Threads team(threads);
  AtlasReport report;
  {
    py::gil_scoped_release unlocked;
    report = make_atlas_report(
        spec, start ? std::optional<VloState>(VloState{start->first, start->second}) : std::nullopt);
  }
  return to_xarray_groups(atlas_dataset(report, provenance("slipwalk.gait_atlas")));
}

py::dict open_atlas(const std::string& path) {
  {
    py::gil_scoped_release unlocked;
    check_atlas_file(path);
  }
  const py::module_ xr = py::module_::import("xarray");
  const py::object root = xr.attr("open_dataset")(path);
  const py::dict attributes = root.attr("attrs");
  py::dict groups;
  for (const char* name : kAtlasGroups) {
    const py::object ds = xr.attr("open_dataset")(path, py::arg("group") = name);
    py::object loaded = ds.attr("load")();
    ds.attr("close")();
    loaded.attr("attrs").attr("update")(attributes);
    groups[name] = loaded;
  }
  root.attr("close")();
  return groups;
}

} // namespace slipwalk::python
