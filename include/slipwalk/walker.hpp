#pragma once
/// \file
/// The walker: the hybrid phase machine of the spring-mass walker, integrated with fixed-step
/// RK4 and located events.
///
/// A run starts at a vertical leg orientation (VLO) of leg 1: its toe at x = 0, the mass at
/// (0, y) with vertical velocity vy and the horizontal speed the energy leaves (seed Eq. 7).
/// Phases and their guards (a guard is a function of the state, positive before its event):
///
///   single support, before the VLO   vlo        x_lead - x        -> VLO, single after VLO
///   single support, after the VLO    touchdown  y - l0 sin(alpha) -> toe at x + l0 cos(alpha)
///   double support                   takeoff    l0 - l_trail      -> single on the leading leg
///
/// A transition guard fires on a zero in the half-open interval (t0, t1] of a step: it must have
/// been positive at some earlier point of the phase ("armed"), so a guard that is zero right
/// after its own reset does not fire again. Two exceptions, both levels checked on entering the
/// phase: the `seed` rules touch down at once when y <= l0 sin(alpha) at the VLO (the seed's
/// level test), and a trailing leg that is already unloaded when the leading leg touches down
/// takes off at once (only the seed's flights leave it so).
///
/// Failures end a run; each is a level, checked at every step's end and on entering a phase,
/// and located like a transition:  backward vx < 0;  fell y < 0;  jumped y > l0;  flight (the
/// `physical` rules only) l_lead > l0, the stance leg in single support or the leading leg in
/// double support unloads;  vlo_in_double_support x > x_lead in double support;  timeout, no
/// VLO within `max_stride_time`. (A leading leg that unloads before the trailing one takes off
/// leaves the mass airborne at take-off; under the `seed` rules it is clipped at zero force and
/// the kink in the force costs RK4 its order for that step.)
///
/// Where a guard changes sign within a step, its root is found on the step's cubic Hermite
/// interpolant; the earliest root over all guards wins, the state is moved there by a partial
/// RK4 step from the step's start, the reset is applied and integration goes on from there with
/// full steps. Located so, a touchdown places a leg of length l0 to ~1e-12 m: no energy jump.
/// With `locate_events` off, an event is instead taken at the end of the first step where its
/// guard has fired, as the seed did; a touchdown then places a compressed leg.
///
/// The phase machine (phases, guards, resets, failures, goal) is PhaseMachine, written once for
/// every integrator: Walker here integrates it with RK4, and the CVODE cross-check
/// (src/cvode_walker.hpp) with CVODE and its own root finding.
#include <array>
#include <cmath>
#include <cstdint>
#include <string_view>

#include <slipwalk/events.hpp>
#include <slipwalk/model.hpp>
#include <slipwalk/rk4.hpp>

namespace slipwalk {

/// Which rule set decides touchdown and single-support flight (see the file comment).
enum class Rules : std::int8_t { physical, seed };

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

constexpr std::string_view rules_name(Rules r) { return r == Rules::seed ? "seed" : "physical"; }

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
  /// the seed's counts). Unlocated, a step's
  /// overshoot past an event is kept, so every leg is clipped at zero force (seed Eq. 5).
  bool locate_events = true;
};

/// A state at a VLO: the stride map's coordinates. vx follows from the energy.
struct VloState {
  double y = 0.0;  ///< height [m]
  double vy = 0.0; ///< vertical velocity [m/s]
};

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

/// Derivative of the state and the leg lengths it used: the guards and the energy need them.
struct Evaluation {
  State<> derivative;
  double lead_length;  ///< [m]
  double trail_length; ///< [m], double support only
};

/// The guards of the phase machine (see the file comment for their meaning).
enum class Guard : std::int8_t {
  vlo,
  touchdown,
  takeoff,
  backward,
  fell,
  jumped,
  flight,
  vlo_in_double_support
};

/// The guards of the current phase: its transition guard first, then its failure guards.
struct ActiveGuards {
  std::array<Guard, 6> guards;
  int count;
};

/// An observer that observes nothing.
struct NoObserver {};

/// The phase machine of a run, for an integrator `Integrated` that derives from it (CRTP) and
/// provides `template <class Observer> void step(Observer&)`: one integration step, beginning
/// the run first if it has not begun, cut short at the first event in it, whose reset `apply`
/// performs. Everything that decides what happens to the walker lives here: the phases, the
/// guards that are active in each, their values, the resets, the entry checks and the goal.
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
        legs_(settings.model),
        touchdown_height_(settings.model.leg_length * std::sin(settings.touchdown_angle)),
        touchdown_reach_(settings.model.leg_length * std::cos(settings.touchdown_angle)),
        energy_(energy) {
    const double vx2 = vlo_horizontal_speed_squared(settings.model, energy, start.y, start.vy);
    s_ = {0.0, start.y, vx2 > 0.0 ? std::sqrt(vx2) : 0.0, start.vy};
    if (vx2 < 0.0) status_ = Status::invalid_energy;
  }

  /// Begins the run: the start event and the start's entry checks (which may end it at once).
  /// run() and step() call it if the caller has not.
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
  double time() const { return t_; } ///< [s]
  const State<>& state() const { return s_; }
  double lead_toe() const { return lead_toe_; }   ///< stance toe in single support [m]
  double trail_toe() const { return trail_toe_; } ///< meaningful in double support [m]
  int strides() const { return strides_; }        ///< VLOs after the start
  int steps() const { return steps_; }            ///< touchdowns
  const WalkSettings& settings() const { return settings_; }
  double touchdown_height() const { return touchdown_height_; } ///< l0 sin(alpha) [m]
  /// Largest |E(t) - E0| / E0 seen at step ends and events so far.
  double max_energy_error() const { return max_energy_error_; }
  /// Total energy [J] of the current state.
  double energy() const { return total_energy(s_, evaluate(s_)); }

  /// The current energy by kind [J]: kinetic, gravitational, and in the springs of the legs in
  /// contact.
  struct EnergyParts {
    double kinetic;
    double gravitational;
    double spring;
  };
  EnergyParts energy_parts() const {
    const ModelParameters& p = settings_.model;
    const Evaluation e = evaluate(s_);
    double spring = spring_energy(p, e.lead_length);
    if (phase_ == Phase::double_support) spring += spring_energy(p, e.trail_length);
    return {0.5 * p.mass * (s_.vx * s_.vx + s_.vy * s_.vy), p.mass * p.gravity * s_.y, spring};
  }

  /// Ground reaction forces [N] of the leading (stance) leg and of the trailing leg, which is
  /// zero outside double support.
  std::array<GroundForce, 2> ground_forces() const {
    const GroundForce lead = ground_reaction(settings_.model, s_, lead_toe_);
    if (phase_ != Phase::double_support) return {lead, GroundForce{0.0, 0.0}};
    return {lead, ground_reaction(settings_.model, s_, trail_toe_)};
  }

  /// Derivative and leg lengths at `s` with the current contacts.
  SLIPWALK_INLINE Evaluation evaluate(const State<>& s) const {
    // Every leg whose unloading is a located event goes unclipped (see leg_pull): under the
    // physical rules both legs, under the seed's the trailing one (its take-off). Unlocated,
    // the overshoot is kept, so every leg is clipped.
    const bool unlocated = !settings_.locate_events;
    const LegPull<double> lead = leg_pull(s, lead_toe_, legs_, settings_.rules == Rules::seed || unlocated);
    Evaluation e{{s.vx, s.vy, lead.ax, lead.ay - legs_.gravity}, lead.length, 0.0};
    if (phase_ == Phase::double_support) {
      const LegPull<double> trail = leg_pull(s, trail_toe_, legs_, unlocated);
      e.derivative.vx = lead.ax + trail.ax;
      e.derivative.vy = lead.ay + trail.ay - legs_.gravity;
      e.trail_length = trail.length;
    }
    return e;
  }

  /// The value of `g` at `s` with leg lengths `e`; positive before its event.
  double guard_value(Guard g, const State<>& s, const Evaluation& e) const {
    const double l0 = settings_.model.leg_length;
    switch (g) {
    case Guard::vlo:
    case Guard::vlo_in_double_support: return lead_toe_ - s.x;
    case Guard::touchdown: return s.y - touchdown_height_;
    case Guard::takeoff: return l0 - e.trail_length;
    case Guard::backward: return s.vx;
    case Guard::fell: return s.y;
    case Guard::jumped: return l0 - s.y;
    case Guard::flight: return l0 - e.lead_length;
    }
    return 1.0;
  }

  /// The guards of the current phase; a failure guard fires where it is negative, the
  /// transition guard where it is not positive after having been positive in the phase.
  ActiveGuards active_guards() const {
    ActiveGuards a{{transition_guard(), Guard::backward, Guard::fell, Guard::jumped}, 4};
    if (phase_ == Phase::double_support) a.guards[a.count++] = Guard::vlo_in_double_support;
    if (settings_.rules == Rules::physical) a.guards[a.count++] = Guard::flight;
    return a;
  }

 protected:
  static constexpr bool is_transition(Guard g) {
    return g == Guard::vlo || g == Guard::touchdown || g == Guard::takeoff;
  }

  Guard transition_guard() const {
    switch (phase_) {
    case Phase::single_before_vlo: return Guard::vlo;
    case Phase::single_after_vlo: return Guard::touchdown;
    case Phase::double_support: return Guard::takeoff;
    }
    return Guard::vlo;
  }

  /// No VLO for longer than max_stride_time: checked at each step's end.
  bool timed_out() const { return t_ - last_vlo_time_ > settings_.max_stride_time; }

  template <class Observer>
  void emit(Observer& observer, EventKind kind, double toe, double step_length, int count) {
    const Integrated& self = static_cast<const Integrated&>(*this);
    if constexpr (requires { observer.on_event(self, Event{}); }) {
      observer.on_event(self, Event{kind, t_, s_, toe, step_length, count, status_});
    }
  }

  template <class Observer>
  void begin(Observer& observer) {
    started_ = true;
    if (status_ == Status::running) switch_phase(Phase::single_after_vlo);
    emit(observer, EventKind::start, lead_toe_, 0.0, 0);
    if (status_ == Status::running) {
      check_entry(observer);
    } else {
      emit(observer, EventKind::end, lead_toe_, 0.0, 0);
    }
  }

  template <class Observer>
  void finish(Status status, Observer& observer) {
    status_ = status;
    emit(observer, EventKind::end, lead_toe_, 0.0, 0);
  }

  static constexpr Status failure_status(Guard g) {
    switch (g) {
    case Guard::backward: return Status::backward;
    case Guard::fell: return Status::fell;
    case Guard::jumped: return Status::jumped;
    case Guard::flight: return Status::flight;
    case Guard::vlo_in_double_support: return Status::vlo_in_double_support;
    default: return Status::running;
    }
  }

  /// The reset of guard g's event, at the current state. Observers see the event once the new
  /// phase is set up, before its entry checks.
  template <class Observer>
  void apply(Guard g, Observer& observer) {
    switch (g) {
    case Guard::vlo: {
      ++strides_;
      const double step_length = lead_toe_ - last_vlo_toe_;
      last_vlo_toe_ = lead_toe_;
      last_vlo_time_ = t_;
      switch_phase(Phase::single_after_vlo);
      emit(observer, EventKind::vlo, lead_toe_, step_length, strides_);
      if (strides_ == settings_.goal.strides) return finish(Status::ok, observer);
      return check_entry(observer);
    }
    case Guard::touchdown:
      trail_toe_ = lead_toe_;
      lead_toe_ = s_.x + touchdown_reach_;
      ++steps_;
      switch_phase(Phase::double_support);
      emit(observer, EventKind::touchdown, lead_toe_, 0.0, steps_);
      if (steps_ == settings_.goal.steps) return finish(Status::ok, observer);
      return check_entry(observer);
    case Guard::takeoff:
      switch_phase(Phase::single_before_vlo);
      emit(observer, EventKind::takeoff, trail_toe_, 0.0, 0);
      return check_entry(observer);
    default: return finish(failure_status(g), observer);
    }
  }

  /// Switches to phase p at the current state: the derivative with the new contacts, and the
  /// energy check.
  void switch_phase(Phase p) {
    phase_ = p;
    const Evaluation e = evaluate(s_);
    f_ = e.derivative;
    track_energy(e);
  }

  /// On entering a phase: its failure levels, and its transition guard armed if positive (or
  /// taken at once where it is a level and already reached).
  template <class Observer>
  void check_entry(Observer& observer) {
    const Evaluation e = evaluate(s_);
    const ActiveGuards active = active_guards();
    for (int i = 1; i < active.count; ++i) { // [0] is the transition guard, the rest failures
      const Guard g = active.guards[i];
      // A leading leg just placed at length l0 is zero after its own reset (to rounding): its
      // unloading is judged from the next step's end on, when it has begun to compress.
      if (g == Guard::flight && phase_ == Phase::double_support) continue;
      if (guard_value(g, s_, e) < 0.0) return finish(failure_status(g), observer);
    }
    const Guard g = transition_guard();
    const double value = guard_value(g, s_, e);
    armed_ = value > 0.0;
    const bool level = g == Guard::takeoff || (g == Guard::touchdown && settings_.rules == Rules::seed);
    if (level && value <= 0.0) apply(g, observer);
  }

  double total_energy(const State<>& s, const Evaluation& e) const {
    const ModelParameters& p = settings_.model;
    double energy = mechanical_energy(p, s) + spring_energy(p, e.lead_length);
    if (phase_ == Phase::double_support) energy += spring_energy(p, e.trail_length);
    return energy;
  }

  void track_energy(const Evaluation& e) {
    const double error = std::fabs(total_energy(s_, e) - energy_) / std::fabs(energy_);
    if (error > max_energy_error_) max_energy_error_ = error;
  }

  WalkSettings settings_;
  LegConstants legs_;
  double touchdown_height_;
  double touchdown_reach_;
  double energy_; ///< E0 [J]

  double t_ = 0.0;
  State<> s_{};
  State<> f_{}; ///< derivative at s_ with the current contacts (RK4's first stage)
  double lead_toe_ = 0.0;
  double trail_toe_ = 0.0;
  Phase phase_ = Phase::single_after_vlo;
  Status status_ = Status::running;
  bool started_ = false;
  bool armed_ = false; ///< the transition guard has been positive in this phase
  int strides_ = 0;
  int steps_ = 0;
  double last_vlo_toe_ = 0.0;
  double last_vlo_time_ = 0.0;
  double max_energy_error_ = 0.0;
};

/// A run of the walker integrated with fixed-step RK4 and located events: construct at a VLO,
/// then `run` it, or `step` it one RK4 step at a time.
class Walker : public PhaseMachine<Walker> {
 public:
  using PhaseMachine::PhaseMachine;

  /// One RK4 step, cut short at the first event in it. Does nothing once the run has ended.
  template <class Observer>
  void step(Observer& observer) {
    start(observer);
    if (status_ != Status::running) return;
    const State<> end = rk4_step(derivative_fn(), s_, f_, settings_.dt);
    finish_step(end, evaluate(end), observer);
  }

  /// RK4 steps taken, including the partial steps to events.
  std::int64_t integration_steps() const { return rk4_steps_; }

  /// Completes a step whose end state `end` (after settings().dt) and its evaluation the caller
  /// computed: accepts it, or locates the first event in it and applies its reset. `step` is
  /// this after an RK4 step; the scan's lockstep batch computes `end` for many walkers at once.
  template <class Observer>
  void finish_step(const State<>& end, const Evaluation& e, Observer& observer) {
    ++rk4_steps_;
    const ActiveGuards active = active_guards();
    Guard first{};
    double first_tau = 0.0;
    bool any = false;
    for (int i = 0; i < active.count; ++i) {
      const Guard g = active.guards[i];
      const double value = guard_value(g, end, e);
      const bool fired = is_transition(g) ? armed_ && value <= 0.0 : value < 0.0;
      if (!fired) continue;
      const double tau = settings_.locate_events ? locate(g, end, e, value) : settings_.dt;
      if (!any || tau < first_tau) {
        first = g;
        first_tau = tau;
        any = true;
      }
    }
    if (!any) {
      t_ += settings_.dt;
      s_ = end;
      f_ = e.derivative;
      track_energy(e);
      if (!armed_ && guard_value(transition_guard(), s_, e) > 0.0) armed_ = true;
      if (timed_out()) finish(Status::timeout, observer);
    } else {
      s_ = rk4_step(derivative_fn(), s_, f_, first_tau);
      t_ += first_tau;
      apply(first, observer);
    }
    if constexpr (requires { observer.on_step(*this); }) observer.on_step(*this);
  }

 private:
  // The lockstep batch keeps the hot part of a walker's state in its lanes and hands a lane back
  // to finish_step for every step with an event.
  template <int Lanes, class Job>
  friend class Lockstep;

  auto derivative_fn() const {
    return [this](const State<>& s) { return evaluate(s).derivative; };
  }

  /// Time of g's zero after the step's start, on the step's cubic Hermite interpolant.
  double locate(Guard g, const State<>& end, const Evaluation& e, double end_value) const {
    const HermiteStep step{s_, f_, end, e.derivative, settings_.dt};
    const auto along = [&](double tau) {
      const State<> p = step.at(tau);
      return guard_value(g, p, evaluate(p));
    };
    const double start_value = guard_value(g, s_, evaluate(s_));
    return find_crossing(along, 0.0, start_value, settings_.dt, end_value);
  }

  std::int64_t rk4_steps_ = 0;
};

/// Makes RK4 walkers, for the scan driver and the stride map. Another integrator's factory (the
/// CVODE cross-check) returns its own walker type with the same interface: run(observer), run(), status(),
/// strides(), steps(), time(), max_energy_error(), integration_steps().
struct Rk4Walkers {
  Walker operator()(const WalkSettings& settings, double energy, VloState start) const {
    return Walker(settings, energy, start);
  }
};

} // namespace slipwalk
