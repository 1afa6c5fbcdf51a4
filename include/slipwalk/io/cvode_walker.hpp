#pragma once
/// \file
/// The walker integrated by SUNDIALS CVODE, for a cross-check of the RK4 walker: an independent
/// adaptive integrator (variable-order Adams-Moulton with fixed-point iteration; the problem is
/// not stiff) with its own root finding, under the same phase machine (PhaseMachine in
/// phase_machine.hpp), so the phases, guards, resets, failures and goal are the RK4 walker's own.
///
/// CVODE watches the active guards of the current phase as root functions, each reported only
/// where it decreases through zero: the guards are positive before their events. A failure
/// guard is never negative at a phase's start (the entry check ends the run first), so it is
/// reported where it crosses zero; a transition guard that starts a phase negative must rise
/// above zero before it can fall through it, which is the RK4 walker's arming; and CVODE leaves
/// a root function that is exactly zero at the start alone until it moves away from zero,
/// which is the half-open trigger. At a root, PhaseMachine applies the reset, and CVODE starts
/// afresh from the new state (CVodeReInit), as the phase's right-hand side is another one.
///
/// The walker ignores `dt` and `locate_events` of its settings: CVODE chooses its steps and
/// always locates its roots. A timeout is judged at CVODE's step ends, as RK4's at its own. Not
/// copyable or movable: CVODE keeps a pointer to it. It uses the SUNDIALS context of the thread
/// that runs it (one per thread), so it must be run on one thread, as the scan does.
#include <cstdint>
#include <memory>

#include <slipwalk/parameters.hpp>
#include <slipwalk/phase_machine.hpp>

namespace slipwalk {

/// CVODE's settings. Each step's local error estimate stays below
/// relative_tolerance |y_i| + absolute_tolerance in every component i of (x, y, vx, vy).
struct CvodeOptions {
  double relative_tolerance = info(Parameter::rtol).default_value; ///< rtol
  double absolute_tolerance = info(Parameter::atol).default_value; ///< atol [m, m/s]
  /// Largest step [s], 0 for none. CVODE samples the right-hand side and the guards' signs at
  /// its steps only. In a seed-rule flight the solution is a parabola, the error estimate
  /// vanishes and the steps grow until one crosses a whole stance (the clipped leg's force is
  /// never sampled): 10 ms, a few percent of a stance, prevents that. A guard that dips below
  /// zero and back within one step (a grazing event) still goes unseen; capped at RK4's dt,
  /// CVODE sees what RK4 sees.
  double max_step = 0.01;
};

namespace detail {
class CvodeIntegrator; // the SUNDIALS objects, in cvode_walker.cpp
}

class CvodeWalker : public PhaseMachine<CvodeWalker> {
 public:
  /// Preconditions: settings validated as for Walker, options valid (see integrators.hpp).
  CvodeWalker(const WalkSettings& settings, double energy, VloState start, CvodeOptions options = {});
  ~CvodeWalker();
  CvodeWalker(const CvodeWalker&) = delete;
  CvodeWalker& operator=(const CvodeWalker&) = delete;

  /// One CVODE step, cut short at the first root in it; in flight, the segment to the flight's
  /// next event, solved exactly as for RK4 (PhaseMachine::fly), and CVODE starts afresh where
  /// the flight lands. Does nothing once the run has ended.
  template <class Observer>
  void step(Observer& observer) {
    start(observer);
    if (status_ != Status::running) return;
    if (in_flight()) {
      fly(observer);
      if (status_ == Status::running && !in_flight()) restart();
    } else {
      if (!cvode_) restart(); // the first step of a run, begun here or by run()
      const Advance a = advance();
      flow_.t = a.t;
      flow_.s = a.state;
      switch (a.kind) {
      case Advance::Kind::step:
        track_energy(evaluate(flow_.s));
        if (timed_out()) finish(Status::timeout, observer);
        break;
      case Advance::Kind::root:
        apply(a.guard, observer);
        if (status_ == Status::running && !in_flight()) restart();
        break;
      case Advance::Kind::failure: finish(Status::integration_failed, observer); break;
      }
    }
    if constexpr (requires { observer.on_step(*this); }) observer.on_step(*this);
  }

  /// CVODE's internal steps, including those whose end lay past a root.
  std::int64_t integration_steps() const;
  /// CVODE's return flag when the run ended in `integration_failed` (CVodeGetReturnFlagName
  /// names it), else 0.
  int cvode_flag() const { return cvode_flag_; }

 private:
  /// What one CVODE step gave: a step end, a root of the guard `guard`, or a failure (where
  /// t and state are where CVODE stopped).
  struct Advance {
    enum class Kind { step, root, failure } kind;
    double t;
    State<> state;
    Guard guard;
  };

  /// (Re)starts CVODE at the current time and state, with the current phase's guards.
  void restart();
  Advance advance();

  CvodeOptions options_;
  std::unique_ptr<detail::CvodeIntegrator> cvode_; ///< made at the first restart
  int cvode_flag_ = 0;
};

/// Makes the CVODE walkers of a scan (see Rk4Walkers in scan.hpp); safe to call from several
/// threads at once.
struct CvodeWalkers {
  CvodeOptions options;

  CvodeWalker operator()(const WalkSettings& settings, double energy, VloState start) const {
    return CvodeWalker(settings, energy, start, options);
  }
};

} // namespace slipwalk
