// The Python module `slipwalk`: the core's walker, stride map, fixed points and scan, with
// results as numpy arrays and xarray datasets. This file gives the functions of functions.hpp
// their Python signatures (the defaults are the C++ structs' own) and documentation.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>

#include <pybind11/stl.h>
#include <algorithm>

#include <map>
#include <string>
#include <tuple>
#include <vector>

#include <slipwalk/scan.hpp>
#include <slipwalk/stride_map.hpp>
#include <slipwalk/trajectory.hpp>
#include <slipwalk/version.hpp>

#include <slipwalk/io/error.hpp>
#include <slipwalk/io/fixed_points_file.hpp>

#include "functions.hpp"

namespace py = pybind11;
using namespace slipwalk;
using namespace slipwalk::python;

namespace {

std::tuple<double, double, int> as_tuple(const Axis& a) { return {a.min, a.max, a.count}; }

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
  py::tuple rule_sets(kRuleSets.size());
  for (std::size_t i = 0; i < kRuleSets.size(); ++i) rule_sets[i] = std::string(rules_name(kRuleSets[i]));
  m.attr("RULE_SETS") = rule_sets;
  // The parameter registry, by name: what the command lines, files and this module call each.
  py::dict parameters;
  for (const ParameterInfo& r : kRegistry) {
    const char* kinds[] = {"model", "start state", "setting"};
    py::dict row;
    row["flag"] = "--" + std::string(r.flag);
    row["units"] = std::string(r.units);
    row["long_name"] = std::string(r.long_name);
    row["default"] = r.default_value;
    row["integer"] = r.integer;
    row["kind"] = kinds[static_cast<int>(r.kind)];
    row["map_parameter"] = r.on_map_point();
    row["scan_axis"] = r.scan_axis >= 0;
    parameters[py::str(std::string(r.name))] = row;
  }
  m.attr("PARAMETERS") = parameters;

  // Model: a keyword argument, a read-only attribute and a place in repr and == for each of the
  // registry's model rows.
  const ModelParameters model;
  std::string keywords;
  for (Parameter p : kModelParameters) {
    keywords += (keywords.empty() ? "" : ", ") + std::string(parameter_name(p)) + " [" +
                std::string(parameter_units(p)) + "]";
  }
  py::class_<ModelParameters> model_class(m, "Model",
                                          "Fixed parameters of the model; defaults are the seed's.");
  model_class.def(py::init([](const py::kwargs& given) {
                    const CLocale c;
                    ModelParameters p;
                    for (const auto& [key, value] : given) {
                      const std::string name = py::str(key);
                      const std::optional<Parameter> row = parse_parameter(name);
                      if (!row || info(*row).kind != ParameterKind::model)
                        throw py::type_error("Model() got an unexpected keyword argument '" + name + "'");
                      model_field(p, *row) = value.cast<double>();
                    }
                    check(validate(p));
                    return p;
                  }),
                  ("Keyword arguments, each defaulting to the seed's value: " + keywords).c_str());
  for (Parameter p : kModelParameters) {
    model_class.def_property_readonly(
        info(p).name.data(), [p](const ModelParameters& x) { return x.*info(p).model_field; },
        (std::string(info(p).long_name) + " [" + std::string(parameter_units(p)) + "]").c_str());
  }
  model_class
      .def("__repr__",
           [](const ModelParameters& x) {
             std::string text = "Model(";
             for (Parameter p : kModelParameters) {
               text += (text.size() > 6 ? ", " : "") + std::string(parameter_name(p)) + "=" +
                       py::repr(py::float_(x.*info(p).model_field)).cast<std::string>();
             }
             return text + ")";
           })
      .def("__eq__", [](const ModelParameters& a, const ModelParameters& b) {
        return std::all_of(kModelParameters.begin(), kModelParameters.end(),
                           [&](Parameter p) { return a.*info(p).model_field == b.*info(p).model_field; });
      });

  const WalkSpec walk_defaults;
  m.def("walk", &InCLocale<&walk>::call, py::arg("energy"), py::arg("alpha"),
        py::arg("y0") = walk_defaults.start.y, py::arg("vy0") = walk_defaults.start.vy,
        py::arg("steps") = walk_defaults.steps, py::arg("dt") = walk_defaults.dt,
        py::arg("rules") = std::string(rules_name(walk_defaults.rules)), py::arg("model") = model,
        py::arg("max_stride_time") = walk_defaults.max_stride_time, py::arg("trajectory") = false,
        py::arg("every") = walk_defaults.sample_every,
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
  m.def("stride_map", &InCLocale<&stride_map>::call, py::arg("energy"), py::arg("alpha"), py::arg("y"),
        py::arg("vy") = 0.0, py::arg("dt") = kDefaultMapDt,
        py::arg("rules") = std::string(rules_name(Rules::physical)), py::arg("model") = model,
        py::arg("max_stride_time") = walk_defaults.max_stride_time, py::arg("jacobian") = false,
        py::arg("parameters") = std::vector<std::string>{}, py::arg("jacobian_method") = py::none(),
        py::arg("difference_step") = py::none(),
        R"(The stride map P at z = (y, vy): one stride from a VLO of height y [m] and vertical
velocity vy [m/s] at energy [J] and touchdown angle alpha [rad] to the next VLO, by RK4 at
dt [s] (find_fixed_points' map step by default).

With jacobian=True, also dP/dz, the 2x2 Jacobian over (y, vy); with parameters (names among
energy, alpha, stiffness, mass, leg_length, gravity), dP/dp for each. Both by the core's
stride_derivatives, as find_fixed_points takes its eigenvalues: jacobian_method "variational"
(the default: the variational equations along the stride's own steps, exact for its RK4) or
"differences" (central differences with step difference_step [m, m/s], default 1e-6,
Richardson-extrapolated from it and its half: the cross-check).

Returns a Stride: status, z (P(z) as (y, vy)), step_length [m], step_time [s], jacobian,
parameter_derivatives.)");

  m.def("fixed_points", &InCLocale<&fixed_points>::call, py::arg("energy"), py::arg("alpha"),
        py::arg("dt") = kDefaultMapDt, py::arg("rules") = std::string(rules_name(Rules::physical)),
        py::arg("model") = model, py::arg("tolerance") = newton.tolerance,
        py::arg("jacobian_method") = py::none(), py::arg("difference_step") = py::none(),
        py::arg("guesses") = std::vector<std::pair<double, double>>{}, py::arg("threads") = py::none(),
        py::arg("records") = false,
        R"(All the fixed points of the stride map (periodic gaits) at one energy [J] and touchdown
angle alpha [rad], with their stability, as `find_fixed_points --energy E --alpha A` finds
them: symmetric gaits by bracketing along vy = 0, asymmetric ones by Newton from a grid of
starts, and from any guesses [(y [m], vy [m/s]), ...]. The map is RK4 at dt [s]; Newton stops
at max |P(z) - z| < tolerance; the Jacobian by jacobian_method and difference_step, as for
stride_map.
threads: OpenMP threads (None: all cores).

Returns an xarray.Dataset with the variables and attributes of fixed_points.h5 in point mode
(y, vy, stable, max_modulus, eig_re, eig_im, ... on `fixed_point`), or with records=True a list
of dicts with the same fields.)");

  const ScanSpec scan_defaults;
  // The axes after the seed's three keep the positions of the arguments before them.
  const auto name = [](Parameter p) { return info(p).name.data(); }; // the rows' names are literals
  m.def(
      "scan",
      [](const ScanAxis& energy, const ScanAxis& alpha, const ScanAxis& y0_fraction, int strides, double dt,
         int survival_steps, double survival_dt, double max_stride_time, const std::string& rules,
         const ModelParameters& model, bool locate_events, std::optional<int> threads,
         const std::optional<ScanAxis>& vy0, const std::optional<ScanAxis>& stiffness,
         const std::optional<ScanAxis>& mass, const std::optional<ScanAxis>& leg_length,
         const std::optional<ScanAxis>& gravity) {
        const CLocale c;
        return scan({energy, alpha, y0_fraction, vy0, stiffness, mass, leg_length, gravity}, strides, dt,
                    survival_steps, survival_dt, max_stride_time, rules, model, locate_events, threads);
      },
      py::arg("energy") = as_tuple(scan_defaults.grid.energy),
      py::arg("alpha") = as_tuple(scan_defaults.grid.alpha),
      py::arg("y0_fraction") = as_tuple(scan_defaults.grid.y0_fraction),
      py::arg("strides") = scan_defaults.strides, py::arg("dt") = scan_defaults.dt,
      py::arg("survival_steps") = scan_defaults.survival_steps,
      py::arg("survival_dt") = scan_defaults.survival_dt,
      py::arg("max_stride_time") = scan_defaults.max_stride_time,
      py::arg("rules") = std::string(rules_name(scan_defaults.rules)), py::arg("model") = model,
      py::arg("locate_events") = scan_defaults.locate_events, py::arg("threads") = py::none(),
      py::arg(name(Parameter::vy0)) = py::none(), py::arg(name(Parameter::stiffness)) = py::none(),
      py::arg(name(Parameter::mass)) = py::none(), py::arg(name(Parameter::leg_length)) = py::none(),
      py::arg(name(Parameter::gravity)) = py::none(),
      R"(A scan of the walker over (energy, alpha, y0) as scan_grid runs it; by default the seed's;
and over any of vy0, stiffness, mass, leg_length and gravity besides, as scan_grid takes them.

Each axis is (min, max, count): the left ends of `count` equal subdivisions of [min, max];
energy [J], alpha [rad], y0_fraction as fractions of [l0 sin(alpha), l0], vy0 [m/s] and the
model's parameters in their units (stiffness [N/m], mass [kg], leg_length [m], gravity [m/s^2]).
A number instead fixes the parameter (scan_grid's --energy, --vy0, --stiffness, ...): a model
parameter so given overrides model's. Each configuration
walks `strides` strides from its VLO at RK4 step dt [s]; those that complete them get the
survival test (touchdowns survived, up to survival_steps, at survival_dt [s]).
locate_events=False takes events at the end of the first step past their guard, as the seed
did. threads: OpenMP threads (None: all cores). Ctrl-C interrupts it (KeyboardInterrupt).

Returns an xarray.Dataset equal in content to scan.h5 opened with xarray.open_dataset.)");

  m.def("open_scan", &InCLocale<&open_scan>::call, py::arg("path"),
        R"(A scan file written by scan_grid (or this module), checked as find_fixed_points checks it
(its kind, schema, its configuration against its attributes and coordinates, every value
within the scan's bounds; a problem raises slipwalk.Error), a chunk of configurations at a
time, then opened lazily as an xarray.Dataset (netCDF4 engine): variables are read when used,
so close it, or open it in a `with` block, when done.)");

  m.def("gait_atlas", &InCLocale<&gait_atlas>::call, py::arg("config") = std::string(),
        py::arg("energy") = py::none(), py::arg("alpha") = py::none(), py::arg("model") = py::none(),
        py::arg("vary") = py::none(), py::arg("region") = py::none(),
        py::arg("ranges") = std::map<std::string, std::pair<double, double>>{}, py::arg("start") = py::none(),
        py::arg("threads") = py::none(),
        R"(Families of periodic gaits by continuation and (with region) the curves bounding stable
walking, as gait_atlas computes them. config: an experiment file's TOML text (empty: gait_atlas's
defaults); energy [J], alpha [rad], model, vary (the families' parameter), region (two parameter
names: the curves in their plane), ranges ({name: (min, max)}) and start ((y [m], vy [m/s]): Newton
from it instead of every fixed point at the map point) over it, as gait_atlas's options are.
threads: OpenMP threads (None: all cores).

Returns a dict of xarray.Datasets, "branches", "bifurcations" and "curves", equal in content to
those of atlas.h5 (open_atlas), the root's attributes on each.)");

  m.def("open_atlas", &InCLocale<&open_atlas>::call, py::arg("path"),
        R"(An atlas file written by gait_atlas (or this module), checked (its kind, schema, groups,
every variable of their tables with its type and shape, enumerations within their flags and
indices within the file's families and curves; a problem raises slipwalk.Error) and read whole: a dict of xarray.Datasets, "branches",
"bifurcations" and "curves", the root's attributes on each.)");
}
