#pragma once
/// \file
/// The parameter registry: one row for every number a run is given, whether it is the model's
/// (stiffness, mass, leg length, gravity), the start state's (energy, y0, vy0) or a setting of
/// the integration and the searches (dt, strides, threads, the difference step, tolerances,
/// region and trajectory sizes). A row holds all that is said of its parameter anywhere: its
/// name (the TOML key, the file's attribute or dimension), its command-line flag, its units in
/// the files' (UDUNITS) spelling, its long name, its default, its valid range with the message
/// for a value outside it, its continuation scale, its kind and, for a parameter of the stride
/// map, how to read and set it on a map point (settings, energy).
///
/// The command lines, the experiment files, the files' attributes and dimensions, Python's
/// arguments, the columns of dP/dp and the continuation's unknowns all read these rows; a new
/// parameter is one row plus its physics.
///
/// The map's parameters come first, in the order of dP/dp's columns (kParameters); the scan's
/// axes are the rows with a `scan_axis`, in that order (energy, alpha and y0 first: the seed's
/// dimensions).
#include <array>
#include <bitset>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>

#include <slipwalk/limits.hpp>
#include <slipwalk/phase_machine.hpp>

namespace slipwalk {

/// Every parameter of the registry. The first kParameterCount are the stride map's.
enum class Parameter : std::int8_t {
  energy,
  alpha,
  stiffness,
  mass,
  leg_length,
  gravity,
  y0,
  vy0,
  dt,
  map_dt,
  survival_dt,
  max_stride_time,
  strides,
  survival_steps,
  steps,
  sample_every,
  threads,
  difference_step,
  tolerance,
  rtol,
  atol,
  max_step,
  lines,
  seed_points,
};

/// What a parameter belongs to.
enum class ParameterKind : std::int8_t {
  model,       ///< a constant of the model (ModelParameters)
  start_state, ///< fixes the start: its energy, height or vertical velocity
  setting,     ///< how a run or a search is made (the touchdown angle: how the leg is placed)
};

/// The values a parameter may take: `low` to `high`, each end open or closed, a NaN never.
struct ValidRange {
  double low = -std::numeric_limits<double>::infinity();
  double high = std::numeric_limits<double>::infinity();
  bool low_open = true;
  bool high_open = true;
  /// The message's predicate, "be positive and finite"; empty: "lie in [low, high] <units>" (for a
  /// real) or "be at least low and at most high" (for an integer), with the value given.
  std::string_view requirement = "";

  constexpr bool contains(double v) const {
    return (low_open ? v > low : v >= low) && (high_open ? v < high : v <= high);
  }
};

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();
inline constexpr ValidRange kFinite{-kInfinity, kInfinity, true, true, "be finite"};
inline constexpr ValidRange kPositive{0.0, kInfinity, true, true, "be positive and finite"};
inline constexpr ValidRange kNonNegative{0.0, kInfinity, false, true, "be non-negative and finite"};

/// Touchdowns one walk may take at most: a bound on its memory (a trajectory keeps about a
/// thousand samples a step at the default dt).
inline constexpr int kMaxWalkSteps = 10000;

/// The most lines and seed points of an atlas region: kMaxRegionLines lines of kMaxRegionLines
/// seeds are 10^6 point searches, days of continuation, whose tables still fit in memory.
inline constexpr int kMaxRegionLines = 1000;

/// One parameter: everything the command lines, files, experiment files and Python say of it.
struct ParameterInfo {
  Parameter parameter;
  std::string_view name;      ///< identifier: TOML key, file attribute, variable and JSON name
  std::string_view flag;      ///< command line: --flag VALUE (an axis: --flag-min, -max, -count)
  std::string_view label;     ///< what a message calls it
  std::string_view units;     ///< UDUNITS spelling; empty for a count
  std::string_view long_name; ///< the files' long_name, the help's text
  double default_value;       ///< the library's default (an app may start from its own)
  ValidRange range;
  bool integer;              ///< a count: the command line and TOML take an integer
  double continuation_scale; ///< a step of 1 in continuation's unknowns [units]; 0: not continued
  ParameterKind kind;
  int scan_axis; ///< position among the scan's axes, or -1 where it is none
  /// A model parameter's field, or nullptr.
  double ModelParameters::*model_field;
  /// Another map parameter's value at the map point (settings, energy), or nullptr.
  double (*value)(const WalkSettings& settings, double energy);
  /// Sets that one at the map point, or nullptr.
  void (*set)(WalkSettings& settings, double& energy, double value);

  /// Whether it is a parameter of the stride map: it has a place on a map point.
  constexpr bool on_map_point() const { return model_field != nullptr || value != nullptr; }
};

namespace detail {
inline constexpr WalkSettings kDefaultSettings{};
inline constexpr double kNoScale = 0.0;
inline constexpr int kNoAxis = -1;
inline constexpr ValidRange kTimeStep{kMinTimeStep, kMaxTimeStep, false, false};
} // namespace detail

// Continuation scales: a step of 1 changes each parameter by about as much of a family of the
// seed's ranges (y* by millimetres per 0.01 rad of alpha, per 1 J of energy, per 500 N/m of
// stiffness).
inline constexpr std::array<ParameterInfo, 24> kRegistry{{
    {Parameter::energy, "energy", "energy", "energy", "J", "total mechanical energy", 839.0, kFinite, false,
     10.0, ParameterKind::start_state, 0, nullptr, [](const WalkSettings&, double e) { return e; },
     [](WalkSettings&, double& e, double v) { e = v; }},
    {Parameter::alpha, "alpha", "alpha", "alpha", "rad", "leg angle at touchdown from the horizontal", 1.068,
     ValidRange{0.0, std::numbers::pi / 2, true, false, "lie in (0, pi/2] rad"}, false, 0.1,
     ParameterKind::setting, 1, nullptr, [](const WalkSettings& s, double) { return s.touchdown_angle; },
     [](WalkSettings& s, double&, double v) { s.touchdown_angle = v; }},
    {Parameter::stiffness, "stiffness", "stiffness", "stiffness", "N m-1", "leg stiffness",
     ModelParameters{}.stiffness, kPositive, false, 5e3, ParameterKind::model, 4, &ModelParameters::stiffness,
     nullptr, nullptr},
    {Parameter::mass, "mass", "mass", "mass", "kg", "point mass", ModelParameters{}.mass, kPositive, false,
     10.0, ParameterKind::model, 5, &ModelParameters::mass, nullptr, nullptr},
    {Parameter::leg_length, "leg_length", "leg-length", "leg length", "m", "leg rest length",
     ModelParameters{}.leg_length, kPositive, false, 0.1, ParameterKind::model, 6,
     &ModelParameters::leg_length, nullptr, nullptr},
    {Parameter::gravity, "gravity", "gravity", "gravity", "m s-2", "gravitational acceleration",
     ModelParameters{}.gravity, kNonNegative, false, 1.0, ParameterKind::model, 7, &ModelParameters::gravity,
     nullptr, nullptr},
    {Parameter::y0, "y0", "y0", "start height y", "m", "height at the start VLO", 0.995,
     ValidRange{0.0, kInfinity, true, true, "be positive"}, false, detail::kNoScale,
     ParameterKind::start_state, 2, nullptr, nullptr, nullptr},
    {Parameter::vy0, "vy0", "vy0", "vy0", "m s-1", "vertical velocity at the start VLO", 0.0, kFinite, false,
     detail::kNoScale, ParameterKind::start_state, 3, nullptr, nullptr, nullptr},
    {Parameter::dt, "dt", "dt", "dt", "s", "RK4 step of the runs", detail::kDefaultSettings.dt,
     detail::kTimeStep, false, detail::kNoScale, ParameterKind::setting, detail::kNoAxis, nullptr, nullptr,
     nullptr},
    {Parameter::map_dt, "map_dt", "map-dt", "map dt", "s", "RK4 step of the stride map", 1e-4,
     detail::kTimeStep, false, detail::kNoScale, ParameterKind::setting, detail::kNoAxis, nullptr, nullptr,
     nullptr},
    {Parameter::survival_dt, "survival_dt", "survival-dt", "survival dt", "s",
     "RK4 step of the survival test", 7.5e-4, detail::kTimeStep, false, detail::kNoScale,
     ParameterKind::setting, detail::kNoAxis, nullptr, nullptr, nullptr},
    {Parameter::max_stride_time, "max_stride_time", "max-stride-time", "max stride time", "s",
     "a run with no VLO for this long ends in timeout", detail::kDefaultSettings.max_stride_time,
     ValidRange{kMinStrideTime, kMaxStrideTime, false, false}, false, detail::kNoScale,
     ParameterKind::setting, detail::kNoAxis, nullptr, nullptr, nullptr},
    {Parameter::strides, "strides", "strides", "strides", "", "VLOs each configuration must reach", 2.0,
     ValidRange{1.0, 100.0, false, false}, true, detail::kNoScale, ParameterKind::setting, detail::kNoAxis,
     nullptr, nullptr, nullptr},
    {Parameter::survival_steps, "survival_steps", "survival-steps", "survival steps", "",
     "touchdowns the survival test counts up to (0 skips it)", 10.0, ValidRange{0.0, 100.0, false, false},
     true, detail::kNoScale, ParameterKind::setting, detail::kNoAxis, nullptr, nullptr, nullptr},
    {Parameter::steps, "steps", "steps", "steps", "", "touchdowns to walk", 10.0,
     ValidRange{1.0, kMaxWalkSteps, false, false}, true, detail::kNoScale, ParameterKind::setting,
     detail::kNoAxis, nullptr, nullptr, nullptr},
    {Parameter::sample_every, "every", "every", "every", "", "a trajectory sample every this many RK4 steps",
     1.0, ValidRange{1.0, 1 << 30, false, false}, true, detail::kNoScale, ParameterKind::setting,
     detail::kNoAxis, nullptr, nullptr, nullptr},
    {Parameter::threads, "threads", "threads", "threads", "", "OpenMP threads (0: all cores)", 0.0,
     ValidRange{1.0, kMaxThreads, false, false}, true, detail::kNoScale, ParameterKind::setting,
     detail::kNoAxis, nullptr, nullptr, nullptr},
    {Parameter::difference_step, "difference_step", "difference-step", "difference step", "[m, m/s]",
     "step of the central differences of the Jacobian", 1e-6, ValidRange{0.0, 1e-3, true, false}, false,
     detail::kNoScale, ParameterKind::setting, detail::kNoAxis, nullptr, nullptr, nullptr},
    {Parameter::tolerance, "tolerance", "tolerance", "tolerance", "[m, m/s]",
     "Newton's tolerance on max |P(z) - z|", 1e-10, ValidRange{0.0, 1e-2, true, false}, false,
     detail::kNoScale, ParameterKind::setting, detail::kNoAxis, nullptr, nullptr, nullptr},
    // CVODE's: below 1e-15 it cannot keep its error (it fails every run at once); above 1e-2 it
    // is no cross-check. A step cap below the smallest step would make every run endless.
    {Parameter::rtol, "rtol", "rtol", "rtol", "", "CVODE's relative tolerance", 1e-10,
     ValidRange{1e-15, 1e-2, false, false}, false, detail::kNoScale, ParameterKind::setting, detail::kNoAxis,
     nullptr, nullptr, nullptr},
    {Parameter::atol, "atol", "atol", "atol", "[m, m/s]", "CVODE's absolute tolerance", 1e-12,
     ValidRange{1e-300, 1.0, false, false}, false, detail::kNoScale, ParameterKind::setting, detail::kNoAxis,
     nullptr, nullptr, nullptr},
    {Parameter::max_step, "max_step", "max-step", "max step", "s", "CVODE's largest step, 0 for none", 0.0,
     ValidRange{kMinTimeStep, 1.0, false, false}, false, detail::kNoScale, ParameterKind::setting,
     detail::kNoAxis, nullptr, nullptr, nullptr},
    {Parameter::lines, "lines", "lines", "lines", "", "an atlas region's lines of seed families", 5.0,
     ValidRange{1.0, kMaxRegionLines, false, false}, true, detail::kNoScale, ParameterKind::setting,
     detail::kNoAxis, nullptr, nullptr, nullptr},
    {Parameter::seed_points, "seed_points", "seed-points", "seed_points", "",
     "an atlas region's seed points on each line", 8.0, ValidRange{1.0, kMaxRegionLines, false, false}, true,
     detail::kNoScale, ParameterKind::setting, detail::kNoAxis, nullptr, nullptr, nullptr},
}};

/// The row of `p`.
constexpr const ParameterInfo& info(Parameter p) { return kRegistry[static_cast<std::size_t>(p)]; }

/// Every row stands at its parameter's place, so info() is an index.
constexpr bool registry_in_order() {
  for (std::size_t i = 0; i < kRegistry.size(); ++i) {
    if (static_cast<std::size_t>(kRegistry[i].parameter) != i) return false;
  }
  return true;
}
static_assert(registry_in_order(), "kRegistry's rows must follow Parameter's order");

/// The map's parameters: those with a place on a map point, all before any other.
constexpr int map_parameter_count() {
  int n = 0;
  while (n < int(kRegistry.size()) && kRegistry[std::size_t(n)].on_map_point()) ++n;
  for (std::size_t i = std::size_t(n); i < kRegistry.size(); ++i) {
    if (kRegistry[i].on_map_point()) return -1;
  }
  return n;
}
inline constexpr int kParameterCount = map_parameter_count();
static_assert(kParameterCount > 0, "the map's parameters must come first in kRegistry");

/// The map's parameters, in value order: the columns of dP/dp.
inline constexpr std::array<Parameter, kParameterCount> kParameters = [] {
  std::array<Parameter, kParameterCount> all{};
  for (int i = 0; i < kParameterCount; ++i) all[std::size_t(i)] = static_cast<Parameter>(i);
  return all;
}();

/// The model's parameters (the rows of kind model), in the registry's order.
inline constexpr int kModelParameterCount = [] {
  int n = 0;
  for (Parameter p : kParameters) n += kRegistry[std::size_t(p)].kind == ParameterKind::model ? 1 : 0;
  return n;
}();
inline constexpr std::array<Parameter, kModelParameterCount> kModelParameters = [] {
  std::array<Parameter, kModelParameterCount> all{};
  std::size_t n = 0;
  for (Parameter p : kParameters) {
    if (kRegistry[std::size_t(p)].kind == ParameterKind::model) all[n++] = p;
  }
  return all;
}();

/// A set of the map's parameters, indexed by their value.
using ParameterSet = std::bitset<kParameterCount>;

constexpr int index_of(Parameter p) { return static_cast<int>(p); }

/// Whether `p` is one of the map's parameters (has a value on a map point).
constexpr bool on_map_point(Parameter p) { return info(p).on_map_point(); }

/// The name used on command lines, in files and in JSON.
constexpr std::string_view parameter_name(Parameter p) { return info(p).name; }

/// Units in the files' (UDUNITS) spelling.
constexpr std::string_view parameter_units(Parameter p) { return info(p).units; }

/// The parameter (of any kind) called `name`, if there is one.
constexpr std::optional<Parameter> find_parameter(std::string_view name) {
  for (const ParameterInfo& r : kRegistry) {
    if (r.name == name) return r.parameter;
  }
  return std::nullopt;
}

/// The map parameter called `name`, if there is one.
constexpr std::optional<Parameter> parse_parameter(std::string_view name) {
  for (Parameter p : kParameters) {
    if (parameter_name(p) == name) return p;
  }
  return std::nullopt;
}

/// The value of the map parameter `p` at the map point (settings, energy).
inline double parameter_value(const WalkSettings& settings, double energy, Parameter p) {
  const ParameterInfo& r = info(p);
  return r.model_field ? settings.model.*r.model_field : r.value(settings, energy);
}

/// Sets the map parameter `p` of the map point (settings, energy) to `value`.
inline void set_parameter(WalkSettings& settings, double& energy, Parameter p, double value) {
  const ParameterInfo& r = info(p);
  if (r.model_field) {
    settings.model.*r.model_field = value;
  } else {
    r.set(settings, energy, value);
  }
}

/// The field of the model parameter `p` (a row of kind model) in `model`.
inline double& model_field(ModelParameters& model, Parameter p) { return model.*info(p).model_field; }

/// The unit of a map parameter in continuation's unknowns (its row's continuation_scale).
constexpr double continuation_scale(Parameter p) { return info(p).continuation_scale; }

/// The scan's axes, in the order of the scan file's dimensions.
inline constexpr int kScanAxes = [] {
  int n = 0;
  for (const ParameterInfo& r : kRegistry) n += r.scan_axis >= 0 ? 1 : 0;
  return n;
}();

inline constexpr std::array<Parameter, kScanAxes> kScanParameters = [] {
  std::array<Parameter, kScanAxes> all{};
  for (const ParameterInfo& r : kRegistry) {
    if (r.scan_axis >= 0) all[std::size_t(r.scan_axis)] = r.parameter;
  }
  return all;
}();

/// "<label> must <requirement>" where `value` lies outside the row's range, or an empty string.
inline std::string check_parameter(Parameter p, double value) {
  const ParameterInfo& r = info(p);
  if (r.range.contains(value)) return {};
  std::string message(r.label);
  if (!r.range.requirement.empty()) return message + " must " + std::string(r.range.requirement);
  char text[200];
  if (r.integer) {
    std::snprintf(text, sizeof text, " must be at least %.0f and at most %.0f, got %.17g", r.range.low,
                  r.range.high, value);
    return message + text;
  }
  return check_range(value, r.range.low, r.range.high, r.label, r.units);
}

/// A problem with the model's parameters in one line (their rows' ranges), or an empty string.
inline std::string validate(const ModelParameters& model) {
  for (Parameter p : kModelParameters) {
    if (std::string problem = check_parameter(p, model.*info(p).model_field); !problem.empty())
      return problem;
  }
  return {};
}

} // namespace slipwalk
