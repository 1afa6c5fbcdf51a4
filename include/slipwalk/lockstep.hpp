#pragma once
/// \file
/// Many walkers advanced in lockstep: one RK4 step for all of them at a time, each in a SIMD
/// lane with its own phase, toes and time.
///
/// One walker's step is a chain of dependent square roots and divisions, so a single trajectory
/// leaves the floating-point units mostly waiting. Lanes are independent trajectories that fill
/// them. A step without an event, by far the most common, is done here for all lanes together:
/// the RK4 step, the guards at its end, and the bookkeeping of an accepted step. A lane whose
/// step contains an event (or reaches the timeout) is handed to its walker's own finish_step,
/// which locates and applies it exactly as in a single run; the other lanes are unaffected.
/// Every lane performs the IEEE operations of Walker in the same order (generic leg_pull and
/// rk4_step, and the sums below written to match Walker::evaluate and Walker::total_energy), so
/// a walker's results are bit-identical whichever way it is run: the tests check that.
///
/// Packs are std::experimental::simd (libstdc++): its sqrt and division are the correctly
/// rounded vector instructions. (Eigen's arrays are not usable here: with AVX-512, Eigen 3.4
/// computes a double sqrt from an approximate reciprocal unless EIGEN_FAST_MATH is off, and then
/// one lane at a time.)
#include <array>
#include <cstdint>
#include <experimental/simd>
#include <optional>

#include <slipwalk/rk4.hpp>
#include <slipwalk/walker.hpp>

namespace slipwalk {

/// Runs jobs, each a struct with a `Walker walker` and an `observer` for it, L lanes at a time.
/// All walkers must share the model, rules, dt and max_stride_time (a scan's runs of one kind
/// do); their observers must not have on_step (lanes take most steps without their walker).
template <int L, class Job>
class Lockstep {
 public:
  using Pack = std::experimental::fixed_size_simd<double, L>;
  using Mask = std::experimental::fixed_size_simd_mask<double, L>;

  /// Takes jobs from `source(std::optional<Job>&)`, which emplaces one and returns true or
  /// returns false when there are no more, runs each to its end and passes it to `sink(Job&)`.
  template <class Source, class Sink>
  static void run(Source&& source, Sink&& sink) {
    Lockstep batch;
    for (int lane = 0; lane < L; ++lane) batch.refill(lane, source, sink);
    while (std::experimental::any_of(batch.active_)) batch.step(source, sink);
  }

 private:
  struct Evaluation {
    State<Pack> derivative;
    Pack lead_length;
    Pack trail_length;
  };

  // Idle lanes compute on a harmless state, so no NaN or infinity is ever formed there.
  Lockstep()
      : s_{Pack(0.0), Pack(0.9), Pack(1.0), Pack(0.0)},
        f_{Pack(1.0), Pack(0.0), Pack(0.0), Pack(0.0)},
        t_(0.0),
        last_vlo_time_(0.0),
        max_error_(0.0),
        lead_(0.0),
        trail_(0.0),
        phase_(0.0),
        height_(0.0),
        energy_(1.0),
        double_(false),
        armed_(false),
        active_(false) {
    steps_.fill(0);
  }

  SLIPWALK_INLINE static Pack select(const Mask& m, const Pack& a, const Pack& b) {
    Pack r = b;
    where(m, r) = a;
    return r;
  }

  // Lane bookkeeping: the pack holds t, state, derivative, armed, error and the step count
  // between events; toes, phase and counts change only at events, in the walker.
  void load(int lane) {
    const Walker& w = jobs_[lane]->walker;
    if (!configured_) configure(w);
    t_[lane] = w.t_;
    s_.x[lane] = w.s_.x;
    s_.y[lane] = w.s_.y;
    s_.vx[lane] = w.s_.vx;
    s_.vy[lane] = w.s_.vy;
    f_.x[lane] = w.f_.x;
    f_.y[lane] = w.f_.y;
    f_.vx[lane] = w.f_.vx;
    f_.vy[lane] = w.f_.vy;
    lead_[lane] = w.lead_toe_;
    trail_[lane] = w.trail_toe_;
    phase_[lane] = static_cast<double>(w.phase_);
    double_[lane] = w.phase_ == Phase::double_support;
    armed_[lane] = w.armed_;
    height_[lane] = w.touchdown_height_;
    energy_[lane] = w.energy_;
    last_vlo_time_[lane] = w.last_vlo_time_;
    max_error_[lane] = w.max_energy_error_;
    steps_[lane] = 0;
    active_[lane] = true;
  }

  void store(int lane) {
    Walker& w = jobs_[lane]->walker;
    w.t_ = t_[lane];
    w.s_ = {s_.x[lane], s_.y[lane], s_.vx[lane], s_.vy[lane]};
    w.f_ = {f_.x[lane], f_.y[lane], f_.vx[lane], f_.vy[lane]};
    w.armed_ = armed_[lane];
    w.max_energy_error_ = max_error_[lane];
    w.rk4_steps_ += steps_[lane];
    steps_[lane] = 0;
  }

  void configure(const Walker& w) {
    settings_ = w.settings_;
    configured_ = true;
  }

  template <class Source, class Sink>
  void refill(int lane, Source& source, Sink& sink) {
    active_[lane] = false;
    while (source(jobs_[lane])) {
      Job& job = *jobs_[lane];
      job.walker.start(job.observer);
      if (job.walker.status() == Status::running) return load(lane);
      sink(job);
    }
    jobs_[lane].reset();
  }

  SLIPWALK_INLINE Evaluation evaluate(const State<Pack>& s) const {
    const LegConstants legs(settings_.model);
    // The clipping of Walker::evaluate: legs whose unloading is a located event go unclipped.
    const bool unlocated = !settings_.locate_events;
    const LegPull<Pack> lead = leg_pull(s, lead_, legs, settings_.rules == Rules::seed || unlocated);
    // Most steps find every lane in single support: the trailing leg's sqrt and division, half
    // the step's cost, are then skipped (adding the zero the lanes in single support add).
    if (std::experimental::none_of(double_)) {
      return {{s.vx, s.vy, lead.ax + Pack(0.0), lead.ay + Pack(0.0) - legs.gravity}, lead.length, Pack(0.0)};
    }
    const LegPull<Pack> trail = leg_pull(s, trail_, legs, unlocated);
    return {{s.vx, s.vy, lead.ax + select(double_, trail.ax, Pack(0.0)),
             lead.ay + select(double_, trail.ay, Pack(0.0)) - legs.gravity},
            lead.length,
            trail.length};
  }

  SLIPWALK_INLINE Pack spring_energy(const Pack& length) const {
    const ModelParameters& p = settings_.model;
    const Pack compression = p.leg_length - length;
    return select(compression > 0.0, 0.5 * p.stiffness * compression * compression, Pack(0.0));
  }

  template <class Source, class Sink>
  void step(Source& source, Sink& sink) {
    const ModelParameters& p = settings_.model;
    const double l0 = p.leg_length;
    const double dt = settings_.dt;
    const auto derivative = [this](const State<Pack>& s) { return evaluate(s).derivative; };
    const State<Pack> end = rk4_step(derivative, s_, f_, dt);
    const Evaluation e = evaluate(end);

    // The guards of Walker::finish_step, for all lanes: the phase's transition guard, armed,
    // and the failure levels.
    const Pack before_vlo = static_cast<double>(Phase::single_before_vlo);
    const Pack after_vlo = static_cast<double>(Phase::single_after_vlo);
    const Pack transition = select(phase_ == before_vlo, lead_ - end.x,
                                   select(phase_ == after_vlo, end.y - height_, l0 - e.trail_length));
    Mask failed = end.vx < 0.0 || end.y < 0.0 || (l0 - end.y) < 0.0 || (double_ && (lead_ - end.x) < 0.0);
    if (settings_.rules == Rules::physical) failed = failed || (l0 - e.lead_length) < 0.0;
    const Pack t_end = t_ + dt;
    const Mask timeout = (t_end - last_vlo_time_) > settings_.max_stride_time;
    const Mask handover = active_ && ((armed_ && transition <= 0.0) || failed || timeout);
    const Mask accept = active_ && !handover;

    // Accepted steps, as Walker::finish_step accepts one.
    const Pack kinetic = 0.5 * p.mass * (end.vx * end.vx + end.vy * end.vy);
    const Pack energy = kinetic + p.mass * p.gravity * end.y + spring_energy(e.lead_length) +
                        select(double_, spring_energy(e.trail_length), Pack(0.0));
    const Pack error = abs(energy - energy_) / abs(energy_);
    where(accept && error > max_error_, max_error_) = error;
    armed_ = armed_ || (accept && transition > 0.0);
    where(accept, t_) = t_end;
    where(accept, s_.x) = end.x;
    where(accept, s_.y) = end.y;
    where(accept, s_.vx) = end.vx;
    where(accept, s_.vy) = end.vy;
    where(accept, f_.x) = e.derivative.x;
    where(accept, f_.y) = e.derivative.y;
    where(accept, f_.vx) = e.derivative.vx;
    where(accept, f_.vy) = e.derivative.vy;
    for (int lane = 0; lane < L; ++lane) steps_[lane] += accept[lane] ? 1 : 0;

    if (std::experimental::none_of(handover)) return;
    for (int lane = 0; lane < L; ++lane) {
      if (!handover[lane]) continue;
      store(lane);
      Job& job = *jobs_[lane];
      const slipwalk::Evaluation lane_e{
          {e.derivative.x[lane], e.derivative.y[lane], e.derivative.vx[lane], e.derivative.vy[lane]},
          e.lead_length[lane],
          e.trail_length[lane]};
      job.walker.finish_step({end.x[lane], end.y[lane], end.vx[lane], end.vy[lane]}, lane_e, job.observer);
      if (job.walker.status() == Status::running) {
        load(lane);
      } else {
        sink(job);
        refill(lane, source, sink);
      }
    }
  }

  std::array<std::optional<Job>, L> jobs_;
  WalkSettings settings_;
  bool configured_ = false;
  State<Pack> s_;
  State<Pack> f_;
  Pack t_, last_vlo_time_, max_error_, lead_, trail_, phase_, height_, energy_;
  Mask double_, armed_, active_;
  std::array<std::int64_t, L> steps_;
};

} // namespace slipwalk
