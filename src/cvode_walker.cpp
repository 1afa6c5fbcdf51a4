#include <slipwalk/io/cvode_walker.hpp>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <new>
#include <stdexcept>
#include <string>
#include <tuple>

namespace slipwalk {
namespace detail {
namespace {

/// The SUNDIALS context of this thread. A context serves one thread at a time; the walkers a
/// thread runs one after another share it, and it lives as long as the thread.
class ThreadContext {
 public:
  ThreadContext() {
    if (SUNContext_Create(nullptr, &context_) != 0) throw std::bad_alloc();
  }
  ~ThreadContext() { SUNContext_Free(&context_); }
  ThreadContext(const ThreadContext&) = delete;
  ThreadContext& operator=(const ThreadContext&) = delete;
  SUNContext get() const { return context_; }

 private:
  SUNContext context_ = nullptr;
};

SUNContext thread_context() {
  thread_local ThreadContext context;
  return context.get();
}

/// Setting CVODE up fails only on a programming error or when memory runs out: an exception.
void check(int flag, const char* call) {
  if (flag < 0) {
    throw std::runtime_error(std::string("CVODE: ") + call + " failed: " + CVodeGetReturnFlagName(flag));
  }
}

/// CVODE's failures while integrating reach the walker as return flags, which become its
/// status; CVODE's own messages on stderr would only repeat them, from every thread.
void ignore_message(int, const char*, const char*, char*, void*) {}

State<> to_state(N_Vector v) {
  const sunrealtype* p = N_VGetArrayPointer(v);
  return {p[0], p[1], p[2], p[3]};
}

void store(const State<>& s, N_Vector v) {
  sunrealtype* p = N_VGetArrayPointer(v);
  p[0] = s.x;
  p[1] = s.y;
  p[2] = s.vx;
  p[3] = s.vy;
}

/// CVODE watches as many root functions as a phase can have guards; those beyond the current
/// phase's count stay at +1, which never crosses zero.
constexpr int kRootFunctions = std::tuple_size_v<decltype(ActiveGuards::guards)>;

int right_hand_side(sunrealtype, N_Vector y, N_Vector derivative, void* walker) {
  store(static_cast<const CvodeWalker*>(walker)->evaluate(to_state(y)).derivative, derivative);
  return 0;
}

int guard_values(sunrealtype, N_Vector y, sunrealtype* g, void* walker) {
  const auto& w = *static_cast<const CvodeWalker*>(walker);
  const State<> s = to_state(y);
  const Evaluation<> e = w.evaluate(s);
  const ActiveGuards active = w.active_guards();
  for (int i = 0; i < kRootFunctions; ++i)
    g[i] = i < active.count ? w.guard_value(active.guards[i], s, e) : 1.0;
  return 0;
}

} // namespace

/// One CVODE integrator with its state vector and nonlinear solver.
class CvodeIntegrator {
  /// The SUNDIALS objects, freed even when the constructor below throws half-way.
  struct Objects {
    N_Vector y = nullptr;
    void* memory = nullptr;
    SUNNonlinearSolver solver = nullptr;
    Objects() = default;
    Objects(const Objects&) = delete;
    Objects& operator=(const Objects&) = delete;
    ~Objects() {
      CVodeFree(&memory);
      if (solver != nullptr) SUNNonlinSolFree(solver);
      if (y != nullptr) N_VDestroy(y);
    }
  };

 public:
  CvodeIntegrator(const CvodeWalker& walker, const CvodeOptions& options, double t, const State<>& s) {
    const SUNContext context = thread_context();
    sundials_.y = N_VNew_Serial(4, context);
    sundials_.memory = CVodeCreate(CV_ADAMS, context);
    if (sundials_.y == nullptr || sundials_.memory == nullptr) throw std::bad_alloc();
    check(CVodeSetErrHandlerFn(sundials_.memory, ignore_message, nullptr), "CVodeSetErrHandlerFn");
    store(s, sundials_.y);
    check(CVodeInit(sundials_.memory, right_hand_side, t, sundials_.y), "CVodeInit");
    check(CVodeSStolerances(sundials_.memory, options.relative_tolerance, options.absolute_tolerance),
          "CVodeSStolerances");
    if (options.max_step > 0.0) check(CVodeSetMaxStep(sundials_.memory, options.max_step), "CVodeSetMaxStep");
    // Functional (fixed-point) iteration: no Jacobian, right for a non-stiff problem.
    sundials_.solver = SUNNonlinSol_FixedPoint(sundials_.y, 0, context);
    if (sundials_.solver == nullptr) throw std::bad_alloc();
    check(CVodeSetNonlinearSolver(sundials_.memory, sundials_.solver), "CVodeSetNonlinearSolver");
    // CVODE passes the walker back to the callbacks, which only read it.
    check(CVodeSetUserData(sundials_.memory, const_cast<CvodeWalker*>(&walker)), "CVodeSetUserData");
    check(CVodeRootInit(sundials_.memory, kRootFunctions, guard_values), "CVodeRootInit");
    int decreasing[kRootFunctions];
    for (int& d : decreasing) d = -1; // every guard is positive before its event
    check(CVodeSetRootDirection(sundials_.memory, decreasing), "CVodeSetRootDirection");
    // A guard that is zero at a phase's start (the half-open trigger) is expected, not a warning.
    check(CVodeSetNoInactiveRootWarn(sundials_.memory), "CVodeSetNoInactiveRootWarn");
  }

  /// Starts afresh at (t, s): a new phase has a new right-hand side and new guards.
  void restart(double t, const State<>& s) {
    earlier_steps_ = steps();
    store(s, sundials_.y);
    check(CVodeReInit(sundials_.memory, t, sundials_.y), "CVodeReInit");
  }

  /// One internal step towards `tout`; returns CVODE's flag and where it stopped.
  int step(double tout, double& t, State<>& s) {
    sunrealtype reached = 0.0;
    const int flag = CVode(sundials_.memory, tout, sundials_.y, &reached, CV_ONE_STEP);
    t = reached;
    s = to_state(sundials_.y);
    return flag;
  }

  /// The first root function that CVODE's last root return reported.
  int first_root() const {
    int found[kRootFunctions] = {};
    check(CVodeGetRootInfo(sundials_.memory, found), "CVodeGetRootInfo");
    for (int i = 0; i < kRootFunctions; ++i) {
      if (found[i] != 0) return i;
    }
    throw std::logic_error("CVODE: a root return with no root");
  }

  std::int64_t steps() const {
    long count = 0;
    check(CVodeGetNumSteps(sundials_.memory, &count), "CVodeGetNumSteps");
    return earlier_steps_ + count;
  }

 private:
  Objects sundials_;
  std::int64_t earlier_steps_ = 0; ///< before the last restart
};

} // namespace detail

namespace {

WalkSettings located(WalkSettings settings) {
  settings.locate_events = true; // CVODE always locates its roots; the legs are clipped as then
  return settings;
}

} // namespace

CvodeWalker::CvodeWalker(const WalkSettings& settings, double energy, VloState start, CvodeOptions options)
    : PhaseMachine(located(settings), energy, start), options_(options) {}

CvodeWalker::~CvodeWalker() = default;

std::int64_t CvodeWalker::integration_steps() const { return cvode_ ? cvode_->steps() : 0; }

void CvodeWalker::restart() {
  if (cvode_) {
    cvode_->restart(flow_.t, flow_.s);
  } else {
    cvode_ = std::make_unique<detail::CvodeIntegrator>(*this, options_, flow_.t, flow_.s);
  }
}

CvodeWalker::Advance CvodeWalker::advance() {
  Advance a{Advance::Kind::step, flow_.t, flow_.s, Guard::vlo};
  // In one-step mode CVODE takes `tout` only for the direction and scale of its first step.
  const int flag = cvode_->step(flow_.t + settings_.max_stride_time, a.t, a.state);
  if (flag == CV_ROOT_RETURN) {
    a.kind = Advance::Kind::root;
    a.guard = active_guards().guards[cvode_->first_root()];
  } else if (flag < 0) {
    a.kind = Advance::Kind::failure;
    cvode_flag_ = flag;
  }
  return a;
}

} // namespace slipwalk
