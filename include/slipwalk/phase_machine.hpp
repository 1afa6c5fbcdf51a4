#pragma once
/// \file
/// The phase machine of one run of the walker, for any integrator: the start, the phases and
/// their guards (the table in guards.hpp), the resets, the entry judgements and the goal.
///
/// A run starts at a vertical leg orientation (VLO) of leg 1: its toe at x = 0, the mass at
/// (0, y) with vertical velocity vy and the horizontal speed the energy leaves (seed Eq. 7).
/// The resets: at a VLO the stride is counted and its step length recorded; at a touchdown the
/// stance toe becomes the trailing one and the new toe lands at x + l0 cos(alpha); at a
/// take-off the trailing leg leaves. Under the flight rules a single stance leg that unloads
/// takes off into flight, which is ballistic and solved exactly, not stepped (fly): its apex,
/// then its landing on the new leg, as a touchdown from single support places it. The state of
/// the mass is continuous through every event; only the contacts change, so with events
/// located a touchdown places a leg of exactly l0 and costs no energy. What a start or a reset
/// exactly on a guard's zero does is said in guards.hpp: the limit from the side the state is
/// moving to, so results are continuous in the start.
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>

#include <slipwalk/guards.hpp>
#include <slipwalk/model.hpp>
#include <slipwalk/outcomes.hpp>

namespace slipwalk {

/// When a run ends with status `ok`; a zero count sets no limit of that kind.
struct Goal {
  int strides = 0; ///< VLOs after the start
  int steps = 0;   ///< touchdowns
};

/// Everything that defines a run but its start state.
struct WalkSettings {
  ModelParameters model;
  double touchdown_angle = 1.0; ///< alpha, leg angle at touchdown from the horizontal [rad]
  Rules rules = Rules::physical;
  double dt = 5e-4;             ///< RK4 step [s]
  double max_stride_time = 5.0; ///< a run with no VLO for this long ends in `timeout` [s]
  Goal goal;
  /// RK4 only: locate each event inside its step (true), or take it at the end of the first step
  /// past its guard (false: the seed's way, for the step-size study and scans that compare with
  /// the seed's counts). Unlocated, a step's overshoot past an event is kept, so every leg is
  /// clipped at zero force (seed Eq. 5).
  bool locate_events = true;
};

/// A state at a VLO: the stride map's coordinates. vx follows from the energy.
struct VloState {
  double y = 0.0;  ///< height [m]
  double vy = 0.0; ///< vertical velocity [m/s]
};

/// What an observer's `on_event` receives.
struct Event {
  EventKind kind;
  double t;           ///< [s]
  State<> state;      ///< at the event, after the reset
  double toe;         ///< vlo: stance toe; touchdown: the new toe; takeoff: the toe leaving [m]
  double step_length; ///< vlo: this stance toe minus the previous VLO's [m]; else 0
  int count;          ///< vlo: stride number; touchdown: step number; else 0
  Status status;      ///< end: the run's status; else running
};

/// The guards of the current phase, its transition guard first: what an integrator with its
/// own root finding (CVODE) watches.
struct ActiveGuards {
  std::array<Guard, 6> guards;
  int count;
};

/// An observer that observes nothing.
struct NoObserver {};

/// The phase machine of a run, for an integrator `Integrated` that derives from it (CRTP) and
/// provides `template <class Observer> void step(Observer&)`: one integration step, beginning
/// the run first if it has not begun, cut short at the first event in it, whose reset `apply`
/// performs.
///
/// The hybrid state is a Mode (contacts, phase, what changes only at events) and a Flow (time,
/// state, what changes at every step), the types the lockstep lanes hold for many walkers at
/// once (lockstep.hpp): a walker hands its state to a lane and takes it back through them.
///
/// Observers are template parameters, so a scan compiles a no-op to nothing. An observer may
/// have `void on_event(const Integrated&, const Event&)` and `void on_step(const Integrated&)`
/// (called after each step, including steps cut short at an event); it needs neither.
template <class Integrated>
class PhaseMachine {
 public:
  /// Preconditions: settings validated (positive parameters and dt, 0 < alpha <= pi/2).
  PhaseMachine(const WalkSettings& settings, double energy, VloState start)
      : settings_(settings),
        touchdown_reach_(settings.model.leg_length * std::cos(settings.touchdown_angle)),
        // Every leg whose unloading is a located event goes unclipped (see leg_pull): under the
        // physical rules both legs, under the seed's the trailing one (its take-off).
        // Unlocated, the overshoot is kept, so every leg is clipped.
        clipping_{settings.rules == Rules::seed || !settings.locate_events, !settings.locate_events} {
    mode_.contacts = {0.0, 0.0, false};
    mode_.before_vlo = false;
    mode_.after_vlo = true;
    mode_.touchdown_height = settings.model.leg_length * std::sin(settings.touchdown_angle);
    mode_.energy = energy;
    mode_.last_vlo_time = 0.0;
    mode_.model = model_constants(settings.model);
    const double vx2 = vlo_horizontal_speed_squared(settings.model, energy, start.y, start.vy);
    flow_ = {0.0, {0.0, start.y, vx2 > 0.0 ? std::sqrt(vx2) : 0.0, start.vy}, {}, false, 0.0};
    if (vx2 < 0.0) status_ = Status::invalid_energy;
  }

  /// Begins the run: the start event and the start's entry judgements (which may end it at
  /// once). run() and step() call it if the caller has not.
  template <class Observer>
  void start(Observer& observer) {
    if (!started_) begin(observer);
  }

  /// Runs until the goal, a failure or a timeout; returns the final status.
  template <class Observer>
  Status run(Observer& observer) {
    start(observer);
    while (status_ == Status::running) static_cast<Integrated&>(*this).step(observer);
    return status_;
  }

  Status run() {
    NoObserver none;
    return run(none);
  }

  Status status() const { return status_; }
  Phase phase() const { return phase_; }
  bool in_flight() const { return slipwalk::in_flight(phase_); }
  double time() const { return flow_.t; } ///< [s]
  const State<>& state() const { return flow_.s; }
  double lead_toe() const { return mode_.contacts.lead_toe; }   ///< stance toe in single support [m]
  double trail_toe() const { return mode_.contacts.trail_toe; } ///< meaningful in double support [m]
  int strides() const { return strides_; }                      ///< VLOs after the start
  int steps() const { return steps_; }                          ///< touchdowns
  const WalkSettings& settings() const { return settings_; }
  double touchdown_height() const { return mode_.touchdown_height; } ///< l0 sin(alpha) [m]
  /// Largest |E(t) - E0| / E0 seen at step ends and events so far.
  double max_energy_error() const { return flow_.max_energy_drift / std::fabs(mode_.energy); }
  /// Total energy [J] of the current state.
  double energy() const {
    return total_energy(flow_.s, evaluate(flow_.s), mode_.contacts.double_support, mode_.model);
  }
  /// Which legs' forces are clipped under these settings.
  Clipping clipping() const { return clipping_; }

  /// The hybrid state, for the lockstep lanes.
  const Mode<>& mode() const { return mode_; }
  const Flow<>& flow() const { return flow_; }

  /// The current energy by kind [J]: kinetic, gravitational, and in the springs of the legs in
  /// contact.
  struct EnergyParts {
    double kinetic;
    double gravitational;
    double spring;
  };
  EnergyParts energy_parts() const {
    const ModelParameters& p = settings_.model;
    const Evaluation<> e = evaluate(flow_.s);
    double spring = spring_energy(p, e.lead_length);
    if (phase_ == Phase::double_support) spring += spring_energy(p, e.trail_length);
    const State<>& s = flow_.s;
    return {0.5 * p.mass * (s.vx * s.vx + s.vy * s.vy), p.mass * p.gravity * s.y, spring};
  }

  /// Ground reaction forces [N] of the leading (stance) leg and of the trailing leg, which is
  /// zero outside double support.
  std::array<GroundForce, 2> ground_forces() const {
    const GroundForce lead = ground_reaction(settings_.model, flow_.s, lead_toe());
    if (phase_ != Phase::double_support) return {lead, GroundForce{0.0, 0.0}};
    return {lead, ground_reaction(settings_.model, flow_.s, trail_toe())};
  }

  /// Derivative and leg lengths at `s` with the current contacts of a stance phase (the
  /// integrated ones; in flight the lengths are right, the derivative is flight_evaluation's).
  SLIPWALK_INLINE Evaluation<> evaluate(const State<>& s) const {
    return slipwalk::evaluate(s, mode_.contacts, mode_.model, clipping_);
  }

  /// Derivative and leg lengths at `s` in flight: no leg in contact, the mass ballistic.
  Evaluation<> flight_evaluation(const State<>& s) const {
    return {{s.vx, s.vy, 0.0, -mode_.model.gravity}, leg_length(s, mode_.contacts.lead_toe), 0.0};
  }

  /// The value of `g` at `s` with leg lengths `e`; positive before its event.
  double guard_value(Guard g, const State<>& s, const Evaluation<>& e) const {
    return slipwalk::guard_value(g, s, e, mode_);
  }

  /// The guards of the current phase, from the table: its transition first, then its failures.
  ActiveGuards active_guards() const {
    ActiveGuards a{{}, 0};
    for (const GuardRule& r : kGuardRules) {
      if (active(r, phase_, settings_.rules) && r.transition) a.guards[a.count++] = r.guard;
    }
    for (const GuardRule& r : kGuardRules) {
      if (active(r, phase_, settings_.rules) && !r.transition) a.guards[a.count++] = r.guard;
    }
    return a;
  }

 protected:
  /// No VLO for longer than max_stride_time: judged at step ends.
  bool timed_out() const { return flow_.t - mode_.last_vlo_time > settings_.max_stride_time; }

  template <class Observer>
  void emit(Observer& observer, EventKind kind, double toe, double step_length, int count) {
    const Integrated& self = static_cast<const Integrated&>(*this);
    if constexpr (requires { observer.on_event(self, Event{}); }) {
      observer.on_event(self, Event{kind, flow_.t, flow_.s, toe, step_length, count, status_});
    }
  }

  template <class Observer>
  void begin(Observer& observer) {
    started_ = true;
    Evaluation<> e{};
    if (status_ == Status::running) e = switch_phase(Phase::single_after_vlo);
    emit(observer, EventKind::start, lead_toe(), 0.0, 0);
    if (status_ == Status::running) {
      check_entry(observer, e, 0);
    } else {
      emit(observer, EventKind::end, lead_toe(), 0.0, 0);
    }
  }

  template <class Observer>
  void finish(Status status, Observer& observer) {
    status_ = status;
    emit(observer, EventKind::end, lead_toe(), 0.0, 0);
  }

  /// The event of guard g at the current state: a failure ends the run; a reset is applied,
  /// observers see the event once the new phase is set up, then the goal and the new phase's
  /// entry judgements follow.
  template <class Observer>
  void apply(Guard g, Observer& observer) {
    const GuardRule& r = rule_of(g);
    if (r.event == EventKind::end) return finish(r.status, observer);
    Contacts<>& c = mode_.contacts;
    Evaluation<> e;
    switch (r.event) {
    case EventKind::vlo: {
      ++strides_;
      const double step_length = c.lead_toe - last_vlo_toe_;
      last_vlo_toe_ = c.lead_toe;
      mode_.last_vlo_time = flow_.t;
      e = switch_phase(r.next);
      integrator_reset(r);
      emit(observer, EventKind::vlo, c.lead_toe, step_length, strides_);
      if (strides_ == settings_.goal.strides) return finish(Status::ok, observer);
      break;
    }
    case EventKind::touchdown:
      c.trail_toe = c.lead_toe;
      c.lead_toe = flow_.s.x + touchdown_reach_;
      ++steps_;
      e = switch_phase(r.next);
      integrator_reset(r);
      emit(observer, EventKind::touchdown, c.lead_toe, 0.0, steps_);
      if (steps_ == settings_.goal.steps) return finish(Status::ok, observer);
      break;
    case EventKind::apex:
      e = switch_phase(r.next);
      integrator_reset(r);
      emit(observer, EventKind::apex, c.lead_toe, 0.0, 0);
      break;
    default: // take-off: of the trailing leg from double support, or of the stance leg into flight
      e = switch_phase(r.next);
      integrator_reset(r);
      emit(observer, EventKind::takeoff, in_flight() ? c.lead_toe : c.trail_toe, 0.0, 0);
      break;
    }
    check_entry(observer, e, r.leaves_zero);
  }

  /// Tells the integrator of the reset of transition r, if it keeps something that follows the
  /// contacts (the variational walker's tangent).
  void integrator_reset(const GuardRule& r) {
    Integrated& self = static_cast<Integrated&>(*this);
    if constexpr (requires { self.on_reset(r); }) self.on_reset(r);
  }

  /// One segment of a flight, to its next event, solved exactly (flight is never stepped).
  /// Before the apex: the apex, at t = vy / g. After it: the landing, where y falls through the
  /// level h = l0 sin(alpha), at the positive root of y + vy t - g t^2 / 2 = h; or, where the
  /// landing was never armed (the apex was below h), `fell` at the level h = 0. With the drop
  /// d = y - h >= 0 and vy <= 0 that root is t = 2 d / (sqrt(vy^2 + 2 g d) - vy), the quadratic's
  /// in a form without cancellation (the textbook (vy + sqrt(..)) / g loses every digit where
  /// d is small). The state there is put on the guard's zero: vy = 0 at the apex, y = h at the
  /// landing with vy = -sqrt(vy^2 + 2 g d). A segment that ends after the max stride time ends
  /// the run in `timeout` there, as a step does.
  template <class Observer>
  void fly(Observer& observer) {
    const double g = mode_.model.gravity;
    State<>& s = flow_.s;
    Guard next = Guard::apex;
    double tau = 0.0;
    if (phase_ == Phase::flight_before_apex) {
      tau = s.vy / g;
      s = {s.x + s.vx * tau, s.y + 0.5 * s.vy * tau, s.vx, 0.0};
    } else {
      next = flow_.armed ? Guard::landing : Guard::fell;
      const double level = flow_.armed ? mode_.touchdown_height : 0.0;
      const double drop = s.y - level;
      const double speed = std::sqrt(s.vy * s.vy + 2.0 * g * drop);
      tau = drop > 0.0 ? 2.0 * drop / (speed - s.vy) : 0.0;
      s = {s.x + s.vx * tau, level, s.vx, -speed};
    }
    flow_.t += tau;
    const Evaluation<> e = flight_evaluation(s);
    flow_.f = e.derivative;
    Integrated& self = static_cast<Integrated&>(*this);
    if constexpr (requires { self.on_flight(tau, next, e); }) self.on_flight(tau, next, e);
    if (timed_out()) return finish(Status::timeout, observer);
    apply(next, observer);
  }

  /// Switches to phase p at the current state: the derivative with the new contacts, and the
  /// energy check. Returns the state's evaluation with the new contacts, which stays the
  /// phase's entry evaluation (check_entry) as the reset moves neither the state nor a toe.
  Evaluation<> switch_phase(Phase p) {
    phase_ = p;
    mode_.before_vlo = p == Phase::single_before_vlo;
    mode_.after_vlo = p == Phase::single_after_vlo;
    mode_.contacts.double_support = p == Phase::double_support;
    const Evaluation<> e = in_flight() ? flight_evaluation(flow_.s) : evaluate(flow_.s);
    flow_.f = e.derivative;
    track_energy(e);
    return e;
  }

  /// The side a guard that is exactly zero at the current state moves to (guards.hpp).
  int zero_direction(Guard g, const Evaluation<>& e) const {
    return zero_guard_direction(guard_rates(g, flow_.s, e, mode_));
  }

  /// Where a phase begins: its failures (and liftoff) judged, its transition armed, or taken
  /// at once (see guards.hpp), with `e` the evaluation at the current state. `zeroed` are the
  /// guards the reset that began the phase left at zero exactly.
  template <class Observer>
  void check_entry(Observer& observer, const Evaluation<>& e, GuardSet zeroed) {
    std::optional<Guard> transition;
    for (const GuardRule& r : kGuardRules) {
      if (!active(r, phase_, settings_.rules)) continue;
      if (r.transition) {
        transition = r.guard;
        continue;
      }
      const double value = (zeroed & guard_bit(r.guard)) != 0 ? 0.0 : guard_value(r.guard, flow_.s, e);
      if (value < 0.0 || (value == 0.0 && zero_direction(r.guard, e) < 0)) return apply(r.guard, observer);
    }
    const GuardRule& t = rule_of(*transition);
    const double value = guard_value(t.guard, flow_.s, e);
    const int direction = value == 0.0 ? zero_direction(t.guard, e) : 0;
    const bool level = t.entry == Entry::level
                           ? value < 0.0
                           : t.entry == Entry::seed_level && settings_.rules == Rules::seed && value <= 0.0;
    flow_.armed = value > 0.0 || direction > 0;
    if (level || direction < 0) apply(t.guard, observer);
  }

  void track_energy(const Evaluation<>& e) {
    const double energy = total_energy(flow_.s, e, mode_.contacts.double_support, mode_.model);
    const double drift = std::fabs(energy - mode_.energy);
    if (drift > flow_.max_energy_drift) flow_.max_energy_drift = drift;
  }

  WalkSettings settings_;
  double touchdown_reach_; ///< l0 cos(alpha) [m]
  Clipping clipping_;
  Mode<> mode_;
  Flow<> flow_;
  Phase phase_ = Phase::single_after_vlo;
  Status status_ = Status::running;
  bool started_ = false;
  int strides_ = 0;
  int steps_ = 0;
  double last_vlo_toe_ = 0.0;
};

} // namespace slipwalk
