// The parameter registry: every row complete and consistent, the map's parameters read and set
// on a map point, and every range refusing what lies outside it with the row's message.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <set>
#include <string>

#include <slipwalk/grid.hpp>
#include <slipwalk/parameters.hpp>

using namespace slipwalk;

TEST_CASE("Every row of the registry is complete, and its names unique", "[parameters]") {
  std::set<std::string_view> names;
  std::set<std::string_view> flags;
  for (const ParameterInfo& r : kRegistry) {
    INFO(r.name);
    CHECK(!r.name.empty());
    CHECK(!r.flag.empty());
    CHECK(!r.label.empty());
    CHECK(!r.long_name.empty());
    CHECK(names.insert(r.name).second);
    CHECK(flags.insert(r.flag).second);
    CHECK(r.flag.find('_') == std::string_view::npos); // a flag is spelled with dashes
    // Its default is a valid value, but where 0 means none (CVODE's step cap) or all cores.
    if (r.parameter != Parameter::threads && r.parameter != Parameter::max_step) {
      CHECK(check_parameter(r.parameter, r.default_value).empty());
    }
    CHECK(!check_parameter(r.parameter, std::numeric_limits<double>::quiet_NaN()).empty());
    // A map parameter is continued in steps of its scale; no other parameter is.
    CHECK((r.continuation_scale > 0.0) == r.on_map_point());
  }
}

TEST_CASE("The map's parameters come first, in dP/dp's order, and the scan's axes keep the file's",
          "[parameters]") {
  CHECK(kParameterCount == 6);
  for (int i = 0; i < kParameterCount; ++i) CHECK(on_map_point(kParameters[std::size_t(i)]));
  for (std::size_t i = std::size_t(kParameterCount); i < kRegistry.size(); ++i) {
    CHECK(!kRegistry[i].on_map_point());
  }
  // The scan file's dimensions: the seed's three first, then vy0 and the model's parameters.
  const std::array<Parameter, 8> file_order{Parameter::energy,     Parameter::alpha,     Parameter::y0,
                                            Parameter::vy0,        Parameter::stiffness, Parameter::mass,
                                            Parameter::leg_length, Parameter::gravity};
  CHECK(kScanParameters == file_order);
  CHECK(scan_dimension(Parameter::y0) == "y0_index");
  CHECK(parse_parameter("leg_length") == Parameter::leg_length);
  CHECK(!parse_parameter("dt")); // a setting is no map parameter
}

TEST_CASE("Each map parameter is read and set on a map point, and only it", "[parameters]") {
  for (Parameter p : kParameters) {
    INFO(parameter_name(p));
    WalkSettings s;
    double energy = 820.0;
    const WalkSettings before = s;
    const double value = parameter_value(s, energy, p) * 1.25 + 0.01;
    set_parameter(s, energy, p, value);
    CHECK(parameter_value(s, energy, p) == value);
    for (Parameter q : kParameters) {
      if (q != p) CHECK(parameter_value(s, energy, q) == parameter_value(before, 820.0, q));
    }
  }
  ModelParameters m;
  model_field(m, Parameter::gravity) = 1.62;
  CHECK(m.gravity == 1.62);
}

TEST_CASE("A value outside its row's range is refused with the row's message", "[parameters]") {
  CHECK(check_parameter(Parameter::stiffness, 0.0) == "stiffness must be positive and finite");
  CHECK(check_parameter(Parameter::leg_length, -1.0) == "leg length must be positive and finite");
  CHECK(check_parameter(Parameter::gravity, -1.0) == "gravity must be non-negative and finite");
  CHECK(check_parameter(Parameter::gravity, 0.0).empty());
  CHECK(check_parameter(Parameter::alpha, 1.6) == "alpha must lie in (0, pi/2] rad");
  CHECK(check_parameter(Parameter::alpha, std::numbers::pi / 2).empty());
  CHECK(check_parameter(Parameter::dt, 1e-308) == "dt must lie in [1e-06, 0.01] s, got 1e-308");
  CHECK(check_parameter(Parameter::threads, 100000) ==
        "threads must be at least 1 and at most 1024, got 100000");
  CHECK(check_parameter(Parameter::threads, kMaxThreads).empty());
  CHECK(check_parameter(Parameter::lines, 1e9) ==
        "lines must be at least 1 and at most 1000, got 1000000000");
  CHECK(check_parameter(Parameter::difference_step, 1e-2) ==
        "difference step must lie in [0, 0.001] [m, m/s], got 0.01");
  CHECK(check_parameter(Parameter::rtol, 1e-16) == "rtol must lie in [1e-15, 0.01], got 1e-16");
  ModelParameters m;
  m.mass = std::numeric_limits<double>::infinity();
  CHECK(validate(m) == "mass must be positive and finite");
}
