#pragma once
/// \file
/// Two-parameter continuation of bifurcations: the curves in a parameter plane (alpha and the
/// energy, say) along which a fold, flip, Neimark-Sacker or branch point persists. They bound
/// the regions where a family's gaits are stable.
///
/// Each curve is the solution set of a bifurcation's defining system in the unknowns
/// x = (y, [vy,] q_1, q_2) (gait_system.hpp's scaling):
///
///   fold            P(z) - z = 0,  det(J - I) = 0
///   flip            P(z) - z = 0,  det(J + I) = 0
///   neimark_sacker  P(z) - z = 0,  det(J) - 1 = 0     (while tr(J)^2 < 4 det(J))
///
/// and on the symmetric family, vy pinned at 0, the pinned residual with the factor of
/// det(J - I) = n_y beta that belongs to the bifurcation (bifurcations.hpp):
///
///   fold            d . (g, k) = 0,  n_y = 0
///   branch_point    d . (g, k) = 0,  beta = 0
///
/// (flips and Neimark-Sacker points of the symmetric family with their determinants as above),
/// and the curves of two ends of walking: where a family of stable gaits ends as its stance leg
/// reaches l0 (its longest over the stride, l_max, at a VLO or within the stride, to within
/// kLegLengthMargin; families.hpp's stance_margin), and where the touchdown becomes nearly
/// tangential (|vy| at touchdown down to kTangentialTouchdown) beside stable gaits, the end's
/// curve:
///
///   end (reaches_l0)            fixed-point residual = 0,  l0 - kLegLengthMargin - l_max = 0
///   end (tangential_touchdown)  fixed-point residual = 0,  |vy_touchdown| - kTangentialTouchdown = 0
///
/// An end's curve goes on from a curve that reaches that end of walking while it bounds stable
/// gaits (a fold curve that runs into a tangential touchdown, say; atlas.hpp): the stable gaits
/// beside it then end there, and the end's curve is that edge of the region, up to where its
/// gaits stop being stable. A touchdown curve lies beside the touchdown that is exactly
/// tangential, where the map's derivatives diverge and no curve can be followed: 1e-2 m/s at
/// touchdown is a fall of 5e-6 m from the apex (at 810 J the family reaches it 8e-5 rad in
/// alpha before its end, where |vy| is 2e-5 m/s).
///
/// The period-two family's with J = d(P o P)/dz. The gradient of the test function, whose
/// entries are second derivatives of P, comes from forward differences of the test function
/// over the unknowns, each from stride_derivatives' Jacobians at a moved point; these
/// evaluations are independent, and run in parallel. The symmetric family's normal n is
/// oriented along a reference that the walk moves with it, so that beta and n_y keep their
/// sign from one point to the next.
///
/// A curve is followed both ways from its start until it leaves the parameter box (located
/// on its edge), a stride fails, it stops bounding stable gaits, it reaches an end of walking
/// (the stance leg at l0, or a touchdown that becomes nearly tangential, |vy| at touchdown down to
/// kTangentialTouchdown: closer, the map's derivatives grow like 1/vy and the test function
/// varies over ever shorter distances, so that the walk would only crawl on; each located, and
/// an end's curve lies on its own), or it closes on itself.
/// A Neimark-Sacker curve stops where its pair becomes real (a 1:1 or 1:2 resonance, where it
/// meets a fold or flip curve); a fold, branch-point or flip curve where the other eigenvalue,
/// det(J) or -det(J), leaves the unit circle (a gait on either side of the curve is then
/// unstable); an end curve where the gait there becomes unstable. Each of these is located.
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <slipwalk/bifurcations.hpp>
#include <slipwalk/continuation.hpp>
#include <slipwalk/detail/parallel.hpp>
#include <slipwalk/families.hpp>
#include <slipwalk/gait_system.hpp>

namespace slipwalk {

/// A point of a bifurcation curve.
struct CurveSample {
  GaitSample gait;
  double test = 0.0;     ///< the test function's value
  double residual = 0.0; ///< max |F| of the whole defining system (P - z both components, test)
};

/// A bifurcation curve in two parameters: its curve of the unknowns and what the files record.
struct BoundaryCurve : SampledCurve {
  BifurcationKind kind = BifurcationKind::fold;
  EndReason end = EndReason::none; ///< for an end's curve: which end
  FamilyKind family = FamilyKind::symmetric;
  std::array<Parameter, 2> parameters{Parameter::alpha, Parameter::energy};
  std::vector<CurveSample> points; ///< in order of arclength
  /// Why the curve ends before its first and after its last point.
  std::array<EndReason, 2> ends{EndReason::none, EndReason::none};
  std::array<Status, 2> end_status{Status::running, Status::running}; ///< where a stride fails
  int origin = -1;    ///< the bifurcation it was started from (an index of the caller's), else -1
  int continues = -1; ///< the curve at whose end it was started (the caller's index), else -1
};

/// A rectangle of the parameter plane [their units].
struct ParameterBox {
  std::array<Parameter, 2> parameters{Parameter::alpha, Parameter::energy};
  std::array<double, 2> min{};
  std::array<double, 2> max{};
};

struct CurveOptions {
  ContinuationOptions continuation;
  DerivativeOptions derivatives;
  /// Of the test function's gradient, in the scaled unknowns. The test functions vary over some
  /// 1e-5 in y near a tangential touchdown, and the variational derivatives are smooth to
  /// rounding: 1e-7 resolves them. Derivatives from differences are smooth only to about 1e-8
  /// and need a longer step (gait_atlas takes 1e-5 for them).
  double difference_step = 1e-7;
  int max_points = 400; ///< of one walk
};

/// The defining system of a bifurcation curve (see the file comment).
template <class Walkers = Rk4Walkers>
struct BifurcationSystem {
  GaitSystem<Walkers> gait; ///< with both parameters free
  BifurcationKind kind = BifurcationKind::fold;
  EndReason end = EndReason::none; ///< for an end: reaches_l0 or tangential_touchdown
  double difference_step = 1e-5;
  /// The symmetric family's normal is oriented along this (moved along the curve by the walk).
  mutable Eigen::VectorXd reference;

  struct Value {
    bool ok = false;
    Status status = Status::running;
    Eigen::VectorXd residual;
    Eigen::MatrixXd jacobian;
    GaitValue gait;
    double test = 0.0;
  };

  Eigen::Index size() const { return gait.size(); }

  double test(const GaitValue& v) const {
    if (kind == BifurcationKind::end) {
      return end == EndReason::tangential_touchdown ? tangential_margin(v) : stance_margin(gait, v);
    }
    if (gait.kind == FamilyKind::symmetric &&
        (kind == BifurcationKind::fold || kind == BifurcationKind::branch_point)) {
      const SymmetricNormal s = symmetric_normal(v, reference);
      return kind == BifurcationKind::fold ? s.n(0) : symmetric_branch_test(v, s);
    }
    return determinant_test(kind, v.map_jacobian);
  }

  Value evaluate(const Eigen::VectorXd& x) const {
    // The base point with dP/dq, and the moved ones for the gradient of the test function;
    // only the symmetric tests need dP/dq at the moved points too.
    const Eigen::Index n = size();
    std::vector<GaitValue> values(n + 1);
    std::vector<double> tests(n + 1);
    GaitSystem<Walkers> moved = gait;
    moved.parameter_derivatives = gait.kind == FamilyKind::symmetric;
    detail::parallel_for(Eigen::Index{0}, n + 1, {.nested_serial = true}, [&](Eigen::Index i) {
      if (i == 0) {
        values[0] = gait.evaluate(x);
      } else {
        Eigen::VectorXd xi = x;
        xi(i - 1) += difference_step;
        values[i] = moved.evaluate(xi);
      }
      if (values[i].ok) tests[i] = test(values[i]); // some take a stride of their own
    });
    Value v;
    v.gait = values[0];
    v.status = values[0].status;
    for (const GaitValue& g : values) {
      if (!g.ok) {
        if (g.status != Status::ok) v.status = g.status;
        return v;
      }
    }
    v.test = tests[0];
    const Eigen::Index m = values[0].residual.size();
    v.residual.resize(m + 1);
    v.residual << values[0].residual, v.test;
    v.jacobian.resize(m + 1, n);
    v.jacobian.topRows(m) = values[0].jacobian;
    for (Eigen::Index i = 0; i < n; ++i) v.jacobian(m, i) = (tests[i + 1] - v.test) / difference_step;
    v.ok = true;
    return v;
  }
};

/// The unknowns of bifurcation `b` (located on a family in one of `box`'s parameters) in the
/// curve system of `box` at the map point (settings, energy).
template <class Walkers>
Eigen::VectorXd curve_unknowns(const BifurcationSystem<Walkers>& system, const Bifurcation& b) {
  WalkSettings s = system.gait.settings;
  double e = system.gait.energy;
  for (Parameter p : kParameters) set_parameter(s, e, p, b.at.parameter(p));
  return system.gait.unknowns(b.at.z, s, e);
}

/// The defining system of the curve of bifurcation `b` over `box` at the map point
/// (settings, energy) where b was located, with the symmetric family's normal oriented at b (by
/// its y part, or its first parameter's at a fold); none where b's gait cannot be evaluated.
template <class Walkers = Rk4Walkers>
std::optional<BifurcationSystem<Walkers>> curve_system(const WalkSettings& settings, double energy,
                                                       const Bifurcation& b, const ParameterBox& box,
                                                       const CurveOptions& o, const Walkers& walkers = {}) {
  BifurcationSystem<Walkers> system{
      {settings, energy, b.family, {box.parameters[0], box.parameters[1]}, o.derivatives, walkers},
      b.kind,
      b.kind == BifurcationKind::end ? b.end : EndReason::none,
      o.difference_step,
      {}};
  if (b.family == FamilyKind::symmetric) {
    const GaitValue v = system.gait.evaluate(curve_unknowns(system, b));
    if (!v.ok) return std::nullopt;
    Eigen::VectorXd e = Eigen::VectorXd::Zero(system.size());
    e(b.kind == BifurcationKind::fold ? 1 : 0) = 1.0;
    system.reference = symmetric_normal(v, e).n;
  }
  return system;
}

/// Whether the unknowns x of a bifurcation lie on `curve`, `system` being the bifurcation's own
/// curve system: a curve of the same bifurcation that contains x (SampledCurve::contains, the
/// two parameters last).
template <class Walkers>
bool on_boundary_curve(const BoundaryCurve& curve, const BifurcationSystem<Walkers>& system,
                       const Eigen::VectorXd& x, const ContinuationOptions& o) {
  return curve.kind == system.kind && curve.end == system.end && curve.family == system.gait.kind &&
         curve.contains(system, x, x.size() - 2, kGaitCloseness, o);
}

/// Follows the curve of bifurcation `b` over `box` from the map point
/// (settings, energy) where b was located; none where its defining system cannot be solved
/// there. Deterministic for any number of threads.
template <class Walkers = Rk4Walkers>
std::optional<BoundaryCurve> follow_curve(const WalkSettings& settings, double energy, const Bifurcation& b,
                                          const ParameterBox& box, const CurveOptions& o,
                                          const Walkers& walkers = {}) {
  using Value = typename BifurcationSystem<Walkers>::Value;
  using Point = CurvePoint<Value>;
  std::optional<BifurcationSystem<Walkers>> made = curve_system(settings, energy, b, box, o, walkers);
  if (!made) return std::nullopt;
  BifurcationSystem<Walkers>& system = *made;
  const Eigen::Index n = system.size();
  const Eigen::Index q1 = n - 2;
  const Eigen::VectorXd x0 = curve_unknowns(system, b);
  // Fix the second parameter at the start: the point is then the one b located.
  Eigen::VectorXd fix = Eigen::VectorXd::Zero(n);
  fix(n - 1) = 1.0;
  const std::optional<Point> start = start_point(system, x0, fix, q1, o.continuation);
  if (!start) return std::nullopt;

  BoundaryCurve curve;
  curve.kind = b.kind;
  curve.end = system.end;
  curve.family = b.family;
  curve.parameters = box.parameters;
  const std::array<double, 2> q_min{box.min[0] / continuation_scale(box.parameters[0]),
                                    box.min[1] / continuation_scale(box.parameters[1])};
  const std::array<double, 2> q_max{box.max[0] / continuation_scale(box.parameters[0]),
                                    box.max[1] / continuation_scale(box.parameters[1])};
  ContinuationOptions co = o.continuation;
  co.max_points = o.max_points;
  const auto stance = [&](const Point& p) { return stance_margin(system.gait, p.value.gait); };
  const auto margin = stability_margin(b.kind);
  const EndReason stops = b.kind == BifurcationKind::neimark_sacker ? EndReason::strong_resonance
                          : b.kind == BifurcationKind::end          ? EndReason::end_becomes_unstable
                                                                    : EndReason::stops_bounding_stable_gaits;
  // Walks one way, ending where the first bound is crossed: the box's edges, where the curve
  // stops bounding stable gaits, and the ends of walking that are not the curve's own. Returns
  // the walk and why it ended.
  const auto walk = [&](const Point& from) {
    Remembered<Value, decltype(stance)> remembered(stance);
    const Eigen::VectorXd reference = system.reference;
    detail::Ending ending;
    const auto visit = [&](Walk<Value>& w, const Point& a, const Point& bpt, double step) {
      FirstCrossing<BifurcationSystem<Walkers>, Value, EndReason> ends(system, a, step, co);
      for (int k = 0; k < 2; ++k) {
        const Eigen::Index i = q1 + k;
        ends.check(EndReason::range_end, q_max[k] - a.x(i), q_max[k] - bpt.x(i),
                   [&](const Point& p) { return q_max[k] - p.x(i); });
        ends.check(EndReason::range_start, a.x(i) - q_min[k], bpt.x(i) - q_min[k],
                   [&](const Point& p) { return p.x(i) - q_min[k]; });
      }
      ends.check(stops, margin(a.value.gait.map_jacobian), margin(bpt.value.gait.map_jacobian),
                 [&](const Point& p) { return margin(p.value.gait.map_jacobian); });
      const auto edge = [&](EndReason reason, const auto& f) {
        if (system.end != reason) ends.check(reason, f(a), f(bpt), f);
      };
      edge(EndReason::tangential_touchdown, [](const Point& p) { return tangential_margin(p.value.gait); });
      edge(EndReason::reaches_l0, [&](const Point& p) { return remembered(p); });
      if (ends.unresolved()) return Step::shorter;
      if (ends.point()) {
        ending = {ends.reason(), Status::running, {}};
        // A walk that starts on the bound (a curve that goes on from another's end, the wrong
        // way) ends at its start, which is a point already.
        if (const double along = ends.along(*ends.point()); along > 0.0)
          w.add(*ends.point(), w.length() + along);
        return Step::stop;
      }
      if (b.family == FamilyKind::symmetric)
        system.reference = symmetric_normal(bpt.value.gait, system.reference).n;
      return Step::accept;
    };
    Walk<Value> w = walk_along(system, from, co, kGaitCloseness, visit);
    system.reference = reference;
    if (w.end == WalkEnd::min_step) ending = detail::failure_ending(w.failure);
    if (w.end == WalkEnd::max_points) ending = {EndReason::max_points, Status::running, {}};
    if (w.end == WalkEnd::closed) ending = {EndReason::closes, Status::running, {}};
    return std::pair{std::move(w), std::move(ending)};
  };
  const auto [backward, forward] = follow_both_ways(*start, walk);
  curve.ends = {backward.second.end, forward.second.end};
  curve.end_status = {backward.second.status, forward.second.status};
  in_curve_order(*start, backward.first, forward.first, [&](const Point& p, double s, double orientation) {
    const Eigen::Vector2d f = p.value.gait.fixed_point_residual;
    curve.points.push_back(CurveSample{sample_of(p.value.gait, s), p.value.test,
                                       std::max(f.cwiseAbs().maxCoeff(), std::fabs(p.value.test))});
    curve.add(p, orientation);
  });
  return curve;
}

} // namespace slipwalk
