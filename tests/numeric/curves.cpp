// The curve-following layer (continuation.hpp) on curves known in closed form: the unit circle,
// the fold of lambda = x^2 and the pitchfork of x^3 - lambda x. Each walk takes microseconds, so
// that the layer's logic (step control, bounds located on the curve, closing on itself,
// membership, both ways from a start) is checked apart from the stride map.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include <slipwalk/continuation.hpp>

using namespace slipwalk;

namespace {

struct Value {
  bool ok = false;
  Eigen::VectorXd residual;
  Eigen::MatrixXd jacobian;
};

using Point = CurvePoint<Value>;

Value value_of(double f, double dfdx, double dfdy) {
  Value v;
  v.ok = true;
  v.residual = Eigen::VectorXd::Constant(1, f);
  v.jacobian.resize(1, 2);
  v.jacobian << dfdx, dfdy;
  return v;
}

// x^2 + y^2 = 1.
struct Circle {
  Value evaluate(const Eigen::VectorXd& x) const {
    return value_of(x.squaredNorm() - 1.0, 2.0 * x(0), 2.0 * x(1));
  }
};

// x^2 - lambda = 0 in the unknowns (x, lambda): a fold of the curve in lambda at the origin.
struct Fold {
  Value evaluate(const Eigen::VectorXd& x) const { return value_of(x(0) * x(0) - x(1), 2.0 * x(0), -1.0); }
};

// x^3 - lambda x = 0 in (x, lambda): the line x = 0 and the parabola lambda = x^2 cross at a
// pitchfork at the origin. The evaluation fails (ok false) beyond lambda = `fails_above`.
struct Pitchfork {
  double fails_above = std::numeric_limits<double>::infinity();
  Value evaluate(const Eigen::VectorXd& x) const {
    Value v = value_of(x(0) * (x(0) * x(0) - x(1)), 3.0 * x(0) * x(0) - x(1), -x(0));
    v.ok = x(1) <= fails_above;
    return v;
  }
};

Eigen::VectorXd vec(double a, double b) { return Eigen::Vector2d(a, b); }

template <class System>
Point point_at(const System& system, double a, double b, const Eigen::VectorXd& tangent) {
  return {vec(a, b), system.evaluate(vec(a, b)), tangent.normalized()};
}

enum class Bound : std::int8_t { none, low, high };

// A visitor that ends the walk where f(point) > 0 stops holding, located by FirstCrossing on
// the curve, the point where it ends added to the walk.
template <class System, class F>
auto ending_at(const System& system, const ContinuationOptions& o, F f) {
  return [&system, &o, f](Walk<Value>& w, const Point& a, const Point& b, double step) {
    FirstCrossing<System, Value, Bound> ends(system, a, step, o);
    ends.check(Bound::high, f(a), f(b), f);
    if (ends.unresolved()) return Step::shorter;
    if (ends.point()) {
      w.add(*ends.point(), w.length() + ends.along(*ends.point()));
      return Step::stop;
    }
    return Step::accept;
  };
}

const auto accept_all = [](Walk<Value>&, const Point&, const Point&, double) { return Step::accept; };

// The arclength of lambda = x^2 from x = 0 to x = a >= 0.
double parabola_length(double a) {
  return 0.5 * a * std::sqrt(1.0 + 4.0 * a * a) + 0.25 * std::asinh(2.0 * a);
}

} // namespace

TEST_CASE("A walk around the unit circle stays on it and closes on itself after 2 pi", "[curves][closes]") {
  const Circle circle;
  const ContinuationOptions o;
  const Point start = point_at(circle, 1.0, 0.0, vec(0.0, 1.0));
  const Walk<Value> w = walk_along(circle, start, o, Closeness{}, accept_all);
  REQUIRE(w.end == WalkEnd::closed);
  REQUIRE(w.points.size() > 20);
  for (const Point& p : w.points) CHECK(std::fabs(p.x.norm() - 1.0) < 1e-11);
  // It ends at the last point before the start, a step of at most max_step short of 2 pi.
  CHECK(w.length() < 2.0 * std::numbers::pi);
  CHECK(w.length() > 2.0 * std::numbers::pi - o.max_step);
  // Counter-clockwise throughout: each point's angle beyond the one before.
  double before = 0.0;
  for (const Point& p : w.points) {
    double angle = std::atan2(p.x(1), p.x(0));
    if (angle < 0.0) angle += 2.0 * std::numbers::pi;
    CHECK(angle > before);
    before = angle;
  }
}

TEST_CASE("passes_through: a step through a point of the curve, not one beside it or behind",
          "[curves][closes]") {
  const Circle circle;
  const auto on_circle = [&](double angle) {
    return point_at(circle, std::cos(angle), std::sin(angle), vec(-std::sin(angle), std::cos(angle)));
  };
  const Point a = on_circle(0.0);
  const Point b = on_circle(0.1);
  CHECK(passes_through(a, b, on_circle(0.05), 1e-6));
  Point beside = on_circle(0.05);
  beside.x *= 1.0 + 1e-3;
  CHECK_FALSE(passes_through(a, b, beside, 1e-6));
  CHECK_FALSE(passes_through(a, b, on_circle(0.15), 1e-6)); // beyond the step
  Point against = on_circle(0.05);
  against.tangent = -against.tangent;
  CHECK_FALSE(passes_through(a, b, against, 1e-6)); // the curve met the other way
}

TEST_CASE("FirstCrossing locates the first of two bounds crossed in one step, on the curve",
          "[curves][bounds]") {
  const Circle circle;
  const ContinuationOptions o;
  const Point from = point_at(circle, 1.0, 0.0, vec(0.0, 1.0));
  const double step = 0.8; // to (0.6, 0.8): y passes 0.5 at 30 degrees, x passes 0.8 at 36.9
  const std::optional<Point> to = point_along(circle, from, step, o);
  REQUIRE(to);
  const auto below_half = [](const Point& p) { return 0.5 - p.x(1); };
  const auto right_of = [](const Point& p) { return p.x(0) - 0.8; };
  for (bool y_first : {true, false}) {
    FirstCrossing<Circle, Value, Bound> ends(circle, from, step, o);
    const auto check_y = [&] { ends.check(Bound::high, below_half(from), below_half(*to), below_half); };
    const auto check_x = [&] { ends.check(Bound::low, right_of(from), right_of(*to), right_of); };
    if (y_first) {
      check_y();
      check_x();
    } else {
      check_x();
      check_y();
    }
    REQUIRE_FALSE(ends.unresolved());
    REQUIRE(ends.point());
    CHECK(ends.reason() == Bound::high);
    CHECK(ends.point()->x(1) == Approx(0.5).margin(1e-10));
    CHECK(ends.point()->x(0) == Approx(std::sqrt(0.75)).margin(1e-10));
    CHECK(ends.along(*ends.point()) == Approx(0.5).margin(1e-10)); // the distance along y
  }
  // A bound not crossed within the step is no end.
  FirstCrossing<Circle, Value, Bound> none(circle, from, step, o);
  const auto below_09 = [](const Point& p) { return 0.9 - p.x(1); };
  none.check(Bound::high, below_09(from), below_09(*to), below_09);
  CHECK_FALSE(none.point());
}

TEST_CASE("Both ways from the fold of lambda = x^2 to lambda = 1/2, in order of arclength",
          "[curves][both]") {
  const Fold fold;
  const ContinuationOptions o;
  const Point start = point_at(fold, 0.0, 0.0, vec(1.0, 0.0));
  const auto below_half = [](const Point& p) { return 0.5 - p.x(1); };
  const auto [backward, forward] = follow_both_ways(start, [&](const Point& p) {
    return walk_along(fold, p, o, Closeness{}, ending_at(fold, o, below_half));
  });
  REQUIRE(forward.end == WalkEnd::stopped);
  REQUIRE(backward.end == WalkEnd::stopped);
  // Each walk ends on the bound, x = +-sqrt(1/2), after the parabola's arclength to it.
  CHECK(forward.points.back().x(0) == Approx(std::sqrt(0.5)).margin(1e-10));
  CHECK(backward.points.back().x(0) == Approx(-std::sqrt(0.5)).margin(1e-10));
  // A walk's length is the sum of its steps along the tangents, which the arclength exceeds by
  // a fraction of the order of (curvature x step)^2.
  const double exact = parabola_length(std::sqrt(0.5));
  for (double length : {forward.length(), backward.length()}) {
    CHECK(length < exact);
    CHECK(length > 0.99 * exact);
  }

  SampledCurve curve;
  std::vector<double> arclength;
  const double offset =
      in_curve_order(start, backward, forward, [&](const Point& p, double s, double orient) {
        curve.add(p, orient);
        arclength.push_back(s);
      });
  CHECK(offset == backward.length());
  REQUIRE(curve.x.size() == backward.points.size() + 1 + forward.points.size());
  CHECK(arclength.front() == 0.0);
  CHECK(arclength.back() == Approx(backward.length() + forward.length()));
  for (std::size_t i = 0; i + 1 < curve.x.size(); ++i) {
    CHECK(arclength[i + 1] > arclength[i]);
    CHECK(curve.x[i + 1](0) > curve.x[i](0)); // x increases along the whole curve
    // Every tangent along the order: toward the next point.
    CHECK(curve.tangents[i].dot(curve.x[i + 1] - curve.x[i]) > 0.0);
    CHECK(std::fabs(curve.x[i](0) * curve.x[i](0) - curve.x[i](1)) < 1e-11);
  }
}

TEST_CASE("A sampled curve holds the points of its curve and no point beside it", "[curves][membership]") {
  const Fold fold;
  ContinuationOptions o;
  o.max_step = 0.1;
  const Point start = point_at(fold, -1.0, 1.0, vec(1.0, -2.0));
  const auto left_of_one = [](const Point& p) { return 1.0 - p.x(0); };
  const Walk<Value> w = walk_along(fold, start, o, Closeness{}, ending_at(fold, o, left_of_one));
  SampledCurve curve;
  in_curve_order(start, Walk<Value>{}, w,
                 [&](const Point& p, double, double orient) { curve.add(p, orient); });
  REQUIRE(curve.x.size() > 10);
  const Closeness c{1e-4, 1e-6};
  // The parameter is the last unknown; the points between the samples, on both sides of the fold.
  for (double x : {-0.987, -0.5, -0.123, 0.2, 0.4, 0.777}) {
    CAPTURE(x);
    CHECK(curve.contains(fold, vec(x, x * x), 1, c, o));
    CHECK_FALSE(curve.contains(fold, vec(x, x * x + 1e-5), 1, c, o)); // beside: corrected, then too far
    CHECK_FALSE(curve.contains(fold, vec(x + 0.01, x * x), 1, c, o)); // beyond the interpolant's reach
  }
  CHECK(curve.contains(fold, vec(1.0, 1.0) + Eigen::VectorXd::Constant(2, 1e-7), 1, c, o)); // its end
  CHECK_FALSE(curve.contains(fold, vec(1.2, 1.44), 1, c, o));                               // beyond it
  CHECK_FALSE(curve.contains(fold, Eigen::VectorXd::Zero(3), 1, c, o)); // another system's
  // Matched in lambda alone, a point beside the fold lies in no segment's span of lambda where the
  // step passes the fold; matched in the unknown that changes most along each segment, it does.
  for (double x : {-0.031, 0.0, 0.017}) {
    CAPTURE(x);
    CHECK(curve.contains(fold, vec(x, x * x), 0, c, o));
    CHECK_FALSE(curve.contains(fold, vec(x, x * x + 1e-5), 0, c, o));
  }
  // The interpolant near a point of the curve lies on the curve to far below the tolerance.
  for (const auto& [at, coordinate] : curve.near(vec(0.4, 0.16), 1, c.near)) {
    CHECK(coordinate == 1);
    CHECK(std::fabs(at(0) * at(0) - at(1)) < 1e-5);
  }
}

TEST_CASE("A walk along the pitchfork's parabola passes the branch point and stays on the parabola",
          "[curves][pitchfork]") {
  const Pitchfork pitchfork;
  const ContinuationOptions o;
  const Point start = point_at(pitchfork, 1.0, 1.0, vec(-1.0, -2.0));
  const auto right_of = [](const Point& p) { return p.x(0) + 1.0; };
  const Walk<Value> w = walk_along(pitchfork, start, o, Closeness{}, ending_at(pitchfork, o, right_of));
  REQUIRE(w.end == WalkEnd::stopped);
  CHECK(w.points.back().x(0) == Approx(-1.0).margin(1e-10));
  CHECK(w.points.back().x(1) == Approx(1.0).margin(1e-9));
  for (const Point& p : w.points) {
    // On the parabola, not the line x = 0: the residual x (x^2 - lambda) pins lambda = x^2
    // where x is not small.
    if (std::fabs(p.x(0)) > 0.05) CHECK(std::fabs(p.x(1) - p.x(0) * p.x(0)) < 1e-8);
  }
}

TEST_CASE("Along x = 0 through the pitchfork the tangent keeps its way and the bordered determinant turns",
          "[curves][pitchfork]") {
  const Pitchfork pitchfork;
  const ContinuationOptions o;
  const Point start = point_at(pitchfork, 0.0, -1.0, vec(0.0, 1.0));
  // det [F'(x); t^T] changes sign at a simple branch point (and not at a fold).
  const auto bordered = [](const Point& p) {
    Eigen::Matrix2d m;
    m << p.value.jacobian, p.tangent.transpose();
    return m.determinant();
  };
  int turns = 0;
  const auto visit = [&](Walk<Value>&, const Point& a, const Point& b, double) {
    if ((bordered(a) > 0.0) != (bordered(b) > 0.0)) {
      ++turns;
      CHECK(a.x(1) < 0.0);
      CHECK(b.x(1) >= 0.0);
    }
    return b.x(1) < 1.0 ? Step::accept : Step::stop;
  };
  const Walk<Value> w = walk_along(pitchfork, start, o, Closeness{}, visit);
  REQUIRE(w.end == WalkEnd::stopped);
  CHECK(turns == 1);
  for (const Point& p : w.points) {
    CHECK(p.x(0) == 0.0); // the line, though the parabola crosses it
    CHECK(p.tangent(1) == 1.0);
  }
  CHECK(w.points.back().x(1) > 0.9);
}

TEST_CASE("kernel_vector: a unit vector that the Jacobian maps to zero, of the sign asked for",
          "[curves][kernel]") {
  const Pitchfork pitchfork;
  for (const auto& [x, lambda] : {std::pair{1.0, 1.0}, std::pair{0.0, -0.5}, std::pair{-0.7, 0.49}}) {
    const Eigen::MatrixXd j = pitchfork.evaluate(vec(x, lambda)).jacobian;
    for (double sign : {1.0, -1.0}) {
      const Eigen::VectorXd t = kernel_vector(j, 1, sign);
      CHECK(t.norm() == Approx(1.0).margin(1e-14));
      CHECK((j * t).norm() < 1e-14);
      CHECK(t(1) * sign > 0.0);
    }
  }
  // The asked-for entry zero: the largest entry positive.
  Eigen::MatrixXd j(1, 2);
  j << 1.0, 0.0;
  CHECK(kernel_vector(j, 0, -1.0) == vec(0.0, 1.0));
  // And of a 2 x 3 Jacobian: the cross product of its rows, normalized.
  Eigen::MatrixXd a(2, 3);
  a << 1.0, 2.0, 0.5, -1.0, 0.0, 3.0;
  const Eigen::Vector3d cross = Eigen::Vector3d(a.row(0)).cross(Eigen::Vector3d(a.row(1))).normalized();
  const Eigen::VectorXd t = kernel_vector(a, 2, 1.0);
  CHECK((t - (cross(2) > 0.0 ? cross : Eigen::Vector3d(-cross))).norm() < 1e-14);
}

TEST_CASE("A walk ends at min_step where evaluations fail, and at max_points", "[curves][ends]") {
  const Pitchfork pitchfork{0.5};
  const ContinuationOptions o;
  // Along x = 0 up to lambda = 0.5, where each further evaluation fails.
  const Walk<Value> w =
      walk_along(pitchfork, point_at(pitchfork, 0.0, 0.2, vec(0.0, 1.0)), o, Closeness{}, accept_all);
  REQUIRE(w.end == WalkEnd::min_step);
  CHECK_FALSE(w.failure.ok);
  CHECK(w.points.back().x(1) <= 0.5);
  CHECK(w.points.back().x(1) > 0.5 - 2.0 * o.min_step);
  ContinuationOptions few = o;
  few.max_points = 5;
  const Walk<Value> short_walk =
      walk_along(Circle{}, point_at(Circle{}, 1.0, 0.0, vec(0.0, 1.0)), few, Closeness{}, accept_all);
  CHECK(short_walk.end == WalkEnd::max_points);
  CHECK(short_walk.points.size() == 5);
}

TEST_CASE("Remembered evaluates a point once however often a walk's visits ask", "[curves][remembered]") {
  const Circle circle;
  int calls = 0;
  const auto f = [&](const Point& p) {
    ++calls;
    return p.x(1);
  };
  Remembered<Value, decltype(f)> remembered(f);
  const auto at = [&](double angle) {
    return point_at(circle, std::cos(angle), std::sin(angle), vec(0.0, 1.0));
  };
  const Point a = at(0.1);
  const Point b = at(0.2);
  const Point c = at(0.3);
  CHECK(remembered(a) == a.x(1));
  CHECK(remembered(b) == b.x(1));
  CHECK(remembered(a) == a.x(1)); // a step from a to b shortened: both kept
  CHECK(remembered(b) == b.x(1));
  CHECK(calls == 2);
  CHECK(remembered(c) == c.x(1)); // the next step's end
  CHECK(calls == 3);
}
