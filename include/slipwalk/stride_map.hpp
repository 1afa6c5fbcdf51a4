#pragma once
/// \file
/// The stride map and its fixed points: periodic gaits and their stability.
///
/// At fixed energy E, touchdown angle alpha and model parameters, a single-support VLO is fixed
/// by z = (y, vy): x is the stance toe's and vx follows from the energy. The stride map P takes
/// z to the next VLO's. A fixed point z* = P(z*) is a periodic gait; it is stable where both
/// eigenvalues of the 2x2 Jacobian dP/dz at z* lie inside the unit circle. The seed's map
/// covers two strides: its eigenvalues are the squares of these.
///
/// The Jacobian is the real derivative of the map (the seed's Eq. 10 is not): central
/// differences of P with a step `h` chosen for the integrator's accuracy (Newton's), and at the
/// fixed point Richardson-extrapolated from h and h/2 (the eigenvalues'). With events located,
/// P computed by RK4 is smooth in z up to jumps of the size of RK4's local error (where the
/// number of steps between two events changes), small enough that h = 1e-5 and 1e-6 give the
/// same eigenvalues to 3e-7 at every fixed point of the seed scan (map dt = 1e-4 s); the eigenvalues of the
/// seed's example gaits agree to 1e-8 for map dt from 1e-3 to 5e-5 s. A CVODE map is smooth only to its
/// tolerance, which h = 1e-5 divides: it wants rtol 1e-13 (find_fixed_points' defaults).
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include <slipwalk/enum_names.hpp>
#include <slipwalk/events.hpp>
#include <slipwalk/lockstep.hpp>
#include <slipwalk/parameters.hpp>
#include <slipwalk/variational.hpp>
#include <slipwalk/walker.hpp>

namespace slipwalk {

/// One stride of the map: where it arrives and what it took.
struct Stride {
  Status status = Status::running; ///< ok when the next VLO was reached
  VloState next;                   ///< z at the next VLO
  double step_length = 0.0;        ///< [m]
  double step_time = 0.0;          ///< VLO to VLO [s]
  /// The contact sequence of the stride: a walking stride has one touchdown and one take-off;
  /// where a family of gaits changes its sequence, these change.
  int touchdowns = 0;
  int takeoffs = 0;
  /// The phases the stride passed through (its contact sequence), and so its gait.
  PhaseSet phases = phase_bit(Phase::single_after_vlo);
  Gait gait() const { return status == Status::ok ? gait_of(phases) : Gait::none; }
  /// Vertical velocity at the last touchdown [m/s]: near 0 the touchdown is nearly tangential,
  /// and the map's derivatives grow like its inverse.
  double touchdown_vy = 0.0;
};

namespace detail {
struct NextVlo {
  Stride* out;
  template <class AnyWalker>
  void on_event(const AnyWalker& w, const Event& e) {
    if (e.kind != EventKind::end) out->phases |= phase_bit(w.phase());
    if (e.kind == EventKind::touchdown) {
      ++out->touchdowns;
      out->touchdown_vy = e.state.vy;
    }
    if (e.kind == EventKind::takeoff) ++out->takeoffs;
    if (e.kind != EventKind::vlo) return;
    out->next = {e.state.y, e.state.vy};
    out->step_length = e.step_length;
    out->step_time = e.t;
  }
};

/// The leading leg's longest over a run at an interior maximum of its length (where it stops
/// growing and shortens again): the closest approach to the flight guard l0 - l_lead within the
/// run, other than at a touchdown, where the new leg is l0 long by construction and shortens.
/// Between two samples of one contact mode (step ends and events), l(t) is the cubic Hermite
/// interpolant of its values and rates there, and a maximum inside is located on it: smooth in
/// the start and the parameters, as the guard's tangency to zero is (the interpolant's error
/// is O(dt^4)).
struct LongestLead {
  double longest = 0.0; ///< [m]; 0 where the leg has no interior maximum
  struct Sample {
    double t;
    double length;
    double rate;
  };
  std::optional<Sample> last;

  static Sample sample(double t, const State<>& s, double toe) {
    const double l = leg_length(s, toe); // as the flight guard's l_lead
    return {t, l, leg_rate(s, toe, l)};
  }
  /// The interval from the last sample to b, then b as the last.
  void extend(const Sample& b) {
    if (last && b.t > last->t && last->rate > 0.0 && b.rate <= 0.0) {
      const Sample& a = *last;
      const double h = b.t - a.t;
      // p(u) = the Hermite interpolant on u in [0, 1]; its slope dp/du, positive at 0, not at 1.
      const double c2 = 6.0 * (a.length - b.length) + 3.0 * h * (a.rate + b.rate);
      const double c1 = 6.0 * (b.length - a.length) - h * (4.0 * a.rate + 2.0 * b.rate);
      const double c0 = h * a.rate;
      const auto slope = [&](double u) { return (c2 * u + c1) * u + c0; };
      const HermiteWeights w = hermite_weights(find_crossing(slope, 0.0, slope(0.0), 1.0, slope(1.0)), h);
      longest = std::max(
          longest, w.start * a.length + w.start_slope * a.rate + w.end * b.length + w.end_slope * b.rate);
    }
    last = b;
  }
  template <class AnyWalker>
  void on_event(const AnyWalker& w, const Event& e) {
    // At a touchdown the reset has made the stance toe the trailing one: the interval up to
    // the event is the stance leg's, the next begins with the new leg.
    if (e.kind == EventKind::touchdown) extend(sample(e.t, e.state, w.trail_toe()));
    if (e.kind == EventKind::touchdown || e.kind == EventKind::start) last.reset();
    extend(sample(e.t, e.state, w.lead_toe()));
  }
  template <class AnyWalker>
  void on_step(const AnyWalker& w) {
    extend(sample(w.time(), w.state(), w.lead_toe()));
  }
};
} // namespace detail

/// The leading leg's longest [m] over the stride from z at an interior maximum of its length
/// (detail::LongestLead), 0 where it has none: where it reaches l0 the stride starts to fail
/// with flight (under the physical rules). One stride of its own, one walker.
template <class Walkers = Rk4Walkers>
double longest_lead(const WalkSettings& settings, double energy, VloState z, const Walkers& walkers = {}) {
  WalkSettings one = settings;
  one.goal = {1, 0};
  detail::LongestLead observer;
  auto walker = walkers(one, energy, z);
  walker.run(observer);
  return observer.longest;
}

/// dP/dz at z by central differences with step h (in m for y, m/s for vy); `ok` is false where
/// a stride of the stencil fails.
struct StrideJacobian {
  bool ok = false;
  Eigen::Matrix2d matrix = Eigen::Matrix2d::Zero();
};

namespace detail {
struct MapJob {
  Walker walker;
  NextVlo observer;
};

/// P(z) by a walker of `walkers` on its own.
template <class Walkers>
Stride walker_stride(const WalkSettings& settings, double energy, VloState z, const Walkers& walkers) {
  WalkSettings one = settings;
  one.goal = {1, 0};
  Stride result;
  NextVlo observer{&result};
  auto walker = walkers(one, energy, z);
  result.status = walker.run(observer);
  return result;
}
} // namespace detail

/// P at each of `zs`, into `out` (as many): the walkers of a lockstep factory
/// (supports_lockstep) in one lockstep batch of L lanes, other walkers one after the other.
template <class Walkers = Rk4Walkers, int L = kLanes>
void strides(const WalkSettings& settings, double energy, std::span<const VloState> zs, std::span<Stride> out,
             const Walkers& walkers = {}) {
  if constexpr (supports_lockstep<Walkers>) {
    WalkSettings one = settings;
    one.goal = {1, 0};
    std::size_t next = 0;
    Lockstep<L, detail::MapJob>::run(
        [&](std::optional<detail::MapJob>& job) {
          if (next == zs.size()) return false;
          out[next] = {};
          job.emplace(detail::MapJob{Walker(one, energy, zs[next]), detail::NextVlo{&out[next]}});
          ++next;
          return true;
        },
        [&](detail::MapJob& job) { job.observer.out->status = job.walker.status(); });
  } else {
    for (std::size_t i = 0; i < zs.size(); ++i)
      out[i] = detail::walker_stride(settings, energy, zs[i], walkers);
  }
}

/// P(z): one stride from the VLO state `z` at energy `energy` [J]. Only `settings`' goal is
/// ignored (it is one stride). A lockstep factory's walker takes it in a lockstep of one lane, whose loop
/// between events (the flow in locals, the lanes' step check) is faster than the walker's own
/// step() and gives the same stride bit for bit.
template <class Walkers = Rk4Walkers>
Stride stride(const WalkSettings& settings, double energy, VloState z, const Walkers& walkers = {}) {
  if constexpr (supports_lockstep<Walkers>) {
    Stride result;
    strides<Walkers, 1>(settings, energy, std::span<const VloState>(&z, 1), std::span<Stride>(&result, 1),
                        walkers);
    return result;
  } else {
    return detail::walker_stride(settings, energy, z, walkers);
  }
}

/// dP/dz at z by central differences with step h (in m for y, m/s for vy); `ok` is false where
/// a stride of the stencil fails. The four strides of the stencil run as one lockstep batch.
template <class Walkers = Rk4Walkers>
StrideJacobian stride_jacobian(const WalkSettings& settings, double energy, VloState z, double h,
                               const Walkers& walkers = {}) {
  StrideJacobian j;
  const std::array<VloState, 4> stencil{VloState{z.y + h, z.vy}, VloState{z.y - h, z.vy},
                                        VloState{z.y, z.vy + h}, VloState{z.y, z.vy - h}};
  std::array<Stride, 4> p;
  strides(settings, energy, std::span<const VloState>(stencil), std::span<Stride>(p), walkers);
  for (const Stride& s : p) {
    if (s.status != Status::ok) return j;
  }
  for (int column = 0; column < 2; ++column) {
    const Stride& plus = p[2 * column];
    const Stride& minus = p[2 * column + 1];
    j.matrix(0, column) = (plus.next.y - minus.next.y) / (2.0 * h);
    j.matrix(1, column) = (plus.next.vy - minus.next.vy) / (2.0 * h);
  }
  j.ok = true;
  return j;
}

/// How stride_derivatives computes its derivatives.
enum class JacobianMethod : std::int8_t {
  /// The variational equations along the RK4 steps of the stride itself (variational.hpp): one
  /// stride, exact to RK4's accuracy. Lockstep walkers only (supports_lockstep); others fall back
  /// to differences.
  variational,
  /// Central differences of P with steps h and h/2, Richardson-extrapolated (which cancels their
  /// h^2 error): 4 strides a column at each step. The cross-check.
  differences,
};

inline constexpr EnumNames<JacobianMethod, 2> kJacobianNames{{{
    {JacobianMethod::variational, "variational"},
    {JacobianMethod::differences, "differences"},
}}};

constexpr std::string_view jacobian_name(JacobianMethod m) { return kJacobianNames(m); }

struct DerivativeOptions {
  JacobianMethod method = JacobianMethod::variational;
  /// Differences: h for z [m, m/s]; for a parameter p, h max(|p|, 1) in p's units.
  double difference_step = info(Parameter::difference_step).default_value;
};

/// P(z) and its derivatives at the map point (settings, energy).
struct StrideDerivatives {
  Stride stride;                                ///< P(z)
  bool ok = false;                              ///< P and every stride the derivatives needed completed
  Eigen::Matrix2d dz = Eigen::Matrix2d::Zero(); ///< dP/dz
  /// dP/dp: column index_of(p) for each parameter asked for, zero for the others.
  Eigen::Matrix<double, 2, kParameterCount> dp = Eigen::Matrix<double, 2, kParameterCount>::Zero();
};

namespace detail {

/// Records a stride of a walker with a tangent in `parameters`: P(z), and its derivatives read
/// at the VLO.
template <int P>
struct AtVlo {
  StrideDerivatives* out;
  const std::array<Parameter, P>* parameters;
  void on_event(const BasicWalker<Sensitivity<P>>& w, const Event& e) {
    NextVlo{&out->stride}.on_event(w, e);
    if (e.kind != EventKind::vlo) return;
    const typename Sensitivity<P>::Matrix d = w.tangent().state();
    out->dz << d(1, 0), d(1, 1), d(3, 0), d(3, 1);
    for (int j = 0; j < P; ++j) out->dp.col(index_of((*parameters)[j])) << d(1, 2 + j), d(3, 2 + j);
  }
};

/// A walker of one stride with its tangent, and what it records: a lockstep job. Not copied:
/// its observer points into it.
template <int P>
struct VariationalJob {
  BasicWalker<Sensitivity<P>> walker;
  StrideDerivatives result;
  AtVlo<P> observer;

  VariationalJob(const WalkSettings& settings, double energy, VloState z,
                 const std::array<Parameter, P>& parameters)
      : walker(one_stride(settings), energy, z, Sensitivity<P>(parameters)), observer{&result, &parameters} {}
  VariationalJob(const VariationalJob&) = delete;
  VariationalJob& operator=(const VariationalJob&) = delete;

  /// Once the walker has ended: the stride with its derivatives.
  const StrideDerivatives& finish() {
    result.stride.status = walker.status();
    result.ok = walker.status() == Status::ok;
    return result;
  }
  static WalkSettings one_stride(WalkSettings s) {
    s.goal = {1, 0};
    return s;
  }
};

/// One stride of a walker with the tangent in `parameters`, its derivatives read at the VLO; in
/// a lockstep of one lane, as stride() takes it (there the tangent's steps cost half as much as
/// in the walker's own step(), whose state and tangent go through memory at every step).
template <int P>
StrideDerivatives variational_stride(const WalkSettings& settings, double energy, VloState z,
                                     const std::array<Parameter, P>& parameters) {
  StrideDerivatives out;
  bool given = false;
  Lockstep<1, VariationalJob<P>>::run(
      [&](std::optional<VariationalJob<P>>& job) {
        if (given) return false;
        given = true;
        job.emplace(settings, energy, z, parameters);
        return true;
      },
      [&](VariationalJob<P>& job) { out = job.finish(); });
  return out;
}

} // namespace detail

/// P(z) with dP/dz and dP/dp for `parameters` (only `settings`' goal is ignored).
template <class Walkers = Rk4Walkers>
StrideDerivatives stride_derivatives(const WalkSettings& settings, double energy, VloState z,
                                     ParameterSet parameters = {}, const DerivativeOptions& options = {},
                                     const Walkers& walkers = {}) {
  if constexpr (supports_lockstep<Walkers>) {
    if (options.method == JacobianMethod::variational) {
      // Only the columns asked for: each costs as much as a column of dP/dz. One or two
      // parameters (a family, a curve) get a tangent of their own size.
      if (parameters.none()) return detail::variational_stride<0>(settings, energy, z, {});
      if (parameters.count() <= 2) {
        std::array<Parameter, 2> asked{};
        int n = 0;
        for (Parameter p : kParameters) {
          if (parameters.test(index_of(p))) asked[static_cast<std::size_t>(n++)] = p;
        }
        if (n == 1) return detail::variational_stride<1>(settings, energy, z, {asked[0]});
        return detail::variational_stride<2>(settings, energy, z, asked);
      }
      StrideDerivatives d = detail::variational_stride<kParameterCount>(settings, energy, z, kParameters);
      for (Parameter p : kParameters) {
        if (!parameters.test(index_of(p))) d.dp.col(index_of(p)).setZero();
      }
      return d;
    }
  }
  StrideDerivatives d;
  d.stride = stride(settings, energy, z, walkers);
  if (d.stride.status != Status::ok) return d;
  const double h = options.difference_step;
  const StrideJacobian coarse = stride_jacobian(settings, energy, z, h, walkers);
  const StrideJacobian fine = stride_jacobian(settings, energy, z, 0.5 * h, walkers);
  if (!coarse.ok || !fine.ok) return d;
  d.dz = (4.0 * fine.matrix - coarse.matrix) / 3.0;
  for (Parameter p : kParameters) {
    if (!parameters.test(index_of(p))) continue;
    const double step = h * std::max(std::fabs(parameter_value(settings, energy, p)), 1.0);
    // The central difference of P in p with step `delta`, or nothing where a stride fails.
    const auto central = [&](double delta) -> std::optional<Eigen::Vector2d> {
      Eigen::Vector2d sides[2];
      for (int side = 0; side < 2; ++side) {
        WalkSettings moved = settings;
        double moved_energy = energy;
        set_parameter(moved, moved_energy, p,
                      parameter_value(settings, energy, p) + (side == 0 ? delta : -delta));
        const Stride q = stride(moved, moved_energy, z, walkers);
        if (q.status != Status::ok) return std::nullopt;
        sides[side] = {q.next.y, q.next.vy};
      }
      return (sides[0] - sides[1]) / (2.0 * delta);
    };
    const std::optional<Eigen::Vector2d> wide = central(step);
    const std::optional<Eigen::Vector2d> narrow = central(0.5 * step);
    if (!wide || !narrow) return d;
    d.dp.col(index_of(p)) = (4.0 * *narrow - *wide) / 3.0;
  }
  d.ok = true;
  return d;
}

/// Eigenvalues and eigenvectors of a 2x2 Jacobian.
struct Eigenpairs {
  bool ok = false; ///< Eigen's solver reported success
  std::array<std::complex<double>, 2> values{};
  Eigen::Matrix2cd vectors = Eigen::Matrix2cd::Zero(); ///< columns
  double max_modulus = 0.0;
};

inline Eigenpairs eigenpairs(const Eigen::Matrix2d& j) {
  Eigenpairs e;
  const Eigen::EigenSolver<Eigen::Matrix2d> solver(j);
  if (solver.info() != Eigen::Success) return e;
  e.ok = true;
  e.values = {solver.eigenvalues()(0), solver.eigenvalues()(1)};
  // Order by modulus, largest first, so the table's first column decides stability.
  e.vectors = solver.eigenvectors();
  if (std::abs(e.values[1]) > std::abs(e.values[0])) {
    std::swap(e.values[0], e.values[1]);
    e.vectors.col(0).swap(e.vectors.col(1));
  }
  e.max_modulus = std::abs(e.values[0]);
  return e;
}

/// How Newton's method on P(z) - z runs.
struct NewtonOptions {
  double tolerance = info(Parameter::tolerance).default_value; ///< on max(|P_y - y| [m], |P_vy - vy| [m/s])
  int max_iterations = 30;
  double max_step = 0.05; ///< bound on a step's largest component [m, m/s]
  /// How the Jacobian is computed (variational for lockstep walkers; differences otherwise).
  JacobianMethod jacobian = JacobianMethod::variational;
  double difference_step =
      info(Parameter::difference_step).default_value; ///< differences: h of the Jacobian [m, m/s]
};

/// A periodic gait, or the record of a search that did not find one.
struct FixedPoint {
  bool converged = false;
  Status status = Status::running; ///< of the last stride tried, when not converged
  double energy = 0.0;             ///< [J]
  double alpha = 0.0;              ///< [rad]
  VloState z;                      ///< z* [m, m/s]
  double vx = 0.0;                 ///< at the VLO [m/s]
  Eigen::Matrix2d jacobian = Eigen::Matrix2d::Zero();
  Eigenpairs eig;
  bool stable = false;      ///< both eigenvalues inside the unit circle
  double step_length = 0.0; ///< [m]
  double step_time = 0.0;   ///< [s]
  double speed = 0.0;       ///< mean forward speed, step_length / step_time [m/s]
  int iterations = 0;       ///< Newton iterations
  double residual = 0.0;    ///< max |P(z*) - z*| [m, m/s]
  Gait gait = Gait::none;   ///< by the contact sequence of its stride
};

namespace detail {
inline double residual_of(const Stride& p, VloState z) {
  return std::max(std::fabs(p.next.y - z.y), std::fabs(p.next.vy - z.vy));
}
} // namespace detail

/// Newton's method on F(z) = P(z) - z from `start`, with steps bounded by `max_step` and
/// halved until the residual falls (or a stride of the trial point succeeds at all): the map
/// is only defined where a stride completes, so a full step can leave its domain. vy is free,
/// so asymmetric gaits (vy* != 0) are found as well as symmetric ones. With the variational
/// Jacobian each stride tried brings its own Jacobian; with differences, each iteration costs
/// four strides more.
///
/// The method as a sequence of requests, so that one driver can compute them one at a time
/// (refine_fixed_point) and another the strides of many runs in lockstep lanes
/// (fixed_points.hpp): need() says what the run waits for at point(), the matching take_*
/// hands it over, until need() is none and result() holds the fixed point.
class NewtonRun {
 public:
  enum class Need : std::int8_t {
    stride,      ///< P at point(), with dP/dz where the Jacobian is variational
    jacobian,    ///< differences: dP/dz at point() (stride_jacobian)
    derivatives, ///< differences, at the end: the extrapolated dP/dz at point() (stride_derivatives)
    none,        ///< done
  };

  NewtonRun(const WalkSettings& settings, double energy, VloState start, const NewtonOptions& options,
            bool variational)
      : options_(options), variational_(variational), z_(start), trial_(start) {
    fp_.energy = energy;
    fp_.alpha = settings.touchdown_angle;
    model_ = settings.model;
  }

  Need need() const { return need_; }
  VloState point() const { return need_ == Need::stride ? trial_ : z_; }

  /// Which Newton step the trials belong to (0 for the start's own stride), and how often the
  /// step was halved for the trial at point().
  int generation() const { return generation_; }
  int halving() const { return halving_; }
  /// The trial point k halvings past point(), which the run asks for next should the trials
  /// before it fail, bit for bit: what another lane may compute ahead (none for the start).
  std::optional<VloState> lookahead(int k) const {
    if (need_ != Need::stride || generation_ == 0 || halving_ + k >= kHalvings) return std::nullopt;
    Eigen::Vector2d step = step_;
    for (int i = 0; i < k; ++i) step *= 0.5;
    return VloState{z_.y + step(0), z_.vy + step(1)};
  }
  static constexpr int kHalvings = 12; ///< trials of a step before the run gives up

  void take_stride(const StrideDerivatives& q) {
    if (!started_) { // the start's own stride
      started_ = true;
      fp_.status = q.stride.status;
      if (q.stride.status != Status::ok) return stop();
      at_ = q;
      residual_ = detail::residual_of(q.stride, z_);
      return begin_iteration();
    }
    if (q.stride.status == Status::ok) {
      const double r = detail::residual_of(q.stride, trial_);
      if (r < residual_) {
        z_ = trial_;
        at_ = q;
        residual_ = r;
        ++iteration_;
        return begin_iteration();
      }
    }
    step_ *= 0.5;
    if (++halving_ == kHalvings) return end();
    trial_ = {z_.y + step_(0), z_.vy + step_(1)};
  }

  void take_jacobian(const StrideJacobian& j) {
    if (!j.ok) return stop();
    plan_step(j.matrix);
  }

  void take_derivatives(const StrideDerivatives& d) {
    if (!d.ok) return stop();
    complete(d.dz);
  }

  const FixedPoint& result() const { return fp_; }

 private:
  void stop() { need_ = Need::none; }

  void begin_iteration() {
    if (residual_ < options_.tolerance || iteration_ >= options_.max_iterations) return end();
    if (variational_) return plan_step(at_.dz);
    need_ = Need::jacobian;
  }

  void plan_step(const Eigen::Matrix2d& jacobian) {
    const Eigen::Matrix2d a = jacobian - Eigen::Matrix2d::Identity();
    const Eigen::Vector2d f(at_.stride.next.y - z_.y, at_.stride.next.vy - z_.vy);
    if (std::fabs(a.determinant()) < 1e-14) return stop(); // an eigenvalue at 1: no isolated gait
    step_ = -a.partialPivLu().solve(f);
    const double largest = step_.cwiseAbs().maxCoeff();
    if (largest > options_.max_step) step_ *= options_.max_step / largest;
    halving_ = 0;
    ++generation_;
    trial_ = {z_.y + step_(0), z_.vy + step_(1)};
    need_ = Need::stride;
  }

  /// No further iteration: converged, out of iterations, or no trial step helped.
  void end() {
    fp_.iterations = iteration_;
    fp_.residual = residual_;
    fp_.z = z_;
    if (residual_ >= options_.tolerance) return stop();
    // With differences, the Jacobian the eigenvalues come from is Richardson-extrapolated from
    // steps h and h/2, which cancels the central differences' h^2 error. It matters where the
    // map curves sharply: at a gait whose VLO lies a fraction of a millimetre above the touchdown
    // height, h = 1e-5 and 1e-6 alone give eigenvalues 8e-4 apart, extrapolated 4e-7.
    if (variational_) return complete(at_.dz);
    need_ = Need::derivatives;
  }

  void complete(const Eigen::Matrix2d& jacobian) {
    need_ = Need::none;
    fp_.jacobian = jacobian;
    fp_.eig = eigenpairs(jacobian);
    if (!fp_.eig.ok) return;
    const Stride& p = at_.stride;
    fp_.converged = true;
    fp_.status = Status::ok;
    fp_.stable = fp_.eig.max_modulus < 1.0;
    fp_.step_length = p.step_length;
    fp_.step_time = p.step_time;
    fp_.speed = p.step_length / p.step_time;
    fp_.gait = gait_of(p.phases);
    fp_.vx = std::sqrt(vlo_horizontal_speed_squared(model_, fp_.energy, z_.y, z_.vy));
  }

  NewtonOptions options_;
  bool variational_;
  ModelParameters model_;
  FixedPoint fp_;
  Need need_ = Need::stride;
  bool started_ = false;
  VloState z_;           ///< the current point
  VloState trial_;       ///< the point being tried
  StrideDerivatives at_; ///< P (and dP/dz) at z_
  double residual_ = 0.0;
  int iteration_ = 0;
  int generation_ = 0;
  int halving_ = 0;
  Eigen::Vector2d step_ = Eigen::Vector2d::Zero();
};

/// Whether refine_fixed_point takes its Jacobian from the variational equations.
template <class Walkers>
constexpr bool variational_newton(const NewtonOptions& options) {
  return supports_lockstep<Walkers> && options.jacobian == JacobianMethod::variational;
}

/// Newton's method (NewtonRun) from `start`, its strides one at a time.
template <class Walkers = Rk4Walkers>
FixedPoint refine_fixed_point(const WalkSettings& settings, double energy, VloState start,
                              const NewtonOptions& options = {}, const Walkers& walkers = {}) {
  const bool variational = variational_newton<Walkers>(options);
  NewtonRun run(settings, energy, start, options, variational);
  for (;;) {
    const VloState z = run.point();
    switch (run.need()) {
    case NewtonRun::Need::stride:
      if (variational) {
        run.take_stride(stride_derivatives(settings, energy, z, {}, {}, walkers));
      } else {
        StrideDerivatives d;
        d.stride = stride(settings, energy, z, walkers);
        run.take_stride(d);
      }
      break;
    case NewtonRun::Need::jacobian:
      run.take_jacobian(stride_jacobian(settings, energy, z, options.difference_step, walkers));
      break;
    case NewtonRun::Need::derivatives:
      run.take_derivatives(stride_derivatives(
          settings, energy, z, {}, {JacobianMethod::differences, options.difference_step}, walkers));
      break;
    case NewtonRun::Need::none: return run.result();
    }
  }
}

} // namespace slipwalk
