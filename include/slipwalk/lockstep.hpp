#pragma once
/// \file
/// Many walkers advanced in lockstep: one RK4 step for all of them at a time, each in a SIMD
/// lane with its own phase, toes, model and time.
///
/// One walker's step is a chain of dependent square roots and divisions, so a single trajectory
/// leaves the floating-point units mostly waiting. Lanes are independent trajectories that fill
/// them. A step without an event, by far the most common, is done here for all lanes together:
/// the RK4 step, the guards at its end and the bookkeeping of an accepted step, all by the
/// templates of model.hpp and guards.hpp that the single walker runs too (the guards by
/// step_end_fires, which derives from the same table only whether some guard fired, with few
/// of the mask instructions that would otherwise bound the step). Such steps follow each
/// other in one tight loop with the lanes' flow in local variables, left only where some lane's
/// step has an event: the guards are then off the chain of dependent square roots and divisions
/// that bounds a step, and the processor overlaps them with the next step. A lane whose step
/// contains an event (or reaches the timeout) is handed back to its walker's own finish_step,
/// which locates and applies it exactly as in a single run; the other lanes are unaffected. A
/// walker that takes off into flight flies it on its own before it is loaded again.
/// The lanes hold each walker's Mode and Flow (guards.hpp), taken from the walker and given back
/// through them; a walker with a tangent (variational.hpp) hands over its TangentFlow too, and
/// the tangent steps in the lanes with the state. Every lane performs the IEEE operations of the
/// single walker in the same order, so a walker's results are bit-identical whichever way it is
/// run: the tests check that.
///
/// (Eigen's arrays are not usable for the packs: with AVX-512, Eigen 3.4 computes a double sqrt
/// from an approximate reciprocal unless EIGEN_FAST_MATH is off, and then one lane at a time.)
#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <utility>

#include <slipwalk/detail/lanes.hpp>
#include <slipwalk/guards.hpp>
#include <slipwalk/rk4.hpp>
#include <slipwalk/walker.hpp>

namespace slipwalk {

namespace detail {

template <class T>
void set_lane(State<T>& s, int i, const State<>& v) {
  set_lane(s.x, i, v.x);
  set_lane(s.y, i, v.y);
  set_lane(s.vx, i, v.vx);
  set_lane(s.vy, i, v.vy);
}

template <class T>
State<> lane(const State<T>& s, int i) {
  return {lane(s.x, i), lane(s.y, i), lane(s.vx, i), lane(s.vy, i)};
}

} // namespace detail

/// What a batch's lanes did: `pack_steps` steps of all L lanes, of which `lane_steps` lane-steps
/// advanced a walker (the rest were idle lanes, or steps that an event in their lane replaced).
struct LaneUse {
  std::int64_t pack_steps = 0;
  std::int64_t lane_steps = 0;
};

/// Runs jobs, each a struct with a `walker` (a BasicWalker: Walker, or one with a tangent) and an
/// `observer` for it, L lanes at a time. Walkers may differ in their model, angle, energy and
/// start; they must share the rules, dt, max_stride_time and locate_events (a scan's runs of one
/// kind do), and a tangent's parameters. Their observers must not have on_step (lanes take most
/// steps without their walker). A walker's tangent steps in its lane with the state.
template <int L, class Job>
class Lockstep {
 public:
  using Pack = typename detail::Lanes<L>::Pack;
  using Mask = typename detail::Lanes<L>::Mask;
  using Tangent = typename decltype(std::declval<Job&>().walker)::TangentType;
  static constexpr bool kTangent = Tangent::columns > 0;

  /// Takes jobs from `source(std::optional<Job>&)`, which emplaces one and returns true or
  /// returns false when it has none (idle lanes ask again after each event), runs each to its
  /// end and passes it to `sink(Job&)`; returns once every lane is idle.
  template <class Source, class Sink>
  static LaneUse run(Source&& source, Sink&& sink) {
    Lockstep batch;
    for (int lane = 0; lane < L; ++lane) batch.refill(lane, source, sink);
    while (detail::any_of(batch.active_)) batch.advance(source, sink);
    return batch.use_;
  }

 private:
  // Idle lanes compute on a harmless state and model, so no NaN or infinity is ever formed.
  Lockstep() {
    const Mode<> idle_mode{{0.0, 0.0, false}, false, true, 0.0, 1.0, 0.0, model_constants(ModelParameters{})};
    const Flow<> idle_flow{0.0, {0.0, 0.9, 1.0, 0.0}, {1.0, 0.0, 0.0, 0.0}, false, 0.0};
    for (int lane = 0; lane < L; ++lane) set(lane, idle_mode, idle_flow);
  }

  void set(int lane, const Mode<>& m, const Flow<>& f) {
    using detail::set_lane;
    set_lane(mode_.contacts.lead_toe, lane, m.contacts.lead_toe);
    set_lane(mode_.contacts.trail_toe, lane, m.contacts.trail_toe);
    set_lane(mode_.contacts.double_support, lane, m.contacts.double_support);
    set_lane(mode_.before_vlo, lane, m.before_vlo);
    set_lane(mode_.after_vlo, lane, m.after_vlo);
    set_lane(mode_.touchdown_height, lane, m.touchdown_height);
    set_lane(mode_.energy, lane, m.energy);
    set_lane(mode_.last_vlo_time, lane, m.last_vlo_time);
    set_lane(mode_.model.mass, lane, m.model.mass);
    set_lane(mode_.model.rest_length, lane, m.model.rest_length);
    set_lane(mode_.model.stiffness, lane, m.model.stiffness);
    set_lane(mode_.model.stiffness_per_mass, lane, m.model.stiffness_per_mass);
    set_lane(mode_.model.gravity, lane, m.model.gravity);
    set_lane(flow_.t, lane, f.t);
    set_lane(flow_.s, lane, f.s);
    set_lane(flow_.f, lane, f.f);
    set_lane(flow_.armed, lane, f.armed);
    set_lane(flow_.max_energy_drift, lane, f.max_energy_drift);
  }

  Flow<> flow_of(int i) const {
    using detail::lane;
    return {lane(flow_.t, i), lane(flow_.s, i), lane(flow_.f, i), lane(flow_.armed, i),
            lane(flow_.max_energy_drift, i)};
  }

  /// Takes lane `lane`'s walker into the lane; the first one fixes what all lanes share.
  void load(int lane) {
    const auto& w = jobs_[lane]->walker;
    const WalkSettings& s = w.settings();
    if (!configured_) {
      shared_ = s;
      clipping_ = w.clipping();
      if constexpr (kTangent) tangent_ = TangentLanes(w.tangent().parameters());
      configured_ = true;
    } else if (s.rules != shared_.rules || s.dt != shared_.dt ||
               s.max_stride_time != shared_.max_stride_time || s.locate_events != shared_.locate_events) {
      throw std::logic_error(
          "Lockstep: walkers of one batch must share rules, dt, max_stride_time and "
          "locate_events");
    }
    if constexpr (kTangent) {
      if (w.tangent().parameters() != tangent_.parameters())
        throw std::logic_error("Lockstep: tangents of one batch must share their parameters");
      tangent_.set_lane(lane, w.tangent().flow());
    }
    set(lane, w.mode(), w.flow());
    detail::set_lane(active_, lane, true);
    detail::set_lane(steps_, lane, 0.0);
  }

  /// Gives lane `lane`'s flow back to its walker.
  void store(int lane) {
    const auto steps = static_cast<std::int64_t>(detail::lane(steps_, lane));
    jobs_[lane]->walker.resume(flow_of(lane), steps, tangent_.lane(lane));
    use_.lane_steps += steps;
    detail::set_lane(steps_, lane, 0.0);
  }

  /// A walker in flight flies on its own until it lands: flight is solved exactly, not stepped,
  /// so a lane has nothing to do for it.
  static void land(Job& job) {
    while (job.walker.status() == Status::running && job.walker.in_flight()) job.walker.step(job.observer);
  }

  template <class Source, class Sink>
  void refill(int lane, Source& source, Sink& sink) {
    detail::set_lane(active_, lane, false);
    while (source(jobs_[lane])) {
      Job& job = *jobs_[lane];
      job.walker.start(job.observer);
      land(job);
      if (job.walker.status() == Status::running) return load(lane);
      sink(job);
    }
    jobs_[lane].reset();
  }

  /// Steps all lanes until some lane's step has an event (or reaches the timeout), then hands
  /// those lanes to their walkers; the others take that step as well.
  template <class Source, class Sink>
  void advance(Source& source, Sink& sink) {
    const double dt = shared_.dt;
    const Rules rules = shared_.rules;
    const double max_stride_time = shared_.max_stride_time;
    const Clipping clipping = clipping_;
    const Mask active = active_;
    const Mode<Pack, Mask> mode = mode_;
    Flow<Pack, Mask> flow = flow_;
    Pack steps = steps_;
    std::int64_t pack_steps = 0;
    const auto derivative = [&](const State<Pack>& s) SLIPWALK_INLINE_LAMBDA {
      return evaluate(s, mode.contacts, mode.model, clipping).derivative;
    };
    // The step that some lane hands over. Each step's values are the loop body's own and are
    // copied here only at the break: with the loop writing these, GCC kept them in memory, and
    // every step's chain of dependent operations ran through stores and reloads.
    State<Pack> end;
    Evaluation<Pack> e;
    StepFires<Mask> check;
    Mask handover;
    for (;;) {
      State<Pack> step_end;
      Evaluation<Pack> step_e;
      if constexpr (kTangent) {
        step_end = tangent_.step(flow.s, flow.f, dt, mode, clipping, step_e);
      } else {
        step_end = rk4_step(derivative, flow.s, flow.f, dt);
        step_e = evaluate(step_end, mode.contacts, mode.model, clipping);
      }
      const StepFires<Mask> step_check =
          step_end_fires(flow, mode, step_end, step_e, rules, dt, max_stride_time);
      const Mask step_handover = active && (step_check.any || step_check.timeout);
      ++pack_steps;
      if (detail::any_of(step_handover)) {
        end = step_end;
        e = step_e;
        check = step_check;
        handover = step_handover;
        break;
      }
      // No lane hands over: every active lane accepts, by a mask known before the step, so the
      // next step does not wait for this one's guards.
      accept_step(flow, mode, step_end, step_e, active, step_check.armed, dt);
      if constexpr (kTangent) tangent_.accept();
      steps = detail::select(active, steps + 1.0, steps);
    }
    const Mask accept = active && !handover;
    accept_step(flow, mode, end, e, accept, check.armed, dt);
    flow_ = flow;
    steps_ = detail::select(accept, steps + 1.0, steps);
    use_.pack_steps += pack_steps;

    // The lanes that hand over give their walkers the flow before the step (and the tangent with
    // the step's pending end), then the others' tangents take the step; loading a lane after
    // that overwrites it.
    for (int lane = 0; lane < L; ++lane) {
      if (detail::lane(handover, lane)) store(lane);
    }
    if constexpr (kTangent) tangent_.accept();
    for (int lane = 0; lane < L; ++lane) {
      if (!detail::lane(handover, lane)) continue;
      Job& job = *jobs_[lane];
      const Evaluation<> lane_e{detail::lane(e.derivative, lane), detail::lane(e.lead_length, lane),
                                detail::lane(e.trail_length, lane)};
      job.walker.finish_step(detail::lane(end, lane), lane_e, job.observer);
      land(job);
      if (job.walker.status() == Status::running) {
        load(lane);
      } else {
        sink(job);
        refill(lane, source, sink);
      }
    }
    // A source may have work again that it had not when a lane went idle (a job that follows
    // from another's result): idle lanes ask again.
    if (!detail::all_of(active_)) {
      for (int lane = 0; lane < L; ++lane) {
        if (!detail::lane(active_, lane)) refill(lane, source, sink);
      }
    }
  }

  std::array<std::optional<Job>, L> jobs_;
  WalkSettings shared_; ///< the rules, dt, max_stride_time and locate_events of every lane
  Clipping clipping_{false, false};
  bool configured_ = false;
  // Value-initialized: a mask's storage may hold more bits than lanes (AVX-512's 8-bit masks for
  // 4 lanes), which its operations expect to be zero, and lane-by-lane assignment never sets.
  Mode<Pack, Mask> mode_{};
  Flow<Pack, Mask> flow_{};
  Mask active_{};
  Pack steps_{}; ///< each lane's steps since its walker last had its flow (exact in a double)
  using TangentLanes = typename Tangent::template OfLanes<Pack>;
  TangentLanes tangent_{}; ///< the lanes' tangents (none for walkers without)
  LaneUse use_;
};

} // namespace slipwalk
