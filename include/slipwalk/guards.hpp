#pragma once
/// \file
/// The walker's hybrid state and the one table of its guards: every transition and failure of
/// the phase machine, with its function of the state, the phases and rule sets it is active in,
/// how it fires and what it leads to. The single walker, the lockstep lanes and the CVODE walker
/// all read this table; its evaluation is templated on the number type (double, or a pack of
/// lanes).
///
/// Each guard is a function of the state, positive before its event:
///
///   guard                  value               active in           leads to
///   vlo                    x_lead - x          single before VLO   VLO: single after VLO
///   touchdown              y - l0 sin(alpha)   single after VLO    touchdown: double support,
///                                                                    the new toe at x + l0 cos(alpha)
///   takeoff                l0 - l_trail        double support      take-off: single before VLO
///   backward               vx                  every phase         status backward
///   fell                   y                   every phase         status fell
///   jumped                 l0 - y              stance phases,      status jumped
///                                              not flight rules
///   vlo_in_double_support  x_lead - x          double support      status vlo_in_double_support
///   flight                 l0 - l_lead         stance phases,      status flight
///                                              physical rules only
///   liftoff                l0 - l_lead         single support,     take-off into flight: flight
///                                              flight rules only     before apex
///   lead_unloads           l0 - l_lead         double support,     status flight
///                                              flight rules only
///   apex                   vy                  flight before apex  apex: flight after apex
///   landing                y - l0 sin(alpha)   flight after apex   touchdown: single before VLO,
///                                                                    the new toe at x + l0 cos(alpha)
///
/// The `flight` rules are the physical rules with a flight phase: where the single stance leg
/// unloads (`liftoff`) the mass takes off; where the leading leg unloads in double support
/// (`lead_unloads`) the run still ends with status flight, as it has no flight to take. A mass
/// above l0 is no failure under them (`jumped` is not active): it flies, and a start above l0
/// takes off at once (a start at an apex). Flight is ballistic and never stepped: the phase
/// machine solves for its next event exactly (phase_machine.hpp), the apex at t = vy / g, the
/// landing where y falls through l0 sin(alpha) (or, where the apex is below that, `fell` where it
/// reaches the ground).
///
/// Within a stance phase, a failure fires where its guard is negative at a step's end; a
/// transition fires where its guard is not positive at a step's end after having been positive
/// at an earlier point of the phase (it is "armed"): the trigger is half-open, so a guard that
/// is zero right after its own reset does not fire again. The step's first zero is then located
/// (walker.hpp). `liftoff` is judged by its sign like a failure, with a reset (it is not its
/// phase's transition): the stance leg loaded again after a touchdown is shorter than l0.
///
/// Where a phase begins (the start, and after each reset) each active guard is judged at once:
///   - a failure guard (or liftoff) that is negative ends the run (takes off);
///   - a transition guard that is positive is armed; one that is negative waits to be armed,
///     except the take-off, a level (a trailing leg already unloaded at touchdown leaves at
///     once; only the seed rules' flights produce one), the apex, a level too (a take-off into
///     flight with the mass already falling passes its apex at once: the apex event is then at
///     the take-off, where vy < 0), and the seed rules' touchdown, their level test
///     y <= l0 sin(alpha), which fires at once where the VLO is not above it;
///   - a guard that is exactly zero behaves as the limit from the side the state is moving to:
///     its sign is that of its first non-zero time derivative (dg/dt, else d2g/dt2). Moving
///     down, a transition fires at once and a failure ends the run; moving up, a transition is
///     armed and a failure is clear. So a start exactly on the touchdown level with the mass
///     sinking (or accelerating downward) touches down at t = 0 with the new leg at rest
///     length, and one with the mass rising waits until it falls through the level: the same
///     as a start 1e-9 m above it. A guard whose reset leaves it at zero by construction (the
///     new leading leg at touchdown is exactly l0 long, so `flight`, `lead_unloads` and
///     `liftoff`) is judged the same way, as zero, whatever rounding made of its value.
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string_view>
#include <utility>

#include <slipwalk/detail/lanes.hpp>
#include <slipwalk/model.hpp>
#include <slipwalk/outcomes.hpp>

namespace slipwalk {

/// The guards, in the order in which a tie between two events at the same instant is broken.
enum class Guard : std::int8_t {
  vlo,
  touchdown,
  takeoff,
  backward,
  fell,
  jumped,
  vlo_in_double_support,
  flight,
  liftoff,
  lead_unloads,
  apex,
  landing
};

inline constexpr int kGuardCount = 12;

/// A set of guards, one bit a Guard.
using GuardSet = std::uint16_t;

constexpr GuardSet guard_bit(Guard g) { return static_cast<GuardSet>(1u << static_cast<unsigned>(g)); }

/// How a transition guard that is not positive where its phase begins behaves (file comment).
enum class Entry : std::int8_t {
  wait,       ///< waits to be armed
  level,      ///< fires at once where negative
  seed_level, ///< under the seed rules fires at once where not positive; else waits
};

/// One entry of the table.
struct GuardRule {
  Guard guard;
  std::string_view name;
  bool transition;                     ///< its phase's transition (armed, then <= 0), or judged by sign (< 0)
  std::array<bool, kPhases.size()> in; ///< active in each Phase
  std::array<bool, kRuleSets.size()> under; ///< active under each rule set
  Entry entry;                              ///< transitions: where the phase begins not positive
  EventKind event;                          ///< the event of a reset; end for a failure
  Phase next;                               ///< resets: the phase after the reset
  Status status;                            ///< failures: the status the run ends with; else running
  GuardSet leaves_zero;                     ///< resets: the guards the reset sets to zero exactly
};

// One row a guard (two lines), its columns aligned: clang-format would put a field a line.
// Active in: single before VLO, single after VLO, double support, flight before apex, after.
// Under: physical, seed, flight rules.
// clang-format off
inline constexpr std::array<GuardRule, kGuardCount> kGuardRules{{
  // guard                         name                     transition  active in                          under
  //                               entry               event                 next                        status                        leaves zero
  {Guard::vlo,                   "vlo",                   true,  {true,  false, false, false, false}, {true,  true,  true},
                                 Entry::wait,        EventKind::vlo,       Phase::single_after_vlo,    Status::running,              0},
  {Guard::touchdown,             "touchdown",             true,  {false, true,  false, false, false}, {true,  true,  true},
                                 Entry::seed_level,  EventKind::touchdown, Phase::double_support,      Status::running,              guard_bit(Guard::flight) | guard_bit(Guard::lead_unloads)},
  {Guard::takeoff,               "takeoff",               true,  {false, false, true,  false, false}, {true,  true,  true},
                                 Entry::level,       EventKind::takeoff,   Phase::single_before_vlo,   Status::running,              0},
  {Guard::backward,              "backward",              false, {true,  true,  true,  true,  true},  {true,  true,  true},
                                 Entry::wait,        EventKind::end,       Phase::single_after_vlo,    Status::backward,             0},
  {Guard::fell,                  "fell",                  false, {true,  true,  true,  true,  true},  {true,  true,  true},
                                 Entry::wait,        EventKind::end,       Phase::single_after_vlo,    Status::fell,                 0},
  {Guard::jumped,                "jumped",                false, {true,  true,  true,  false, false}, {true,  true,  false},
                                 Entry::wait,        EventKind::end,       Phase::single_after_vlo,    Status::jumped,               0},
  {Guard::vlo_in_double_support, "vlo_in_double_support", false, {false, false, true,  false, false}, {true,  true,  true},
                                 Entry::wait,        EventKind::end,       Phase::single_after_vlo,    Status::vlo_in_double_support, 0},
  {Guard::flight,                "flight",                false, {true,  true,  true,  false, false}, {true,  false, false},
                                 Entry::wait,        EventKind::end,       Phase::single_after_vlo,    Status::flight,               0},
  {Guard::liftoff,               "liftoff",               false, {true,  true,  false, false, false}, {false, false, true},
                                 Entry::wait,        EventKind::takeoff,   Phase::flight_before_apex,  Status::running,              0},
  {Guard::lead_unloads,          "lead_unloads",          false, {false, false, true,  false, false}, {false, false, true},
                                 Entry::wait,        EventKind::end,       Phase::single_after_vlo,    Status::flight,               0},
  {Guard::apex,                  "apex",                  true,  {false, false, false, true,  false}, {false, false, true},
                                 Entry::level,       EventKind::apex,      Phase::flight_after_apex,   Status::running,              guard_bit(Guard::apex)},
  {Guard::landing,               "landing",               true,  {false, false, false, false, true},  {false, false, true},
                                 Entry::wait,        EventKind::touchdown, Phase::single_before_vlo,   Status::running,              guard_bit(Guard::liftoff)},
}};
// clang-format on

constexpr const GuardRule& rule_of(Guard g) { return kGuardRules[static_cast<std::size_t>(g)]; }

constexpr bool active_under(const GuardRule& r, Rules rules) {
  return r.under[static_cast<std::size_t>(rules)];
}

constexpr bool active(const GuardRule& r, Phase p, Rules rules) {
  return r.in[static_cast<std::size_t>(p)] && active_under(r, rules);
}

/// Whether r is active under some rule set in some stance phase: the guards a step's end checks.
constexpr bool stepped(const GuardRule& r) {
  bool any = false;
  for (std::size_t p = 0; p < kStancePhases; ++p) any = any || r.in[p];
  return any;
}

/// Whether r is active under every rule set.
constexpr bool under_every_rule_set(const GuardRule& r) {
  bool all = true;
  for (bool u : r.under) all = all && u;
  return all;
}

/// The part of a walker's hybrid state that changes only at events and that the flow between
/// them reads. T and M: double and bool, or a pack of lanes and its mask.
template <class T = double, class M = bool>
struct Mode {
  Contacts<T, M> contacts;
  M before_vlo;       ///< in single support before the VLO
  M after_vlo;        ///< in single support after it (the phase at a start)
  T touchdown_height; ///< l0 sin(alpha) [m]
  T energy;           ///< E0, of the run's start [J]
  T last_vlo_time;    ///< [s]
  ModelConstants<T> model;
};

/// The part that changes at every step.
template <class T = double, class M = bool>
struct Flow {
  T t; ///< [s]
  State<T> s;
  State<T> f; ///< the derivative at s with the mode's contacts: RK4's first stage
  M armed;    ///< the phase's transition guard has been positive in this phase
  /// Largest |E - E0| [J] at step ends and events so far. Divided by |E0| only when asked for
  /// (max_energy_error): correctly rounded division by a positive number is monotonic, so the
  /// quotient of the largest is the largest quotient, bit for bit, and a step costs no division.
  T max_energy_drift;
};

namespace detail {

/// Calls f(std::integral_constant<std::size_t, I>) for every entry I of the table, unrolled, so
/// that each entry's properties are constants where f is compiled.
template <class F>
SLIPWALK_INLINE void for_each_guard(F&& f) {
  [&]<std::size_t... I>(std::index_sequence<I...>) SLIPWALK_INLINE_LAMBDA {
    (f(std::integral_constant<std::size_t, I>{}), ...);
  }
  (std::make_index_sequence<kGuardCount>{});
}

/// Where the guard of table entry I is active, by stance phase (the rule set is the caller's to
/// check; flight is never stepped).
template <std::size_t I, class T, class M>
SLIPWALK_INLINE M active_in(const Mode<T, M>& mode) {
  constexpr const GuardRule& r = kGuardRules[I];
  M m(false);
  if constexpr (r.in[0]) m = m || mode.before_vlo;
  if constexpr (r.in[1]) m = m || mode.after_vlo;
  if constexpr (r.in[2]) m = m || mode.contacts.double_support;
  return m;
}

} // namespace detail

/// The value of guard g at state `s` with leg lengths `e`; positive before its event.
template <class T, class M>
SLIPWALK_INLINE T guard_value(Guard g, const State<T>& s, const Evaluation<T>& e, const Mode<T, M>& mode) {
  switch (g) {
  case Guard::vlo:
  case Guard::vlo_in_double_support: return mode.contacts.lead_toe - s.x;
  case Guard::touchdown: return s.y - mode.touchdown_height;
  case Guard::takeoff: return mode.model.rest_length - e.trail_length;
  case Guard::backward: return s.vx;
  case Guard::fell: return s.y;
  case Guard::jumped: return mode.model.rest_length - s.y;
  case Guard::flight:
  case Guard::liftoff:
  case Guard::lead_unloads: return mode.model.rest_length - e.lead_length;
  case Guard::apex: return s.vy;
  case Guard::landing: return s.y - mode.touchdown_height;
  }
  return T(1.0);
}

/// The value of guard g at `s` from the state alone, a leg's length computed only for the guards
/// that read one: what the event locator's iterations need, without the right-hand side.
inline double guard_value(Guard g, const State<>& s, const Mode<>& mode) {
  Evaluation<> e{};
  if (g == Guard::takeoff) e.trail_length = leg_length(s, mode.contacts.trail_toe);
  if (g == Guard::flight || g == Guard::liftoff || g == Guard::lead_unloads) {
    e.lead_length = leg_length(s, mode.contacts.lead_toe);
  }
  return guard_value(g, s, e, mode);
}

/// The first two time derivatives of guard g at `s` (scalar: for the judgement of a guard that
/// is zero where a phase begins). The state's derivative is e.derivative; a leg's length has
/// dl/dt = (d vx + y vy) / l and d2l/dt2 = (vx^2 + vy^2 + d ax + y ay - (dl/dt)^2) / l.
/// `backward` has no second derivative here: vx and ax vanish together only at a VLO without
/// horizontal speed, where the mass stays on the vertical line and vx stays zero.
struct GuardRates {
  double first;  ///< dg/dt
  double second; ///< d2g/dt2
};

inline GuardRates guard_rates(Guard g, const State<>& s, const Evaluation<>& e, const Mode<>& mode) {
  const State<>& f = e.derivative;
  const auto leg = [&](double toe, double length) {
    const double d = s.x - toe;
    const double rate = leg_rate(s, toe, length);
    return GuardRates{-rate, -(s.vx * s.vx + s.vy * s.vy + d * f.vx + s.y * f.vy - rate * rate) / length};
  };
  switch (g) {
  case Guard::vlo:
  case Guard::vlo_in_double_support: return {-s.vx, -f.vx};
  case Guard::touchdown:
  case Guard::landing:
  case Guard::fell: return {s.vy, f.vy};
  case Guard::takeoff: return leg(mode.contacts.trail_toe, e.trail_length);
  case Guard::backward: return {f.vx, 0.0};
  case Guard::jumped: return {-s.vy, -f.vy};
  case Guard::flight:
  case Guard::liftoff:
  case Guard::lead_unloads: return leg(mode.contacts.lead_toe, e.lead_length);
  case Guard::apex: return {f.vy, 0.0}; // in flight, where the apex is active, ay = -g is constant
  }
  return {0.0, 0.0};
}

/// The gradient of a guard: its partial derivatives with respect to the state, the toes and the
/// two parameters the guards read besides the state (the variational walker's saltation).
struct GuardGradient {
  State<> state;                ///< d g / d (x, y, vx, vy)
  double lead_toe = 0.0;        ///< d g / d x_lead
  double trail_toe = 0.0;       ///< d g / d x_trail
  double rest_length = 0.0;     ///< d g / d l0
  double touchdown_angle = 0.0; ///< d g / d alpha
};

/// Precondition for the guards of a leg's length: the leg's length e.*_length is positive.
inline GuardGradient guard_gradient(Guard g, const State<>& s, const Evaluation<>& e, const Mode<>& mode,
                                    double touchdown_angle) {
  GuardGradient d{{0.0, 0.0, 0.0, 0.0}};
  const auto leg = [&](double toe, double length, double& d_toe) {
    const double dx = (s.x - toe) / length;
    d.state = {-dx, -s.y / length, 0.0, 0.0};
    d_toe = dx;
    d.rest_length = 1.0;
  };
  switch (g) {
  case Guard::vlo:
  case Guard::vlo_in_double_support:
    d.state.x = -1.0;
    d.lead_toe = 1.0;
    break;
  case Guard::touchdown:
  case Guard::landing:
    d.state.y = 1.0;
    d.rest_length = -std::sin(touchdown_angle);
    d.touchdown_angle = -mode.model.rest_length * std::cos(touchdown_angle);
    break;
  case Guard::takeoff: leg(mode.contacts.trail_toe, e.trail_length, d.trail_toe); break;
  case Guard::backward: d.state.vx = 1.0; break;
  case Guard::fell: d.state.y = 1.0; break;
  case Guard::jumped:
    d.state.y = -1.0;
    d.rest_length = 1.0;
    break;
  case Guard::flight:
  case Guard::liftoff:
  case Guard::lead_unloads: leg(mode.contacts.lead_toe, e.lead_length, d.lead_toe); break;
  case Guard::apex: d.state.vy = 1.0; break;
  }
  return d;
}

/// The side a guard that is exactly zero moves to: -1 down (its event), +1 up, 0 neither.
inline int zero_guard_direction(const GuardRates& r) {
  const double leading = r.first != 0.0 ? r.first : r.second;
  return (leading > 0.0) - (leading < 0.0);
}

/// What a step's end means for the flow, for one walker or every lane.
template <class M>
struct StepFires {
  M any;     ///< some guard fired
  M armed;   ///< the flow's `armed` after the step, if it is accepted
  M timeout; ///< no VLO for longer than the max stride time
};

/// The guards at the end of a step of the flow: which fired, as well.
template <class M>
struct StepCheck : StepFires<M> {
  std::array<M, kGuardCount> fired; ///< by Guard value
};

namespace detail {
/// Whether a step of length dt [s] from `flow` ends with no VLO for longer than max_stride_time.
template <class T, class M>
SLIPWALK_INLINE M times_out(const Flow<T, M>& flow, const Mode<T, M>& mode, double dt,
                            double max_stride_time) {
  return (flow.t + dt) - mode.last_vlo_time > max_stride_time;
}
} // namespace detail

/// Checks the guards active in `mode` (under `rules`) at the end `end` of a step of length `dt`
/// [s] from `flow`, whose evaluation is `e`.
template <class T, class M>
SLIPWALK_INLINE StepCheck<M> check_step_end(const Flow<T, M>& flow, const Mode<T, M>& mode,
                                            const State<T>& end, const Evaluation<T>& e, Rules rules,
                                            double dt, double max_stride_time) {
  StepCheck<M> c{{M(false), flow.armed, detail::times_out(flow, mode, dt, max_stride_time)}, {}};
  detail::for_each_guard([&](auto index) SLIPWALK_INLINE_LAMBDA {
    constexpr std::size_t i = decltype(index)::value;
    constexpr const GuardRule& r = kGuardRules[i];
    M fired(false);
    if constexpr (!stepped(r)) return;
    if (under_every_rule_set(r) || active_under(r, rules)) {
      const M in = detail::active_in<i>(mode);
      const T value = guard_value(r.guard, end, e, mode);
      if constexpr (r.transition) {
        fired = in && flow.armed && value <= 0.0;
        c.armed = c.armed || (in && value > 0.0);
      } else {
        fired = in && value < 0.0;
      }
    }
    c.fired[i] = fired;
    c.any = c.any || fired;
  });
  return c;
}

/// One transition guard is active in each phase: the phase's own (step_end_fires and the phase
/// machine's entry judgement rely on it).
constexpr bool one_transition_a_phase() {
  for (std::size_t p = 0; p < kPhases.size(); ++p) {
    int transitions = 0;
    for (const GuardRule& r : kGuardRules) transitions += r.transition && r.in[p];
    if (transitions != 1) return false;
  }
  return true;
}
static_assert(one_transition_a_phase());

/// What of check_step_end a pack of lanes needs to go on stepping: StepCheck's any, armed and
/// timeout, equal to check_step_end's, with few mask operations (no guard's own mask is
/// formed). With check_step_end a pack's mask instructions (AVX-512's compares, kand and kor,
/// three a guard), not its arithmetic, bounded the lanes' step. Here the failures are judged
/// by their lowest value, a NaN passed over (it is below zero neither way), and the
/// transitions by the value of the one active in each lane's phase (NaN where a lane has none:
/// it fires and arms nothing). A lane in which some guard fired is handed to its walker, whose
/// check_step_end says which.
template <class T, class M>
SLIPWALK_INLINE StepFires<M> step_end_fires(const Flow<T, M>& flow, const Mode<T, M>& mode,
                                            const State<T>& end, const Evaluation<T>& e, Rules rules,
                                            double dt, double max_stride_time) {
  using detail::select;
  T lowest(std::numeric_limits<double>::infinity());
  T transition(std::numeric_limits<double>::quiet_NaN());
  detail::for_each_guard([&](auto index) SLIPWALK_INLINE_LAMBDA {
    constexpr std::size_t i = decltype(index)::value;
    constexpr const GuardRule& r = kGuardRules[i];
    if constexpr (!stepped(r)) return;
    if (!under_every_rule_set(r) && !active_under(r, rules)) return;
    const T value = guard_value(r.guard, end, e, mode);
    if constexpr (r.transition) {
      transition = select(detail::active_in<i>(mode), value, transition);
    } else {
      constexpr bool everywhere = r.in[0] && r.in[1] && r.in[2];
      T v = value;
      if constexpr (!everywhere) v = select(detail::active_in<i>(mode), value, lowest);
      lowest = select(v < lowest, v, lowest); // a NaN v is passed over
    }
  });
  return {lowest < 0.0 || (flow.armed && transition <= 0.0), flow.armed || transition > 0.0,
          detail::times_out(flow, mode, dt, max_stride_time)};
}

/// Accepts the step to `end` (evaluation `e`, length `dt` [s]) where `accept`, with `armed` its
/// arming (StepCheck::armed): the flow moves there and the energy drift is tracked.
template <class T, class M>
SLIPWALK_INLINE void accept_step(Flow<T, M>& flow, const Mode<T, M>& mode, const State<T>& end,
                                 const Evaluation<T>& e, const M& accept, const M& armed, double dt) {
  using detail::select;
  using std::abs;
  const T drift = abs(total_energy(end, e, mode.contacts.double_support, mode.model) - mode.energy);
  flow.max_energy_drift = select(accept && drift > flow.max_energy_drift, drift, flow.max_energy_drift);
  flow.armed = (accept && armed) || (!accept && flow.armed);
  flow.t = select(accept, flow.t + dt, flow.t);
  flow.s = {select(accept, end.x, flow.s.x), select(accept, end.y, flow.s.y),
            select(accept, end.vx, flow.s.vx), select(accept, end.vy, flow.s.vy)};
  const State<T>& f = e.derivative;
  flow.f = {select(accept, f.x, flow.f.x), select(accept, f.y, flow.f.y), select(accept, f.vx, flow.f.vx),
            select(accept, f.vy, flow.f.vy)};
}

} // namespace slipwalk
