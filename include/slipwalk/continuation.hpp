#pragma once
/// \file
/// Pseudo-arclength continuation (Keller's method) of the solution curve of F(x) = 0, where
/// F maps R^n to R^(n-1): here the fixed points of the stride map with one parameter free,
/// or a bifurcation's defining system with two.
///
/// From a solution x_k with unit tangent t_k (the kernel of F'(x_k), oriented along the way
/// the curve is walked), a step of length ds predicts x_k + ds t_k and corrects it by Newton's
/// method on
///
///     F(x) = 0,    t_k . (x - x_k) = ds
///
/// whose Jacobian [F'(x); t_k^T] stays regular through folds of the curve, where a parameter
/// turns back. The next tangent solves [F'(x_{k+1}); t_k^T] t = (0, 1), which keeps its
/// orientation through folds and simple branch points alike. The step grows after quick
/// corrections and halves after failed ones (a stride that fails, Newton that does not
/// converge, a tangent or a chord x_{k+1} - x_k that turns from t_k by more than `max_turn`);
/// below `min_step` the walk ends. The chord's turn matters at a sharp fold: there the
/// hyperplane of a long step cuts the curve's far side too, Newton may land there, and the
/// tangent, oriented along t_k, then points back toward the fold, so that the walk would
/// retrace the part it came along.
///
/// A system is any type with `Value evaluate(const Eigen::VectorXd& x) const`, where Value
/// has at least `bool ok`, `Eigen::VectorXd residual` (F(x)) and `Eigen::MatrixXd jacobian`
/// (F'(x), (n-1) x n). Systems add their own fields (the stride, its eigenvalues) for the
/// caller. The unknowns are expected to be scaled so that a unit step means a comparable
/// change in each.
///
/// Above the single walk (walk_curve) lies the curve layer that families of gaits (families.hpp)
/// and bifurcation curves (boundaries.hpp) share: walk_along keeps a walk's points and ends it
/// where it closes on itself, follow_both_ways walks from a start both ways, in_curve_order
/// puts the two walks in one order of arclength, and a SampledCurve keeps a curve's points and
/// tells whether a point lies on it. The callers supply only their visitors (their bounds and
/// test functions) and what they record of each point.
#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include <slipwalk/events.hpp>

namespace slipwalk {

template <class S>
concept ContinuationSystem = requires(const S& s, const Eigen::VectorXd& x) {
  { s.evaluate(x).ok } -> std::convertible_to<bool>;
  { s.evaluate(x).residual } -> std::convertible_to<Eigen::VectorXd>;
  { s.evaluate(x).jacobian } -> std::convertible_to<Eigen::MatrixXd>;
};

/// Step control and Newton's tolerances of a continuation; lengths in the system's scaled
/// units.
struct ContinuationOptions {
  double initial_step = 0.02;
  double min_step = 1e-8;
  double max_step = 0.1;
  double tolerance = 1e-11; ///< on max |F(x)| of a corrected point
  int max_iterations = 7;   ///< Newton iterations of one correction
  /// Largest angle between successive tangents, and between a step's chord and its tangent [rad].
  double max_turn = 0.35;
  int max_points = 3000; ///< of one walk along the curve
};

/// A point of the curve: x, the system's value there, and the oriented unit tangent.
template <class Value>
struct CurvePoint {
  Eigen::VectorXd x;
  Value value;
  Eigen::VectorXd tangent;
};

/// The unit tangent at a point with Jacobian `a` ((n-1) x n), oriented along `previous`; none
/// where [a; previous^T] is singular.
inline std::optional<Eigen::VectorXd> oriented_tangent(const Eigen::MatrixXd& a,
                                                       const Eigen::VectorXd& previous) {
  const Eigen::Index n = a.cols();
  Eigen::MatrixXd m(n, n);
  m << a, previous.transpose();
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  rhs(n - 1) = 1.0;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(m);
  if (!lu.isInvertible()) return std::nullopt;
  const Eigen::VectorXd t = lu.solve(rhs);
  if (!t.allFinite() || t.norm() == 0.0) return std::nullopt;
  return t.normalized();
}

/// The kernel of `a` ((n-1) x n) at a regular point, as a unit vector with its `component`-th
/// entry of the sign of `sign` (or its largest entry positive where that entry is zero).
inline Eigen::VectorXd kernel_vector(const Eigen::MatrixXd& a, Eigen::Index component, double sign) {
  // The last right singular vector: the direction a maps to the least.
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeFullV);
  Eigen::VectorXd t = svd.matrixV().col(a.cols() - 1);
  if (t(component) == 0.0) {
    Eigen::Index largest = 0;
    t.cwiseAbs().maxCoeff(&largest);
    if (t(largest) < 0.0) t = -t;
  } else if ((t(component) > 0.0) != (sign > 0.0)) {
    t = -t;
  }
  return t;
}

/// Newton's method on F(x) = 0 together with normal . (x - anchor) = 0, from `x`. Returns the
/// corrected point's x and value, or nothing; `last` receives the value of the last
/// evaluation, so a caller can tell a failed stride from Newton that did not converge.
template <ContinuationSystem System>
auto correct(const System& system, Eigen::VectorXd x, const Eigen::VectorXd& anchor,
             const Eigen::VectorXd& normal, const ContinuationOptions& o,
             decltype(system.evaluate(x))* last = nullptr)
    -> std::optional<std::pair<Eigen::VectorXd, decltype(system.evaluate(x))>> {
  const Eigen::Index n = x.size();
  for (int iteration = 0;; ++iteration) {
    auto value = system.evaluate(x);
    if (last != nullptr) *last = value;
    if (!value.ok) return std::nullopt;
    const double constraint = normal.dot(x - anchor);
    const double residual = value.residual.cwiseAbs().maxCoeff();
    if (residual < o.tolerance && std::fabs(constraint) < o.tolerance) return std::pair{x, std::move(value)};
    if (iteration == o.max_iterations) return std::nullopt;
    Eigen::MatrixXd m(n, n);
    m << value.jacobian, normal.transpose();
    Eigen::VectorXd rhs(n);
    rhs << -value.residual, -constraint;
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(m);
    if (!lu.isInvertible()) return std::nullopt;
    const Eigen::VectorXd dx = lu.solve(rhs);
    // A correction larger than a step would be a jump to some other part of the curve.
    if (!dx.allFinite() || dx.norm() > 0.5) return std::nullopt;
    x += dx;
  }
}

/// The point of the curve at arclength `s` from `from` along its tangent: the correction of the
/// prediction from.x + s from.tangent in the hyperplane normal to that tangent.
template <ContinuationSystem System, class Value>
std::optional<CurvePoint<Value>> point_along(const System& system, const CurvePoint<Value>& from, double s,
                                             const ContinuationOptions& o, Value* last = nullptr) {
  const Eigen::VectorXd predicted = from.x + s * from.tangent;
  auto c = correct(system, predicted, predicted, from.tangent, o, last);
  if (!c) return std::nullopt;
  auto t = oriented_tangent(c->second.jacobian, from.tangent);
  if (!t) return std::nullopt;
  return CurvePoint<Value>{std::move(c->first), std::move(c->second), std::move(*t)};
}

/// Where a function of the curve's points, `f(point)`, changes sign between `from` and the
/// point `step` further along (f(from) = f_from and f(to) = f_to of opposite signs): the point
/// at its zero, to `tolerance` in arclength, by the Illinois method with each trial point
/// corrected onto the curve. The result lies on the side of `to`, so the sign has changed
/// there.
template <ContinuationSystem System, class Value, class F>
std::optional<CurvePoint<Value>> locate_along(const System& system, const CurvePoint<Value>& from,
                                              double step, double f_from, double f_to, F f,
                                              const ContinuationOptions& o, double tolerance = 1e-11) {
  const double orient = f_from > 0.0 ? 1.0 : -1.0;
  bool failed = false;
  const auto g = [&](double s) {
    const auto p = point_along(system, from, s, o);
    if (!p) { // cannot happen within an accepted step unless the curve is barely resolved
      failed = true;
      return orient * f_from;
    }
    return orient * f(*p);
  };
  const double s = find_crossing(g, 0.0, orient * f_from, step, orient * f_to, tolerance);
  if (failed) return std::nullopt;
  return point_along(system, from, s, o);
}

/// Where a bound of the walk, f(point) > 0 inside, is reached on the step from `from` (f = f_from)
/// to the point `step` further (f = f_to <= 0): `from` itself where it is not inside (the walk
/// starts on the bound, or reached it), else the crossing located by locate_along; nothing
/// where that fails (the caller then retries a shorter step rather than walk past the bound).
template <ContinuationSystem System, class Value, class F>
std::optional<CurvePoint<Value>> bound_crossing(const System& system, const CurvePoint<Value>& from,
                                                double step, double f_from, double f_to, F f,
                                                const ContinuationOptions& o) {
  if (f_from <= 0.0) return from;
  return locate_along(system, from, step, f_from, f_to, f, o);
}

/// f(point) of a walk's points, with its values at the last two points asked for kept: a walk's
/// visit asks for its step's start, which the last visit asked for as its step's end (or as its
/// start, where that step was shortened). For bounds that cost a stride of their own.
template <class Value, class F>
class Remembered {
 public:
  explicit Remembered(F f) : f_(std::move(f)) {}

  double operator()(const CurvePoint<Value>& p) {
    for (const auto& [x, value] : kept_) {
      if (x.size() == p.x.size() && x == p.x) return value;
    }
    const double value = f_(p);
    kept_[next_] = {p.x, value};
    next_ = 1 - next_;
    return value;
  }

 private:
  F f_;
  std::array<std::pair<Eigen::VectorXd, double>, 2> kept_;
  std::size_t next_ = 0;
};

/// The first of the bounds that a step from `from` of length `step` crosses, each bound
/// f(point) > 0 inside and located on the curve by bound_crossing: where a walk ends within the
/// step, and why (`Reason`). A bound crossed but not located makes the step unresolved: the
/// walk then retries a shorter one rather than walk past the bound.
template <ContinuationSystem System, class Value, class Reason>
class FirstCrossing {
 public:
  FirstCrossing(const System& system, const CurvePoint<Value>& from, double step,
                const ContinuationOptions& o)
      : system_(system), from_(from), step_(step), o_(o) {}

  /// The bound f, with f_from and f_to its values at the step's ends.
  template <class F>
  void check(Reason reason, double f_from, double f_to, F f) {
    if (f_to > 0.0) return;
    std::optional<CurvePoint<Value>> p = bound_crossing(system_, from_, step_, f_from, f_to, f, o_);
    if (!p) {
      unresolved_ = true;
    } else if (!point_ || along(*p) < along(*point_)) {
      point_ = std::move(p);
      reason_ = reason;
    }
  }

  bool unresolved() const { return unresolved_; }
  /// The first crossing, if any bound was crossed, and its reason.
  std::optional<CurvePoint<Value>>& point() { return point_; }
  Reason reason() const { return reason_; }
  /// Arclength of a point of the step from its start, along its start's tangent.
  double along(const CurvePoint<Value>& p) const { return from_.tangent.dot(p.x - from_.x); }

 private:
  const System& system_;
  const CurvePoint<Value>& from_;
  double step_;
  const ContinuationOptions& o_;
  std::optional<CurvePoint<Value>> point_;
  Reason reason_{};
  bool unresolved_ = false;
};

namespace detail {

/// The cubic Hermite interpolant of the curve between two of its points, at arclength
/// fraction u in [0, 1] of the chord-length step h.
inline Eigen::VectorXd hermite(const Eigen::VectorXd& a, const Eigen::VectorXd& ta, const Eigen::VectorXd& b,
                               const Eigen::VectorXd& tb, double h, double u) {
  const HermiteWeights w = hermite_weights(u, h);
  return w.start * a + w.start_slope * ta + w.end * b + w.end_slope * tb;
}

} // namespace detail

/// Whether the step from `a` to `b` passes through the point `p` of the curve, in p's direction:
/// p within `tolerance` of the step's cubic Hermite interpolant (whose error, unlike a straight
/// line's, is far below the tolerance), their tangents within 25 degrees. A walk that passes its
/// start has closed on itself.
template <class Value>
bool passes_through(const CurvePoint<Value>& a, const CurvePoint<Value>& b, const CurvePoint<Value>& p,
                    double tolerance) {
  const double h = (b.x - a.x).norm();
  const double ahead = a.tangent.dot(p.x - a.x);
  if (!(ahead > 0.0 && ahead <= h) || a.tangent.dot(p.tangent) < 0.9) return false;
  // The interpolant's point nearest p, by golden-section search on the distance.
  const auto distance = [&](double u) {
    return (detail::hermite(a.x, a.tangent, b.x, b.tangent, h, u) - p.x).squaredNorm();
  };
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double lo = 0.0;
  double hi = 1.0;
  for (int k = 0; k < 60; ++k) {
    const double u1 = hi - g * (hi - lo);
    const double u2 = lo + g * (hi - lo);
    if (distance(u1) < distance(u2)) {
      hi = u2;
    } else {
      lo = u1;
    }
  }
  return (detail::hermite(a.x, a.tangent, b.x, b.tangent, h, 0.5 * (lo + hi)) - p.x).cwiseAbs().maxCoeff() <
         tolerance;
}

/// What a visitor of walk_curve makes of a step.
enum class Step : std::int8_t {
  accept,  ///< go on from the new point
  shorter, ///< retry with half the step (the new point is not the curve's: another crossed it)
  stop,    ///< the walk ends (at an end the visitor found, a bound, a closed loop)
};

/// How a walk along a curve stopped.
enum class WalkEnd : std::int8_t {
  stopped,    ///< the visitor stopped it
  min_step,   ///< no step above min_step could be taken
  max_points, ///< max_points taken
  closed,     ///< the walk passed its start: the curve is a closed loop (walk_along)
};

/// Walks along the curve from `start`, in the direction of its tangent, with step control.
/// Each step that corrects goes to `visit(previous, next, step)`, which says what to do (Step). On
/// WalkEnd::min_step, `failure` holds the value of the last failed evaluation (ok false where a stride
/// failed, ok true where Newton did not converge or the tangent turned too far).
template <ContinuationSystem System, class Value, class Visit>
WalkEnd walk_curve(const System& system, CurvePoint<Value> start, const ContinuationOptions& o, Visit visit,
                   Value& failure) {
  CurvePoint<Value> here = std::move(start);
  double ds = o.initial_step;
  for (int n = 0; n < o.max_points; ++n) {
    for (;;) {
      if (ds < o.min_step) return WalkEnd::min_step;
      Value last{};
      auto next = point_along(system, here, ds, o, &last);
      if (next && next->tangent.dot(here.tangent) > std::cos(o.max_turn) &&
          (next->x - here.x - ds * here.tangent).norm() <= ds * std::tan(o.max_turn)) {
        const Step what = visit(here, *next, ds);
        if (what == Step::stop) return WalkEnd::stopped;
        if (what == Step::accept) {
          // The curve is smooth at this scale: grow the step.
          ds = std::min(o.max_step, 1.5 * ds);
          here = std::move(*next);
          break;
        }
      }
      failure = next ? next->value : last;
      if (next) failure.ok = true; // a turn too sharp, not a failed stride
      ds *= 0.5;
    }
  }
  return WalkEnd::max_points;
}

/// Where a point is on a curve, in the system's scaled units: a point within `near` of the
/// curve's interpolant is corrected onto the curve and compared there, and one within `same` of
/// the curve is on it. A walk that passes within `near` of its start has closed on itself.
struct Closeness {
  double near = 1e-4;
  double same = 1e-6;
};

/// A walk along a curve one way from its start: the points after the start in order, with their
/// arclengths from it, and how it ended.
template <class Value>
struct Walk {
  std::vector<CurvePoint<Value>> points;
  std::vector<double> arclength;
  WalkEnd end = WalkEnd::stopped;
  Value failure{}; ///< on WalkEnd::min_step, as walk_curve gives it

  /// The arclength walked so far: that of the last point, 0 before any.
  double length() const { return arclength.empty() ? 0.0 : arclength.back(); }
  void add(CurvePoint<Value> p, double s) {
    points.push_back(std::move(p));
    arclength.push_back(s);
  }
  /// Puts p first, `d` before the walk's first point (a start off the curve's own start).
  void prepend(CurvePoint<Value> p, double d) {
    for (double& s : arclength) s += d;
    points.insert(points.begin(), std::move(p));
    arclength.insert(arclength.begin(), d);
  }
};

/// Walks along the curve from `start` by walk_curve, keeping the points. Each step that corrects
/// goes to `visit(walk, a, b, step)`, the walk holding the points up to a; a step it accepts adds
/// b, unless it passes through the start after more than two points (the walk then ends
/// WalkEnd::closed at a). A visitor that stops the walk may add the point where it ends.
template <ContinuationSystem System, class Value, class Visit>
Walk<Value> walk_along(const System& system, const CurvePoint<Value>& start, const ContinuationOptions& o,
                       const Closeness& closeness, Visit visit) {
  Walk<Value> w;
  bool closed = false;
  const auto step = [&](const CurvePoint<Value>& a, const CurvePoint<Value>& b, double ds) {
    const Step what = visit(w, a, b, ds);
    if (what != Step::accept) return what;
    if (w.points.size() > 2 && passes_through(a, b, start, closeness.near)) {
      closed = true;
      return Step::stop;
    }
    w.add(b, w.length() + ds);
    return Step::accept;
  };
  w.end = walk_curve(system, start, o, step, w.failure);
  if (closed) w.end = WalkEnd::closed;
  return w;
}

/// A curve followed both ways from a point: `walk(start)` forward, along its tangent, then
/// backward from the start with its tangent reversed. Returns {backward, forward}.
template <class Value, class WalkOneWay>
auto follow_both_ways(const CurvePoint<Value>& start, WalkOneWay walk) {
  auto forward = walk(start);
  CurvePoint<Value> reversed = start;
  reversed.tangent = -reversed.tangent;
  auto backward = walk(reversed);
  return std::pair{std::move(backward), std::move(forward)};
}

/// The point of the curve through x (of `system`), corrected from x in the hyperplane through x
/// normal to `normal`, with its unit tangent's `component`-th entry positive (kernel_vector).
template <ContinuationSystem System>
auto start_point(const System& system, const Eigen::VectorXd& x, const Eigen::VectorXd& normal,
                 Eigen::Index component, const ContinuationOptions& o)
    -> std::optional<CurvePoint<decltype(system.evaluate(x))>> {
  auto c = correct(system, x, x, normal, o);
  if (!c) return std::nullopt;
  Eigen::VectorXd t = kernel_vector(c->second.jacobian, component, 1.0);
  return CurvePoint<decltype(system.evaluate(x))>{std::move(c->first), std::move(c->second), std::move(t)};
}

/// A curve of samples: the continuation's unknowns at its points in order of arclength, with
/// their unit tangents along that order, and whether a point lies on it.
struct SampledCurve {
  std::vector<Eigen::VectorXd> x;
  std::vector<Eigen::VectorXd> tangents;

  /// Appends p, its tangent times `orientation` (-1 for a point of a walk backward).
  template <class Value>
  void add(const CurvePoint<Value>& p, double orientation) {
    x.push_back(p.x);
    tangents.push_back(orientation * p.tangent);
  }

  /// The curve's interpolant near `p`, with the coordinate it was matched in: on each segment
  /// whose span in that coordinate, the one of the parameters (the unknowns from
  /// `first_parameter` on) that changes most along the segment, holds p's, the interpolant's
  /// point there, where every unknown is within `tolerance` of p's.
  std::vector<std::pair<Eigen::VectorXd, Eigen::Index>> near(const Eigen::VectorXd& p,
                                                             Eigen::Index first_parameter,
                                                             double tolerance) const {
    std::vector<std::pair<Eigen::VectorXd, Eigen::Index>> found;
    for (std::size_t i = 0; i + 1 < x.size(); ++i) {
      const Eigen::VectorXd& xa = x[i];
      const Eigen::VectorXd& xb = x[i + 1];
      Eigen::Index c = first_parameter;
      (xb - xa).tail(xa.size() - first_parameter).cwiseAbs().maxCoeff(&c);
      c += first_parameter;
      if ((p(c) - xa(c)) * (p(c) - xb(c)) > 0.0) continue;
      if ((p - xa).cwiseAbs().maxCoeff() > (xb - xa).cwiseAbs().maxCoeff() + 0.1) continue;
      const double h = (xb - xa).norm();
      // The fraction u where the interpolant's coordinate c equals p's, by bisection.
      const double sign = xb(c) >= xa(c) ? 1.0 : -1.0;
      double lo = 0.0;
      double hi = 1.0;
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        ((detail::hermite(xa, tangents[i], xb, tangents[i + 1], h, mid)(c) - p(c)) * sign < 0.0 ? lo : hi) =
            mid;
      }
      Eigen::VectorXd at = detail::hermite(xa, tangents[i], xb, tangents[i + 1], h, 0.5 * (lo + hi));
      if ((at - p).cwiseAbs().maxCoeff() < tolerance) found.emplace_back(std::move(at), c);
    }
    return found;
  }

  /// Whether `p` lies on the curve, the solution curve of `system`: p within closeness.same of
  /// one of the curve's ends (where curves that go on from each other meet, each end located on
  /// its own bound), or the curve's point at p's coordinate, corrected onto the curve from its
  /// interpolant there (where that is within closeness.near of p), within closeness.same of p.
  template <ContinuationSystem System>
  bool contains(const System& system, const Eigen::VectorXd& p, Eigen::Index first_parameter,
                const Closeness& closeness, const ContinuationOptions& o) const {
    if (x.empty() || x.front().size() != p.size()) return false;
    for (const Eigen::VectorXd* end : {&x.front(), &x.back()}) {
      if ((*end - p).cwiseAbs().maxCoeff() < closeness.same) return true;
    }
    for (const auto& [at, c] : near(p, first_parameter, closeness.near)) {
      Eigen::VectorXd fix = Eigen::VectorXd::Zero(p.size());
      fix(c) = 1.0;
      const auto on = correct(system, at, p, fix, o);
      if (on && (on->first - p).cwiseAbs().maxCoeff() < closeness.same) return true;
    }
    return false;
  }
};

/// Calls record(point, arclength, orientation) for each point of the curve followed both ways
/// from `start`, in order of arclength from the curve's first point: `backward` reversed
/// (orientation -1: its tangents point backward), the start, `forward`. Returns the start's
/// arclength, the length of `backward`.
template <class Value, class Record>
double in_curve_order(const CurvePoint<Value>& start, const Walk<Value>& backward, const Walk<Value>& forward,
                      Record record) {
  const double offset = backward.length();
  for (std::size_t i = backward.points.size(); i-- > 0;)
    record(backward.points[i], offset - backward.arclength[i], -1.0);
  record(start, offset, 1.0);
  for (std::size_t i = 0; i < forward.points.size(); ++i)
    record(forward.points[i], offset + forward.arclength[i], 1.0);
  return offset;
}

} // namespace slipwalk
