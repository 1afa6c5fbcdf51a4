#pragma once
/// \file
/// The walker: the phase machine (phase_machine.hpp, with its guards in guards.hpp) integrated
/// with fixed-step RK4 and located events.
///
/// After each step the guards are checked at its end (guards.hpp says when each fires). Where
/// one fired, its root is found on the step's cubic Hermite interpolant; the earliest root over
/// all guards wins, the state is moved there by a partial RK4 step from the step's start, the
/// reset is applied and integration goes on from there with full steps. Located so, a touchdown
/// places a leg of length l0 to ~1e-12 m: no energy jump. With `locate_events` off, an event is
/// instead taken at the end of the first step where its guard has fired, as the seed did; a
/// touchdown then places a compressed leg.
///
/// Flight (under the flight rules) is not stepped: a walker in flight takes, as its step, the
/// exact ballistic segment to the flight's next event (PhaseMachine::fly).
///
/// A walker may carry a tangent (variational.hpp): the derivatives of its state with respect to
/// its start and parameters, integrated along the same RK4 steps, with the saltation at each
/// event. The plain Walker carries none and compiles to the state alone.
///
/// Everything that decides what happens to the walker is the phase machine's: a walker adds the
/// integrator only, and the CVODE cross-check (io/cvode_walker.hpp) integrates the same phase
/// machine with CVODE and its own root finding.
#include <cstdint>
#include <optional>

#include <slipwalk/events.hpp>
#include <slipwalk/guards.hpp>
#include <slipwalk/phase_machine.hpp>
#include <slipwalk/rk4.hpp>
#include <slipwalk/walker_category.hpp>

namespace slipwalk {

/// The tangent of a walker that has none.
struct NoTangent {
  static constexpr int columns = 0;
  struct Lane {};
  template <class U>
  using OfLanes = NoTangent;
  Lane lane(int) const { return {}; } ///< a lane of lanes without a tangent: nothing to hand back
};

/// A run of the walker integrated with fixed-step RK4 and located events: construct at a VLO,
/// then `run` it, or `step` it one RK4 step at a time. `Tangent` is NoTangent, or a
/// Sensitivity (variational.hpp) that the walker integrates alongside its state.
template <class Tangent>
class BasicWalker : public PhaseMachine<BasicWalker<Tangent>> {
  using Base = PhaseMachine<BasicWalker<Tangent>>;
  friend Base; // calls on_reset
  static constexpr bool kTangent = Tangent::columns > 0;

 public:
  using TangentType = Tangent;

  BasicWalker(const WalkSettings& settings, double energy, VloState start, Tangent tangent = {})
      : Base(settings, energy, start), tangent_(std::move(tangent)) {
    if constexpr (kTangent) tangent_.begin(settings, energy, start, this->flow_.s);
  }

  /// One RK4 step, cut short at the first event in it; in flight, the segment to the flight's
  /// next event. Does nothing once the run has ended.
  template <class Observer>
  void step(Observer& observer) {
    this->start(observer);
    if (this->status_ != Status::running) return;
    if (this->in_flight()) {
      this->fly(observer);
      if constexpr (requires { observer.on_step(*this); }) observer.on_step(*this);
      return;
    }
    Evaluation<> at_end;
    const State<> end = advance(this->settings_.dt, at_end);
    finish_step(end, at_end, observer);
  }

  /// RK4 steps taken, including the partial steps to events.
  std::int64_t integration_steps() const { return rk4_steps_; }

  /// The derivatives of the state with respect to the start and parameters (variational.hpp).
  const Tangent& tangent() const { return tangent_; }

  /// Takes back the flow (and the tangent's) from a lockstep lane that advanced it by `steps` RK4
  /// steps without an event (the mode does not change between events).
  void resume(const Flow<>& flow, std::int64_t steps, const typename Tangent::Lane& tangent) {
    this->flow_ = flow;
    rk4_steps_ += steps;
    if constexpr (kTangent) tangent_.resume(tangent);
  }

  /// Completes a step whose end state `end` (after settings().dt) and its evaluation the caller
  /// computed: accepts it, or locates the first event in it and applies its reset. `step` is
  /// this after an RK4 step; the lockstep lanes compute `end` (and the tangent's) for many
  /// walkers at once and hand a walker the steps that have an event.
  template <class Observer>
  void finish_step(const State<>& end, const Evaluation<>& e, Observer& observer) {
    const WalkSettings& settings = this->settings_;
    Flow<>& flow = this->flow_;
    ++rk4_steps_;
    const StepCheck<bool> check =
        check_step_end(flow, this->mode_, end, e, settings.rules, settings.dt, settings.max_stride_time);
    if (!check.any) {
      accept_step(flow, this->mode_, end, e, true, check.armed, settings.dt);
      if constexpr (kTangent) tangent_.accept();
      if (check.timeout) this->finish(Status::timeout, observer);
    } else {
      std::optional<Guard> first;
      double first_tau = 0.0;
      for (const GuardRule& r : kGuardRules) {
        if (!check.fired[static_cast<std::size_t>(r.guard)]) continue;
        const double tau = settings.locate_events ? locate(r.guard, end, e) : settings.dt;
        if (!first || tau < first_tau) {
          first = r.guard;
          first_tau = tau;
        }
      }
      Evaluation<> at_event;
      flow.s = advance(first_tau, at_event);
      flow.t += first_tau;
      if constexpr (kTangent) {
        tangent_.accept();
        tangent_.cross(guard_gradient(*first, flow.s, at_event, this->mode_, settings.touchdown_angle),
                       at_event.derivative);
      }
      this->apply(*first, observer);
    }
    if constexpr (requires { observer.on_step(*this); }) observer.on_step(*this);
  }

 private:
  /// The state after an RK4 step of length h [s] from the flow's, and its evaluation in `at_end`;
  /// with a tangent, the tangent's too, pending until accepted (the tangent evaluates the end
  /// itself, to keep its legs' terms for the next step).
  State<> advance(double h, Evaluation<>& at_end) {
    if constexpr (kTangent) {
      return tangent_.step(this->flow_.s, this->flow_.f, h, this->mode_, this->clipping_, at_end);
    } else {
      const State<> end = rk4_step([this](const State<>& s) { return this->evaluate(s).derivative; },
                                   this->flow_.s, this->flow_.f, h);
      at_end = this->evaluate(end);
      return end;
    }
  }

  /// After the reset of a transition: the tangent's contacts follow (the new toe's position).
  void on_reset(const GuardRule& r) {
    if constexpr (kTangent) tangent_.reset(r, this->settings_);
  }

  /// After a flight segment of tau [s] to the event of guard g, with `e` the flight's evaluation
  /// there: the tangent through the exact ballistic flow, then onto the guard's surface.
  void on_flight(double tau, Guard g, const Evaluation<>& e) {
    if constexpr (kTangent) {
      tangent_.fly(tau);
      tangent_.cross(guard_gradient(g, this->flow_.s, e, this->mode_, this->settings_.touchdown_angle),
                     e.derivative);
    }
  }

  /// Time of g's zero after the step's start, on the step's cubic Hermite interpolant.
  double locate(Guard g, const State<>& end, const Evaluation<>& e) const {
    const Flow<>& flow = this->flow_;
    const HermiteStep step{flow.s, flow.f, end, e.derivative, this->settings_.dt};
    const auto along = [&](double tau) { return slipwalk::guard_value(g, step.at(tau), this->mode_); };
    const double start_value = slipwalk::guard_value(g, flow.s, this->mode_);
    return find_crossing(along, 0.0, start_value, this->settings_.dt, this->guard_value(g, end, e));
  }

  Tangent tangent_;
  std::int64_t rk4_steps_ = 0;
};

/// The plain walker: its state alone.
using Walker = BasicWalker<NoTangent>;

/// Makes RK4 walkers, for the scan driver and the stride map. Another integrator's factory (the
/// CVODE cross-check) returns its own walker type with the same interface: run(observer), run(),
/// status(), strides(), steps(), time(), max_energy_error(), integration_steps(). Its category
/// lets the lockstep lanes run its walkers (walker_category.hpp).
struct Rk4Walkers {
  using category = lockstep_walkers_tag;

  Walker operator()(const WalkSettings& settings, double energy, VloState start) const {
    return Walker(settings, energy, start);
  }
};

} // namespace slipwalk
