#pragma once
/// \file
/// The names a run's outcome is told in: its rule set, its status, its phases and its events.
/// Their values are those the files store (`flag_values`), so they never change meaning.
#include <array>
#include <cstdint>
#include <string_view>

namespace slipwalk {

/// Which rule set decides touchdown and single-support flight (see guards.hpp).
enum class Rules : std::int8_t { physical, seed };

constexpr std::string_view rules_name(Rules r) { return r == Rules::seed ? "seed" : "physical"; }

/// Outcome of a run. The values are those written to files (`flag_values`).
enum class Status : std::int8_t {
  not_run = -1, ///< no run made (a slot outside a computed index range)
  ok = 0,       ///< reached its goal
  invalid_energy = 1,
  backward = 2,
  fell = 3,
  jumped = 4,
  flight = 5,
  vlo_in_double_support = 6,
  timeout = 7,
  integration_failed = 8, ///< the integrator could not go on (CVODE's tests failed); never RK4
  running = 9,            ///< in progress; never written to a file
};

/// The statuses a finished run can have, in value order: the `flag_values` of the files.
inline constexpr std::array<Status, 10> kFileStatuses{Status::not_run,        Status::ok,
                                                      Status::invalid_energy, Status::backward,
                                                      Status::fell,           Status::jumped,
                                                      Status::flight,         Status::vlo_in_double_support,
                                                      Status::timeout,        Status::integration_failed};

constexpr std::string_view status_name(Status s) {
  switch (s) {
  case Status::not_run: return "not_run";
  case Status::ok: return "ok";
  case Status::invalid_energy: return "invalid_energy";
  case Status::backward: return "backward";
  case Status::fell: return "fell";
  case Status::jumped: return "jumped";
  case Status::flight: return "flight";
  case Status::vlo_in_double_support: return "vlo_in_double_support";
  case Status::timeout: return "timeout";
  case Status::integration_failed: return "integration_failed";
  case Status::running: return "running";
  }
  return "unknown";
}

enum class Phase : std::int8_t { single_before_vlo, single_after_vlo, double_support };

/// Every phase, in value order: the `flag_values` of a trajectory file.
inline constexpr std::array<Phase, 3> kPhases{Phase::single_before_vlo, Phase::single_after_vlo,
                                              Phase::double_support};

constexpr std::string_view phase_name(Phase p) {
  switch (p) {
  case Phase::single_before_vlo: return "single_before_vlo";
  case Phase::single_after_vlo: return "single_after_vlo";
  case Phase::double_support: return "double_support";
  }
  return "unknown";
}

enum class EventKind : std::int8_t { start, vlo, touchdown, takeoff, end };

/// Every event kind, in value order: the `flag_values` of a trajectory file.
inline constexpr std::array<EventKind, 5> kEventKinds{EventKind::start, EventKind::vlo, EventKind::touchdown,
                                                      EventKind::takeoff, EventKind::end};

constexpr std::string_view event_kind_name(EventKind k) {
  switch (k) {
  case EventKind::start: return "start";
  case EventKind::vlo: return "vlo";
  case EventKind::touchdown: return "touchdown";
  case EventKind::takeoff: return "takeoff";
  case EventKind::end: return "end";
  }
  return "unknown";
}

} // namespace slipwalk
