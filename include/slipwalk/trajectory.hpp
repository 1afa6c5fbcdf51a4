#pragma once
/// \file
/// One walk in detail: a single configuration walked from a VLO for a number of touchdowns,
/// with its events and, on request, its trajectory sampled along the way (the `walk` app, its
/// file and the plots).
///
/// Legs are numbered by identity, not by role: leg 1 stands at the start (toe at x = 0) and
/// the legs alternate at each touchdown, so after n touchdowns the stance (leading) leg is
/// leg 1 + n mod 2. Numbered so, each leg's ground reaction force over its stance is one
/// continuous curve (the walking gait's double hump), where by role it would jump at every
/// touchdown.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include <slipwalk/limits.hpp>
#include <slipwalk/model.hpp>
#include <slipwalk/parameters.hpp>
#include <slipwalk/walker.hpp>

namespace slipwalk {

/// The most memory a walk's trajectory samples may take [bytes]; with its file's columns and
/// compression, writing it needs about three times this.
inline constexpr std::int64_t kMaxTrajectoryBytes = std::int64_t{512} << 20;

/// A single walk: the model, the configuration, its start state and how far to go. The
/// defaults are the seed's stable example gait at the seed's dt for single walks.
struct WalkSpec {
  ModelParameters model;
  Rules rules = Rules::physical;
  double energy = 839.0;          ///< total energy E [J]
  double touchdown_angle = 1.068; ///< alpha, leg angle at touchdown from the horizontal [rad]
  VloState start{0.995, 0.0};     ///< the start, a VLO of leg 1: height [m], vertical velocity [m/s]
  int steps = 10;                 ///< touchdowns to walk: the run ends `ok` at the last one
  double dt = 5e-4;               ///< RK4 step [s]
  double max_stride_time = 5.0;   ///< a run with no VLO for this long ends in `timeout` [s]
  int sample_every = 1;           ///< a trajectory sample every this many RK4 steps, and at events

  /// The walker's settings: its goal is `steps` touchdowns, with no limit on strides.
  WalkSettings settings() const { return {model, touchdown_angle, rules, dt, max_stride_time, {0, steps}}; }
};

/// A problem with the spec in one line, or an empty string when it is valid. The energy must
/// at least pay for the start state: its potential energy (gravity and the vertical leg's
/// spring) and the kinetic energy of vy.
inline std::string validate(const WalkSpec& s) {
  const auto number = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", v);
    return std::string(text);
  };
  if (std::string problem = validate(s.model); !problem.empty()) return problem;
  if (!std::isfinite(s.energy)) return "energy must be finite";
  if (!(s.touchdown_angle > 0.0 && s.touchdown_angle <= std::numbers::pi / 2)) {
    return "alpha must lie in (0, pi/2] rad";
  }
  const double l0 = s.model.leg_length;
  if (s.rules == Rules::flight) { // above l0 a start in flight (at its apex where vy = 0)
    if (!(s.start.y > 0.0 && std::isfinite(s.start.y))) return "start height y must be positive and finite";
  } else if (!(s.start.y > 0.0 && s.start.y <= l0)) {
    return "start height y must lie in (0, l0] = (0, " + number(l0) + "] m (above l0 under the flight rules)";
  }
  if (!std::isfinite(s.start.vy)) return "vertical velocity vy must be finite";
  if (vlo_horizontal_speed_squared(s.model, s.energy, s.start.y, s.start.vy) < 0.0) {
    const double needed = vlo_potential(s.model, s.start.y) + 0.5 * s.model.mass * s.start.vy * s.start.vy;
    return "energy " + number(s.energy) + " J is below the " + number(needed) + " J the start needs" +
           (s.start.vy == 0.0 ? " (its potential energy)" : " (its potential energy and m vy^2 / 2)");
  }
  for (const auto& [p, v] :
       {std::pair{Parameter::dt, s.dt}, std::pair{Parameter::max_stride_time, s.max_stride_time},
        std::pair{Parameter::steps, double(s.steps)},
        std::pair{Parameter::sample_every, double(s.sample_every)}}) {
    if (std::string problem = check_parameter(p, v); !problem.empty()) return problem;
  }
  return {};
}

/// The walk at one instant, as a trajectory file stores it. Legs by identity: index 0 is leg 1.
struct TrajectorySample {
  double t; ///< [s]
  State<> state;
  Phase phase;
  std::array<double, 2> toe;        ///< of each leg [m]; NaN while the leg swings
  std::array<GroundForce, 2> force; ///< ground reaction through each leg [N]; zero while it swings
  Walker::EnergyParts energy;       ///< [J]
};

/// An event of the walk, with whose toe it names and the energy error there.
struct TrajectoryEvent {
  Event event;
  int leg;             ///< 1 or 2: the leg of `event.toe`
  double energy_error; ///< (E - E0) / E0 at the event, with the contacts after its reset
  Gait gait;           ///< vlo: the gait of the stride that ends there (its contact sequence); else none
};

/// The most samples a walk of `spec` (validated) can record. Between two VLOs there is one
/// touchdown and at most max_stride_time (and the step that passes it), so the walk lasts at
/// most `steps` such intervals; a sample is kept every `sample_every` RK4 steps, and after each
/// of the three events of an interval (five with flight: take-off, apex, touchdown, VLO and a
/// take-off of a trailing leg).
inline std::int64_t max_samples(const WalkSpec& s, int sample_every) {
  const double rk4_steps = s.steps * std::ceil(s.max_stride_time / s.dt + 1.0);
  const std::int64_t events = s.rules == Rules::flight ? 5 : 3;
  return static_cast<std::int64_t>(std::ceil(rk4_steps / sample_every)) + events * std::int64_t{s.steps} +
         events;
}

/// A problem with recording the trajectory of `spec` (validated) within kMaxTrajectoryBytes,
/// to be checked before the walk, or an empty string.
inline std::string check_trajectory_memory(const WalkSpec& s) {
  const auto bytes = [&](int every) { return double(max_samples(s, every)) * sizeof(TrajectorySample); };
  if (bytes(s.sample_every) <= double(kMaxTrajectoryBytes)) return {};
  int every = s.sample_every;
  while (every < (1 << 30) && bytes(every) > double(kMaxTrajectoryBytes)) every *= 2;
  char text[400];
  std::snprintf(
      text, sizeof text,
      "the trajectory may need %.3g GiB (%d steps of up to the max stride time, %g s, at dt %g s, a "
      "sample every %d steps): more than the %lld MiB a walk may keep; sample every %d steps, walk "
      "fewer steps or lower the max stride time",
      bytes(s.sample_every) / double(1 << 30), s.steps, s.max_stride_time, s.dt, s.sample_every,
      static_cast<long long>(kMaxTrajectoryBytes >> 20), every);
  return text;
}

/// Everything one walk gives.
struct WalkResult {
  Status status = Status::running;
  double end_time = 0.0;                 ///< [s]
  int steps = 0;                         ///< touchdowns
  int strides = 0;                       ///< VLOs after the start
  double max_energy_error = 0.0;         ///< largest |E(t) - E0| / E0 at step ends and events
  std::int64_t integration_steps = 0;    ///< RK4 steps, the partial steps to events included
  std::vector<TrajectoryEvent> events;   ///< in time order, the start first and the end last
  std::vector<TrajectorySample> samples; ///< empty unless asked for
};

/// The walker's observer that keeps the events and, if `sample_every` > 0, the state after
/// every `sample_every`-th step and after every step that ends at an event (so each reset is
/// sampled where it happens, whatever the spacing), plus the start.
class TrajectoryRecorder {
 public:
  TrajectoryRecorder(double start_energy, int sample_every)
      : start_energy_(start_energy), sample_every_(sample_every) {}

  void on_event(const Walker& w, const Event& e) {
    Gait gait = Gait::none;
    if (e.kind == EventKind::vlo) {
      gait = gait_of(stride_phases_);
      stride_phases_ = phase_bit(Phase::single_after_vlo);
    } else if (e.kind != EventKind::end) {
      stride_phases_ |= phase_bit(w.phase());
    }
    events_.push_back({e, leg_of(w, e.kind), (w.energy() - start_energy_) / start_energy_, gait});
    if (e.kind == EventKind::start) {
      record(w); // no step comes before it
    } else {
      event_since_sample_ = true;
    }
  }

  void on_step(const Walker& w) {
    if (sample_every_ <= 0) return;
    ++steps_seen_;
    if (event_since_sample_ || steps_seen_ % sample_every_ == 0) record(w);
  }

  std::vector<TrajectoryEvent>& events() { return events_; }
  std::vector<TrajectorySample>& samples() { return samples_; }

 private:
  /// Index (0 or 1) of the stance leg in single support, the leading leg in double support.
  static int lead_index(const Walker& w) { return w.steps() % 2; }

  static int leg_of(const Walker& w, EventKind kind) {
    // At a take-off the event's toe is the trailing leg's, which has just left the ground.
    // Into flight, the stance (leading) leg leaves.
    const int index = kind == EventKind::takeoff && !w.in_flight() ? 1 - lead_index(w) : lead_index(w);
    return index + 1;
  }

  void record(const Walker& w) {
    if (sample_every_ <= 0) return;
    constexpr double kSwing = std::numeric_limits<double>::quiet_NaN();
    const int lead = lead_index(w);
    const int trail = 1 - lead;
    const std::array<GroundForce, 2> by_role = w.ground_forces();
    TrajectorySample s{w.time(), w.state(), w.phase(), {kSwing, kSwing}, {}, w.energy_parts()};
    if (!w.in_flight()) s.toe[lead] = w.lead_toe(); // in flight neither toe is on the ground
    s.force[lead] = by_role[0];
    s.force[trail] = by_role[1];
    if (w.phase() == Phase::double_support) s.toe[trail] = w.trail_toe();
    samples_.push_back(s);
    event_since_sample_ = false;
  }

  double start_energy_;
  int sample_every_;
  std::int64_t steps_seen_ = 0;
  bool event_since_sample_ = false;
  PhaseSet stride_phases_ = 0; ///< the phases of the stride so far (from the start or the last VLO)
  std::vector<TrajectoryEvent> events_;
  std::vector<TrajectorySample> samples_;
};

/// Walks `spec` (validated) to its goal or a failure; with `record_samples`, its trajectory
/// too. The VLOs are those a scan records for the same configuration, settings and dt, to the
/// bit: the same walker takes the same steps, and observers do not touch the numbers.
inline WalkResult run_walk(const WalkSpec& spec, bool record_samples) {
  Walker walker(spec.settings(), spec.energy, spec.start);
  TrajectoryRecorder recorder(spec.energy, record_samples ? spec.sample_every : 0);
  WalkResult r;
  r.status = walker.run(recorder);
  r.end_time = walker.time();
  r.steps = walker.steps();
  r.strides = walker.strides();
  r.max_energy_error = walker.max_energy_error();
  r.integration_steps = walker.integration_steps();
  r.events = std::move(recorder.events());
  r.samples = std::move(recorder.samples());
  return r;
}

} // namespace slipwalk
