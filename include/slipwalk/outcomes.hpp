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

/// Which rule set decides touchdown and single-support flight (see guards.hpp): `physical`
/// ends a run where the stance leg unloads (status flight); `seed` reproduces the seed report's
/// counts; `flight` is the physical rules with a flight phase instead: a single stance leg that
/// unloads takes off, and the mass flies ballistically to the next touchdown.
enum class Rules : std::int8_t { physical, seed, flight };

inline constexpr EnumNames<Rules, 3> kRulesNames{
    {{{Rules::physical, "physical"}, {Rules::seed, "seed"}, {Rules::flight, "flight"}}}};

inline constexpr std::array<Rules, 3> kRuleSets = kRulesNames.values();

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

/// The phases of a run. The first three are integrated (stance); the flight phases, of the
/// `flight` rules only, are ballistic and solved exactly (phase_machine.hpp).
enum class Phase : std::int8_t {
  single_before_vlo,
  single_after_vlo,
  double_support,
  flight_before_apex,
  flight_after_apex
};

/// Every phase's name, in value order: the `flag_values` and `flag_meanings` of a trajectory
/// file.
inline constexpr EnumNames<Phase, 5> kPhaseNames{{{
    {Phase::single_before_vlo, "single_before_vlo"},
    {Phase::single_after_vlo, "single_after_vlo"},
    {Phase::double_support, "double_support"},
    {Phase::flight_before_apex, "flight_before_apex"},
    {Phase::flight_after_apex, "flight_after_apex"},
}}};

inline constexpr std::array<Phase, 5> kPhases = kPhaseNames.values();

/// The stance phases, which an integrator steps: the first kStancePhases of kPhases.
inline constexpr std::size_t kStancePhases = 3;

constexpr bool in_flight(Phase p) { return static_cast<std::size_t>(p) >= kStancePhases; }

constexpr std::string_view phase_name(Phase p) { return kPhaseNames(p); }

/// A touchdown from flight is a touchdown and a take-off into flight a take-off; the apex is
/// the top of a flight (vy = 0).
enum class EventKind : std::int8_t { start, vlo, touchdown, takeoff, end, apex };

/// Every event kind's name, in value order: the `flag_values` and `flag_meanings` of a
/// trajectory file.
inline constexpr EnumNames<EventKind, 6> kEventKindNames{{{
    {EventKind::start, "start"},
    {EventKind::vlo, "vlo"},
    {EventKind::touchdown, "touchdown"},
    {EventKind::takeoff, "takeoff"},
    {EventKind::end, "end"},
    {EventKind::apex, "apex"},
}}};

inline constexpr std::array<EventKind, 6> kEventKinds = kEventKindNames.values();

constexpr std::string_view event_kind_name(EventKind k) { return kEventKindNames(k); }

/// A stride's gait, named by its contact sequence (the phases it passed through): walking has
/// double support and no flight, running flight and no double support, `mixed` both; `none`
/// is no stride (a run that ended before its next VLO). A stride has single support always.
enum class Gait : std::int8_t { none, walking, running, mixed };

inline constexpr EnumNames<Gait, 4> kGaitNames{{{
    {Gait::none, "none"},
    {Gait::walking, "walking"},
    {Gait::running, "running"},
    {Gait::mixed, "mixed"},
}}};

constexpr std::string_view gait_name(Gait g) { return kGaitNames(g); }

/// The phases a stride passed through, one bit a Phase: its contact sequence.
using PhaseSet = std::uint8_t;

constexpr PhaseSet phase_bit(Phase p) { return static_cast<PhaseSet>(1u << static_cast<unsigned>(p)); }

/// The gait of a stride that passed through `phases` to its next VLO.
constexpr Gait gait_of(PhaseSet phases) {
  const bool double_support = (phases & phase_bit(Phase::double_support)) != 0;
  const bool flight =
      (phases & (phase_bit(Phase::flight_before_apex) | phase_bit(Phase::flight_after_apex))) != 0;
  if (double_support && flight) return Gait::mixed;
  if (flight) return Gait::running;
  if (double_support) return Gait::walking;
  return Gait::none;
}

} // namespace slipwalk
