#pragma once
/// \file
/// The names a run's outcome is told in: its rule set, its status, its phases and its events.
/// Their values are those the files store (`flag_values`), so they never change meaning.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include <slipwalk/enum_names.hpp>

namespace slipwalk {

/// Which rule set decides touchdown and single-support flight (see guards.hpp).
enum class Rules : std::int8_t { physical, seed };

inline constexpr EnumNames<Rules, 2> kRulesNames{{{{Rules::physical, "physical"}, {Rules::seed, "seed"}}}};

constexpr std::string_view rules_name(Rules r) { return kRulesNames(r); }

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

/// Every status's name, in value order.
inline constexpr EnumNames<Status, 11> kStatusNames{{{
    {Status::not_run, "not_run"},
    {Status::ok, "ok"},
    {Status::invalid_energy, "invalid_energy"},
    {Status::backward, "backward"},
    {Status::fell, "fell"},
    {Status::jumped, "jumped"},
    {Status::flight, "flight"},
    {Status::vlo_in_double_support, "vlo_in_double_support"},
    {Status::timeout, "timeout"},
    {Status::integration_failed, "integration_failed"},
    {Status::running, "running"},
}}};

/// The statuses a finished run can have, in value order: the `flag_values` of the files (every
/// one but running).
inline constexpr std::array<Status, 10> kFileStatuses = [] {
  std::array<Status, 10> v{};
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = kStatusNames.rows[i].first;
  return v;
}();

constexpr std::string_view status_name(Status s) { return kStatusNames(s); }

enum class Phase : std::int8_t { single_before_vlo, single_after_vlo, double_support };

/// Every phase's name, in value order: the `flag_values` and `flag_meanings` of a trajectory
/// file.
inline constexpr EnumNames<Phase, 3> kPhaseNames{{{
    {Phase::single_before_vlo, "single_before_vlo"},
    {Phase::single_after_vlo, "single_after_vlo"},
    {Phase::double_support, "double_support"},
}}};

inline constexpr std::array<Phase, 3> kPhases = kPhaseNames.values();

constexpr std::string_view phase_name(Phase p) { return kPhaseNames(p); }

enum class EventKind : std::int8_t { start, vlo, touchdown, takeoff, end };

/// Every event kind's name, in value order: the `flag_values` and `flag_meanings` of a
/// trajectory file.
inline constexpr EnumNames<EventKind, 5> kEventKindNames{{{
    {EventKind::start, "start"},
    {EventKind::vlo, "vlo"},
    {EventKind::touchdown, "touchdown"},
    {EventKind::takeoff, "takeoff"},
    {EventKind::end, "end"},
}}};

inline constexpr std::array<EventKind, 5> kEventKinds = kEventKindNames.values();

constexpr std::string_view event_kind_name(EventKind k) { return kEventKindNames(k); }

} // namespace slipwalk
