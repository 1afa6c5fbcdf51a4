// Continuation of gait families: the defining identities at the bifurcations it locates
// (det(J - I) = 0 at folds and branch points, det(J + I) = 0 at flips, P(P(z)) = z off
// P(z) = z on period-two families), their independence of the continuation's step, and the
// asymmetric family born at the symmetric family's branch point at 816 J and 12 kN/m.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include <slipwalk/atlas.hpp>
#include <slipwalk/boundaries.hpp>
#include <slipwalk/families.hpp>
#include <slipwalk/fixed_points.hpp>

using namespace slipwalk;

namespace {

WalkSettings map_at(double alpha, double stiffness = 14000.0) {
  WalkSettings s;
  s.touchdown_angle = alpha;
  s.model.stiffness = stiffness;
  s.dt = 1e-4;
  return s;
}

/// The families in alpha over [lo, hi] through the gaits at (energy, alpha) (those the point
/// search finds, or Newton's from `start` alone where given), and those born on them; the
/// continuation's steps scaled by `step_scale`.
Families trace(double energy, double alpha, double stiffness, double lo, double hi, double step_scale,
               std::optional<VloState> start = std::nullopt) {
  const WalkSettings s = map_at(alpha, stiffness);
  FamilyOptions o;
  o.parameter = Parameter::alpha;
  o.min = lo;
  o.max = hi;
  o.continuation.initial_step *= step_scale;
  o.continuation.max_step *= step_scale;
  o.max_points = static_cast<int>(400 / step_scale);
  FamilyTracer tracer(s, energy, o);
  if (start) {
    const FixedPoint g = refine_fixed_point(s, energy, *start);
    REQUIRE(g.converged);
    tracer.follow(g.z);
  } else {
    for (const FixedPoint& g : fixed_points_at(s, energy)) tracer.follow(g.z);
  }
  tracer.switch_branches();
  return tracer.families();
}

std::vector<Bifurcation> of_kind(const Families& f, BifurcationKind k) {
  std::vector<Bifurcation> out;
  for (const Bifurcation& b : f.bifurcations) {
    if (b.kind == k) out.push_back(b);
  }
  return out;
}

std::pair<WalkSettings, double> map_point(const GaitSample& g) {
  WalkSettings s = map_at(g.parameter(Parameter::alpha), g.parameter(Parameter::stiffness));
  return {s, g.parameter(Parameter::energy)};
}

/// J = dP/dz at the gait, recomputed from the stride map (not the continuation's copy), by the
/// variational equations: exact for the RK4 map, where differences carry noise near 1e-7.
Eigen::Matrix2d jacobian_at(const GaitSample& g) {
  const auto [s, e] = map_point(g);
  const StrideDerivatives d = stride_derivatives(s, e, g.z);
  REQUIRE(d.ok);
  return d.dz;
}

double fixed_point_residual(const GaitSample& g) {
  const auto [s, e] = map_point(g);
  const Stride p = stride(s, e, g.z);
  REQUIRE(p.status == Status::ok);
  return std::max(std::fabs(p.next.y - g.z.y), std::fabs(p.next.vy - g.z.vy));
}

/// Whether the family's parameter turns back at the bifurcation: its points next to it on both
/// sides lie on the same side of it in alpha.
bool turns_back_at(const Families& f, const Bifurcation& b) {
  const Branch& branch = f.branches[b.branch];
  const double a = b.at.parameter(Parameter::alpha);
  double before = std::numeric_limits<double>::quiet_NaN();
  double after = std::numeric_limits<double>::quiet_NaN();
  for (const GaitSample& p : branch.points) {
    if (p.arclength < b.at.arclength - 1e-9) before = p.parameter(Parameter::alpha) - a;
    if (p.arclength > b.at.arclength + 1e-9 && std::isnan(after)) after = p.parameter(Parameter::alpha) - a;
  }
  REQUIRE(!std::isnan(before));
  REQUIRE(!std::isnan(after));
  return (before > 0.0) == (after > 0.0);
}

// E = 816 J, k = 12 kN/m, a branch point near alpha = 1.2052.
constexpr double kEnergy = 816.0;
constexpr double kStiffness = 12000.0;

const Families& issue_15(double step_scale) {
  // From the stable symmetric gait alone: the asymmetric family must come from the switch.
  static const Families full = trace(kEnergy, 1.2050, kStiffness, 1.19, 1.22, 1.0, VloState{0.97725, 0.0});
  static const Families half = trace(kEnergy, 1.2050, kStiffness, 1.19, 1.22, 0.5, VloState{0.97725, 0.0});
  return step_scale == 1.0 ? full : half;
}

const Bifurcation& symmetric_branch_point(const Families& f) {
  const auto it = std::find_if(f.bifurcations.begin(), f.bifurcations.end(), [](const Bifurcation& b) {
    return b.kind == BifurcationKind::branch_point && b.family == FamilyKind::symmetric;
  });
  REQUIRE(it != f.bifurcations.end());
  return *it;
}

} // namespace

TEST_CASE("A branch point is located on the symmetric family near alpha = 1.2052 at 816 J, 12 kN/m",
          "[numeric][continuation][branch_point]") {
  const Families& f = issue_15(1.0);
  const Bifurcation& b = symmetric_branch_point(f);
  const double alpha = b.at.parameter(Parameter::alpha);
  INFO("branch point at alpha = " << alpha << ", y* = " << b.at.z.y);
  // The symmetric gait is stable at 1.2050 and unstable at 1.2054.
  CHECK(alpha > 1.2050);
  CHECK(alpha < 1.2054);
  CHECK(b.at.z.vy == 0.0);
  CHECK(fixed_point_residual(b.at) < 1e-9);
  CHECK(std::fabs((jacobian_at(b.at) - Eigen::Matrix2d::Identity()).determinant()) < 1e-8);
  // No turn: the symmetric family goes on through it, so it is not a fold.
  CHECK_FALSE(turns_back_at(f, b));
  for (const Bifurcation& fold : of_kind(f, BifurcationKind::fold)) {
    CHECK(std::fabs(fold.at.parameter(Parameter::alpha) - alpha) > 1e-6);
  }
}

TEST_CASE("The branch point moves by less than 1e-8 in alpha when the continuation step is halved",
          "[numeric][continuation][branch_point]") {
  const double full = symmetric_branch_point(issue_15(1.0)).at.parameter(Parameter::alpha);
  const double half = symmetric_branch_point(issue_15(0.5)).at.parameter(Parameter::alpha);
  INFO("alpha = " << full << " (step), " << half << " (half the step)");
  CHECK(std::fabs(full - half) < 1e-8);
}

TEST_CASE("The asymmetric family born at the branch point satisfies P(z) = z with vy* != 0 and meets it",
          "[numeric][continuation][branch_point]") {
  const Families& f = issue_15(1.0);
  const Bifurcation& bp = symmetric_branch_point(f);
  const auto child = std::find_if(f.branches.begin(), f.branches.end(), [&](const Branch& b) {
    return b.kind == FamilyKind::asymmetric && b.parent == bp.branch;
  });
  REQUIRE(child != f.branches.end());
  REQUIRE(child->points.size() > 4);
  int off_symmetric = 0;
  double closest = std::numeric_limits<double>::infinity();
  for (const GaitSample& p : child->points) {
    CHECK(fixed_point_residual(p) < 1e-9);
    if (std::fabs(p.z.vy) > 1e-6) ++off_symmetric;
    const double d = std::max({std::fabs(p.z.y - bp.at.z.y), std::fabs(p.z.vy),
                               std::fabs(p.parameter(Parameter::alpha) - bp.at.parameter(Parameter::alpha))});
    closest = std::min(closest, d);
  }
  INFO(off_symmetric << " of " << child->points.size()
                     << " points with |vy*| > 1e-6; closest to the branch point " << closest);
  CHECK(off_symmetric >= static_cast<int>(child->points.size()) - 1);
  // It meets the symmetric family at the branch point.
  CHECK(closest < 1e-6);
  // Both signs of vy* are on it: the gait and its mirror image.
  const auto [lo, hi] =
      std::minmax_element(child->points.begin(), child->points.end(),
                          [](const GaitSample& a, const GaitSample& b) { return a.z.vy < b.z.vy; });
  CHECK(lo->z.vy < -1e-5);
  CHECK(hi->z.vy > 1e-5);
}

namespace {

// The families through the gaits at E = 839 J, alpha = 1.15 over the seed's
// range of alpha (a flip near 1.028 and a Neimark-Sacker point near 1.112 on the symmetric
// family); and at E = 810 J through alpha = 1.29 (two folds bounding the stable gaits).
constexpr double kAlphaMin = std::numbers::pi / 2 - std::numbers::pi / 5;
constexpr double kAlphaMax = std::numbers::pi / 2;

const Families& at_839(double step_scale) {
  static const Families full = trace(839.0, 1.15, 14000.0, kAlphaMin, kAlphaMax, 1.0);
  static const Families half = trace(839.0, 1.15, 14000.0, kAlphaMin, kAlphaMax, 0.5);
  return step_scale == 1.0 ? full : half;
}

const Families& at_810(double step_scale) {
  static const Families full = trace(810.0, 1.29, 14000.0, kAlphaMin, kAlphaMax, 1.0);
  static const Families half = trace(810.0, 1.29, 14000.0, kAlphaMin, kAlphaMax, 0.5);
  return step_scale == 1.0 ? full : half;
}

/// The seed's range of alpha and energies [e_min, e_max] J.
ParameterBox alpha_energy_box(double e_min, double e_max) {
  ParameterBox box;
  box.parameters = {Parameter::alpha, Parameter::energy};
  box.min = {kAlphaMin, e_min};
  box.max = {kAlphaMax, e_max};
  return box;
}

/// The located alphas of `kind` on families of period one, in order.
std::vector<double> alphas_of(const Families& f, BifurcationKind kind) {
  std::vector<double> out;
  for (const Bifurcation& b : of_kind(f, kind)) {
    if (b.family != FamilyKind::period_two) out.push_back(b.at.parameter(Parameter::alpha));
  }
  std::sort(out.begin(), out.end());
  return out;
}

void check_step_independence(const Families& full, const Families& half, BifurcationKind kind) {
  const std::vector<double> a = alphas_of(full, kind);
  const std::vector<double> b = alphas_of(half, kind);
  REQUIRE(!a.empty());
  for (double x : a) {
    double nearest = std::numeric_limits<double>::infinity();
    for (double y : b) nearest = std::min(nearest, std::fabs(x - y));
    INFO(bifurcation_kind_name(kind) << " at alpha = " << x << ": nearest with half the step " << nearest);
    CHECK(nearest < 1e-8);
  }
}

} // namespace

TEST_CASE(
    "At a located fold det(J - I) = 0 to 1e-8, the family turns back, it is no branch point, and none is "
    "located twice",
    "[numeric][continuation][fold]") {
  const Families& f = at_810(1.0);
  const std::vector<Bifurcation> folds = of_kind(f, BifurcationKind::fold);
  REQUIRE(!folds.empty());
  for (const Bifurcation& b : folds) {
    INFO("fold at alpha = " << b.at.parameter(Parameter::alpha) << ", y* = " << b.at.z.y);
    CHECK(fixed_point_residual(b.at) < 1e-9);
    CHECK(std::fabs((jacobian_at(b.at) - Eigen::Matrix2d::Identity()).determinant()) < 1e-8);
    CHECK(turns_back_at(f, b));
    for (const Bifurcation& bp : of_kind(f, BifurcationKind::branch_point)) {
      if (bp.branch == b.branch)
        CHECK(std::fabs(bp.at.parameter(Parameter::alpha) - b.at.parameter(Parameter::alpha)) > 1e-6);
    }
  }
  // At 810 J the point search finds several gaits of one family; a start on a family followed
  // already is not followed again, so no fold, flip or branch point appears twice.
  for (std::size_t i = 0; i < f.bifurcations.size(); ++i) {
    for (std::size_t j = i + 1; j < f.bifurcations.size(); ++j) {
      const Bifurcation& a = f.bifurcations[i];
      const Bifurcation& b = f.bifurcations[j];
      if (a.kind != b.kind || a.kind == BifurcationKind::end || a.family != b.family) continue;
      INFO(bifurcation_kind_name(a.kind) << " at alpha = " << a.at.parameter(Parameter::alpha));
      CHECK(std::max(std::fabs(a.at.parameter(Parameter::alpha) - b.at.parameter(Parameter::alpha)),
                     std::fabs(a.at.z.y - b.at.z.y)) > 1e-6);
    }
  }
}

TEST_CASE("A family through a sharp fold passes it once and goes on beyond it",
          "[numeric][continuation][fold]") {
  // At 800 J the symmetric family turns back at alpha = 1.0868 within some 1e-3 m of y*; a step
  // whose hyperplane cuts both sides of the fold can land on the far side with its tangent
  // pointing back, and the walk then retraced the family (its flips found twice, both ends the
  // same). The chord's turn rejects such a step.
  const WalkSettings s = map_at(1.15);
  const FixedPoint g = refine_fixed_point(s, 800.0, VloState{0.9612, 0.0});
  REQUIRE(g.converged);
  FamilyOptions o;
  o.min = kAlphaMin;
  o.max = kAlphaMax;
  FamilyTracer tracer(s, 800.0, o);
  REQUIRE(tracer.follow(g.z) == 0);
  const Families& f = tracer.families();
  REQUIRE(f.branches.size() == 1);
  const std::vector<Bifurcation> folds = of_kind(f, BifurcationKind::fold);
  REQUIRE(folds.size() == 1);
  CHECK(turns_back_at(f, folds[0]));
  CHECK(of_kind(f, BifurcationKind::flip).size() == 2);
  // Beyond the fold the family runs on to where its touchdown becomes tangential, not back.
  const std::vector<Bifurcation> ends = of_kind(f, BifurcationKind::end);
  REQUIRE(ends.size() == 2);
  CHECK(ends[0].end != ends[1].end);
  for (const Bifurcation& e : ends) {
    if (e.end == EndReason::tangential_touchdown)
      CHECK(e.at.parameter(Parameter::alpha) > folds[0].at.parameter(Parameter::alpha));
  }
  CHECK(std::any_of(ends.begin(), ends.end(),
                    [](const Bifurcation& e) { return e.end == EndReason::tangential_touchdown; }));
}

TEST_CASE("A fold moves by less than 1e-8 in alpha when the continuation step is halved",
          "[numeric][continuation][fold]") {
  check_step_independence(at_810(1.0), at_810(0.5), BifurcationKind::fold);
}

TEST_CASE("At a located flip det(J + I) = 0 to 1e-8", "[numeric][continuation][flip]") {
  const std::vector<Bifurcation> flips = of_kind(at_839(1.0), BifurcationKind::flip);
  REQUIRE(!flips.empty());
  for (const Bifurcation& b : flips) {
    if (b.family == FamilyKind::period_two) continue; // its J is that of P o P
    INFO("flip at alpha = " << b.at.parameter(Parameter::alpha));
    CHECK(fixed_point_residual(b.at) < 1e-9);
    CHECK(std::fabs((jacobian_at(b.at) + Eigen::Matrix2d::Identity()).determinant()) < 1e-8);
  }
  check_step_independence(at_839(1.0), at_839(0.5), BifurcationKind::flip);
}

TEST_CASE("A Neimark-Sacker point: a complex pair on the unit circle, step-independent to 1e-8",
          "[numeric][continuation][neimark_sacker]") {
  const std::vector<Bifurcation> ns = of_kind(at_839(1.0), BifurcationKind::neimark_sacker);
  REQUIRE(!ns.empty());
  for (const Bifurcation& b : ns) {
    const Eigen::Matrix2d j = jacobian_at(b.at);
    INFO("Neimark-Sacker point at alpha = " << b.at.parameter(Parameter::alpha));
    CHECK(fixed_point_residual(b.at) < 1e-9);
    CHECK(std::fabs(j.determinant() - 1.0) < 1e-8);
    CHECK(j.trace() * j.trace() < 4.0 * j.determinant());
  }
  check_step_independence(at_839(1.0), at_839(0.5), BifurcationKind::neimark_sacker);
}

TEST_CASE("Points of a period-two family satisfy P(P(z)) = z and not P(z) = z",
          "[numeric][continuation][flip]") {
  const Families& f = at_839(1.0);
  int families = 0;
  for (const Branch& b : f.branches) {
    if (b.kind != FamilyKind::period_two) continue;
    ++families;
    REQUIRE(b.points.size() > 2);
    for (const GaitSample& p : b.points) {
      const auto [s, e] = map_point(p);
      const Stride once = stride(s, e, p.z);
      REQUIRE(once.status == Status::ok);
      const Stride twice = stride(s, e, once.next);
      REQUIRE(twice.status == Status::ok);
      INFO("alpha = " << p.parameter(Parameter::alpha) << ", z = (" << p.z.y << ", " << p.z.vy << ")");
      CHECK(std::max(std::fabs(twice.next.y - p.z.y), std::fabs(twice.next.vy - p.z.vy)) < 1e-9);
      CHECK(std::max(std::fabs(once.next.y - p.z.y), std::fabs(once.next.vy - p.z.vy)) > 1e-5);
    }
  }
  CHECK(families > 0);
}

namespace {

/// The gaits point mode finds at (energy, alpha, stiffness) within `radius` of y [m].
std::vector<FixedPoint> gaits_near(double energy, double alpha, double stiffness, double y, double radius) {
  std::vector<FixedPoint> near;
  const std::vector<FixedPoint> all = fixed_points_at(map_at(alpha, stiffness), energy);
  for (std::size_t i = 0; i < all.size(); ++i) {
    INFO("gait " << i << ": y* = " << all[i].z.y << ", vy* = " << all[i].z.vy);
    CHECK(all[i].converged);
    CHECK(all[i].residual < 1e-9);
    for (std::size_t j = 0; j < i; ++j) {
      // One answer per gait: no two within the merge distance, nor within 1e-6 at all (a cloud
      // of near-copies of one gait would lie within 2e-7).
      CHECK_FALSE(same_gait(all[i], all[j]));
      CHECK(std::max(std::fabs(all[i].z.y - all[j].z.y), std::fabs(all[i].z.vy - all[j].z.vy)) > 1e-6);
    }
    if (std::fabs(all[i].z.y - y) < radius) near.push_back(all[i]);
  }
  return near;
}

} // namespace

TEST_CASE("Point mode 1e-6 from a branch point reports the symmetric and the asymmetric gait once each",
          "[numeric][fixed_points][branch_point]") {
  const Bifurcation& bp = symmetric_branch_point(issue_15(1.0));
  const double alpha = bp.at.parameter(Parameter::alpha);
  for (const double offset : {-1e-6, 1e-6}) {
    INFO("alpha = branch point " << (offset > 0 ? "+" : "") << offset);
    const std::vector<FixedPoint> near = gaits_near(kEnergy, alpha + offset, kStiffness, bp.at.z.y, 1e-3);
    REQUIRE(near.size() == 2);
    // The asymmetric family crosses with d vy*/d alpha near 10 m/s per rad: |vy*| near 1e-5.
    const auto symmetric =
        std::count_if(near.begin(), near.end(), [](const FixedPoint& g) { return std::fabs(g.z.vy) < 1e-7; });
    const auto asymmetric = std::count_if(near.begin(), near.end(), [](const FixedPoint& g) {
      return std::fabs(g.z.vy) > 2e-6 && std::fabs(g.z.vy) < 5e-5;
    });
    CHECK(symmetric == 1);
    CHECK(asymmetric == 1);
    // The two exchange stability at the branch point: one of them is stable.
    CHECK(std::count_if(near.begin(), near.end(), [](const FixedPoint& g) { return g.stable; }) == 1);
  }
}

TEST_CASE("Point mode 1e-6 from a fold reports the two gaits on one side once each and none on the other",
          "[numeric][fixed_points][fold]") {
  const Families& f = at_810(1.0);
  const std::vector<Bifurcation> folds = of_kind(f, BifurcationKind::fold);
  REQUIRE(!folds.empty());
  // The fold at the low-alpha end of the stable gaits near alpha = 1.2777.
  const Bifurcation& fold =
      *std::min_element(folds.begin(), folds.end(), [](const Bifurcation& a, const Bifurcation& b) {
        return std::fabs(a.at.parameter(Parameter::alpha) - 1.2777) <
               std::fabs(b.at.parameter(Parameter::alpha) - 1.2777);
      });
  REQUIRE(std::fabs(fold.at.parameter(Parameter::alpha) - 1.2777) < 1e-3);
  const double alpha = fold.at.parameter(Parameter::alpha);
  INFO("fold at alpha = " << alpha << ", y* = " << fold.at.z.y);
  const std::size_t below = gaits_near(810.0, alpha - 1e-6, 14000.0, fold.at.z.y, 1e-2).size();
  const std::size_t above = gaits_near(810.0, alpha + 1e-6, 14000.0, fold.at.z.y, 1e-2).size();
  INFO(below << " gaits below, " << above << " above");
  CHECK(below + above == 2);
  CHECK(below * above == 0);
}

TEST_CASE("Every point of a Neimark-Sacker curve in (alpha, E) satisfies its defining system to 1e-9",
          "[numeric][continuation][curves]") {
  // From the Neimark-Sacker point at 839 J, followed in (alpha, E) over 830 to 840 J. Curve points
  // to 1e-9 need the corrector's exact (variational) Jacobian.
  const std::vector<Bifurcation> ns = of_kind(at_839(1.0), BifurcationKind::neimark_sacker);
  REQUIRE(!ns.empty());
  const Bifurcation& b = ns.front();
  const auto [settings, energy] = map_point(b.at);
  const ParameterBox box = alpha_energy_box(830.0, 840.0);
  CurveOptions o;
  o.max_points = 30;
  const std::optional<BoundaryCurve> curve = follow_curve(settings, energy, b, box, o);
  REQUIRE(curve);
  REQUIRE(curve->points.size() > 5);
  double lowest = energy;
  bool through_start = false;
  for (const CurveSample& p : curve->points) {
    const GaitSample& g = p.gait;
    INFO("alpha = " << g.parameter(Parameter::alpha) << ", E = " << g.parameter(Parameter::energy));
    CHECK(fixed_point_residual(g) < 1e-9);
    const Eigen::Matrix2d j = jacobian_at(g);
    CHECK(std::fabs(j.determinant() - 1.0) < 1e-9);
    CHECK(j.trace() * j.trace() < 4.0 * j.determinant());
    lowest = std::min(lowest, g.parameter(Parameter::energy));
    through_start = through_start ||
                    (std::fabs(g.parameter(Parameter::alpha) - b.at.parameter(Parameter::alpha)) < 1e-7 &&
                     std::fabs(g.parameter(Parameter::energy) - energy) < 1e-7);
  }
  CHECK(through_start);
  // It stays in the box, and an end on its edge lies on the edge.
  for (const CurveSample& p : curve->points) {
    for (int k = 0; k < 2; ++k) {
      const double v = p.gait.parameter(box.parameters[k]);
      CHECK(v >= box.min[k] - 1e-9);
      CHECK(v <= box.max[k] + 1e-9);
    }
  }
  for (int side = 0; side < 2; ++side) {
    if (curve->ends[side] != EndReason::range_start && curve->ends[side] != EndReason::range_end) continue;
    const GaitSample& g = (side == 0 ? curve->points.front() : curve->points.back()).gait;
    double distance = 1.0;
    for (int k = 0; k < 2; ++k) {
      const double v = g.parameter(box.parameters[k]);
      distance = std::min({distance, std::fabs(v - box.min[k]) / continuation_scale(box.parameters[k]),
                           std::fabs(v - box.max[k]) / continuation_scale(box.parameters[k])});
    }
    CHECK(distance < 1e-9);
  }
  // A curve in two parameters: the energy changes along it.
  CHECK(lowest < energy - 1.0);
}

TEST_CASE(
    "A fold curve in (alpha, E) that runs into a tangential touchdown ends there, through the second "
    "fold, and the touchdown's curve goes on to a Neimark-Sacker point",
    "[numeric][continuation][curves][heavy]") {
  // The fold at 810 J near alpha = 1.2777 has a curve that turns in energy near 802 J and comes
  // back to 810 J at the family's second fold near alpha = 1.3034, beside the family's end where
  // its touchdown becomes tangential. Towards that end the test function varies over ever
  // shorter distances; the curve ends where |vy| at touchdown falls to kTangentialTouchdown.
  const Families& f = at_810(1.0);
  std::vector<Bifurcation> folds = of_kind(f, BifurcationKind::fold);
  const auto alpha_of = [](const Bifurcation& b) { return b.at.parameter(Parameter::alpha); };
  const auto near = [&](double alpha) {
    return *std::min_element(folds.begin(), folds.end(), [&](const Bifurcation& a, const Bifurcation& b) {
      return std::fabs(alpha_of(a) - alpha) < std::fabs(alpha_of(b) - alpha);
    });
  };
  const Bifurcation first = near(1.2777);
  const Bifurcation second = near(1.3034);
  REQUIRE(std::fabs(alpha_of(first) - 1.2777) < 1e-3);
  REQUIRE(std::fabs(alpha_of(second) - 1.3034) < 1e-3);
  const auto [settings, energy] = map_point(first.at);
  const ParameterBox box = alpha_energy_box(800.0, 840.0);
  CurveOptions o;
  o.continuation.tolerance = 1e-9; // gait_atlas's with the variational Jacobian (atlas_options)
  const std::optional<BoundaryCurve> curve = follow_curve(settings, energy, first, box, o);
  REQUIRE(curve);
  CHECK(static_cast<int>(curve->points.size()) < o.max_points);
  INFO("ends " << end_reason_name(curve->ends[0]) << " | " << end_reason_name(curve->ends[1]) << ", "
               << curve->points.size() << " points, from alpha = " << alpha_of(first));
  const auto side = std::find(curve->ends.begin(), curve->ends.end(), EndReason::tangential_touchdown);
  REQUIRE(side != curve->ends.end());
  const GaitSample& end =
      side == curve->ends.begin() ? curve->points.front().gait : curve->points.back().gait;
  const auto [end_settings, end_energy] = map_point(end);
  CHECK(std::fabs(std::fabs(stride(end_settings, end_energy, end.z).touchdown_vy) - kTangentialTouchdown) <
        1e-8);
  // Each point a fold, and the second fold lies on the curve (corrected onto it from the
  // curve's interpolant at its alpha, within kSameFamily).
  for (const CurveSample& p : curve->points) {
    const GaitSample& g = p.gait;
    INFO("alpha = " << g.parameter(Parameter::alpha) << ", E = " << g.parameter(Parameter::energy));
    CHECK(fixed_point_residual(g) < 1e-9);
    CHECK(std::fabs((jacobian_at(g) - Eigen::Matrix2d::Identity()).determinant()) < 1e-8);
  }
  const auto [second_settings, second_energy] = map_point(second.at);
  const std::optional<BifurcationSystem<>> system =
      curve_system(second_settings, second_energy, second, box, o);
  REQUIRE(system);
  CHECK(on_boundary_curve(*curve, *system, curve_unknowns(*system, second), o.continuation));

  // The stable gaits beside the fold curve's end end there too, where their touchdown becomes
  // tangential: the touchdown's curve goes on from it at |vy| = kTangentialTouchdown while its
  // gaits are stable, up to where they stop being so.
  const std::vector<Bifurcation> next = continuing_starts(*curve, side == curve->ends.begin() ? 0 : 1);
  REQUIRE(next.size() == 1);
  CHECK(next[0].kind == BifurcationKind::end);
  CHECK(next[0].end == EndReason::tangential_touchdown);
  const std::optional<BoundaryCurve> touchdown = follow_curve(end_settings, end_energy, next[0], box, o);
  REQUIRE(touchdown);
  REQUIRE(touchdown->points.size() > 3);
  CHECK(touchdown->kind == BifurcationKind::end);
  CHECK(touchdown->end == EndReason::tangential_touchdown);
  CHECK(touchdown->ends == std::array{EndReason::end_becomes_unstable, EndReason::end_becomes_unstable});
  double low = end_energy;
  double high = end_energy;
  for (std::size_t i = 0; i < touchdown->points.size(); ++i) {
    const GaitSample& g = touchdown->points[i].gait;
    const auto [s, e] = map_point(g);
    INFO("alpha = " << g.parameter(Parameter::alpha) << ", E = " << e);
    CHECK(fixed_point_residual(g) < 1e-9);
    CHECK(std::fabs(std::fabs(stride(s, e, g.z).touchdown_vy) - kTangentialTouchdown) < 1e-8);
    const double modulus = eigenpairs(jacobian_at(g)).max_modulus;
    if (i == 0 || i + 1 == touchdown->points.size()) {
      CHECK(std::fabs(modulus - 1.0) < 1e-8);
    } else {
      CHECK(modulus < 1.0);
    }
    low = std::min(low, e);
    high = std::max(high, e);
  }
  // One end is the fold curve's (an eigenvalue +1), the other a Neimark-Sacker point (a complex
  // pair on the unit circle), whose curve goes on from it.
  const GaitSample& far =
      std::fabs(touchdown->points.front().gait.parameter(Parameter::energy) - end_energy) >
              std::fabs(touchdown->points.back().gait.parameter(Parameter::energy) - end_energy)
          ? touchdown->points.front().gait
          : touchdown->points.back().gait;
  const Eigen::Matrix2d j = jacobian_at(far);
  CHECK(std::fabs(j.determinant() - 1.0) < 1e-8);
  CHECK(complex_pair(j));
  CHECK(high - low > 1.0);
  const int far_side = &far == &touchdown->points.front().gait ? 0 : 1;
  const std::vector<Bifurcation> after = continuing_starts(*touchdown, far_side);
  REQUIRE(after.size() == 1);
  CHECK(after[0].kind == BifurcationKind::neimark_sacker);
}

TEST_CASE("A Neimark-Sacker curve ends where its pair turns real at +1 and the branch point's curve goes on",
          "[numeric][continuation][curves][heavy]") {
  // The symmetric family's Neimark-Sacker curve from 839 J runs down in energy to a 1:1 strong
  // resonance near 812.9 J, alpha 1.231: both eigenvalues at +1, on the symmetric family's
  // branch-point curve, along which the bound of stable gaits goes on.
  const std::vector<Bifurcation> ns = of_kind(at_839(1.0), BifurcationKind::neimark_sacker);
  REQUIRE(!ns.empty());
  const auto [settings, energy] = map_point(ns.front().at);
  const ParameterBox box = alpha_energy_box(810.0, 840.0);
  CurveOptions o;
  o.continuation.tolerance = 1e-9; // gait_atlas's with the variational Jacobian (atlas_options)
  o.max_points = 60;
  const std::optional<BoundaryCurve> curve = follow_curve(settings, energy, ns.front(), box, o);
  REQUIRE(curve);
  INFO("ends " << end_reason_name(curve->ends[0]) << " | " << end_reason_name(curve->ends[1]) << ", "
               << curve->points.size() << " points");
  const auto side = std::find(curve->ends.begin(), curve->ends.end(), EndReason::strong_resonance);
  REQUIRE(side != curve->ends.end());
  const int s = side == curve->ends.begin() ? 0 : 1;
  const GaitSample& end = s == 0 ? curve->points.front().gait : curve->points.back().gait;
  INFO("alpha = " << end.parameter(Parameter::alpha) << ", E = " << end.parameter(Parameter::energy));
  CHECK(end.parameter(Parameter::energy) < 820.0);
  const Eigen::Matrix2d j = jacobian_at(end);
  CHECK(std::fabs(j.determinant() - 1.0) < 1e-8);
  CHECK(std::fabs(j.trace() - 2.0) < 1e-8);
  CHECK(std::fabs((j - Eigen::Matrix2d::Identity()).determinant()) < 1e-8);
  const std::vector<Bifurcation> next = continuing_starts(*curve, s);
  REQUIRE(next.size() == 2);
  CHECK(next[0].kind == BifurcationKind::fold);
  REQUIRE(next[1].kind == BifurcationKind::branch_point);
  // The branch point's curve passes through the resonance: its points satisfy P(z) = z and
  // det(J - I) = 0 on the symmetric family (vy* = 0), from the resonance on.
  const auto [end_settings, end_energy] = map_point(next[1].at);
  CurveOptions first_points = o;
  first_points.max_points = 6;
  const std::optional<BoundaryCurve> branch =
      follow_curve(end_settings, end_energy, next[1], box, first_points);
  REQUIRE(branch);
  REQUIRE(branch->points.size() > 2);
  double nearest = 1.0;
  for (const CurveSample& p : branch->points) {
    const GaitSample& g = p.gait;
    INFO("alpha = " << g.parameter(Parameter::alpha) << ", E = " << g.parameter(Parameter::energy));
    CHECK(fixed_point_residual(g) < 1e-9);
    CHECK(g.z.vy == 0.0);
    CHECK(std::fabs((jacobian_at(g) - Eigen::Matrix2d::Identity()).determinant()) < 1e-8);
    nearest = std::min(nearest, std::hypot((g.parameter(Parameter::alpha) - end.parameter(Parameter::alpha)) /
                                               continuation_scale(Parameter::alpha),
                                           (g.parameter(Parameter::energy) - end_energy) /
                                               continuation_scale(Parameter::energy)));
  }
  CHECK(nearest < 1e-6);
}

TEST_CASE(
    "Stable asymmetric gaits at 830 J end where their stance leg grows to l0 within the stride, located",
    "[numeric][continuation]") {
  // The asymmetric family born at the symmetric family's branch point near alpha = 1.2332 is
  // stable up to alpha = 1.2975, where its stance leg reaches l0 (to within kLegLengthMargin)
  // 0.1 s after the VLO; beyond, the leg leaves the ground (flight).
  const Families f = trace(830.0, 1.27, 14000.0, kAlphaMin, kAlphaMax, 1.0);
  const auto it = std::find_if(f.bifurcations.begin(), f.bifurcations.end(), [](const Bifurcation& b) {
    return b.kind == BifurcationKind::end && b.end == EndReason::reaches_l0 && b.at.stable &&
           b.family == FamilyKind::asymmetric;
  });
  REQUIRE(it != f.bifurcations.end());
  const GaitSample& g = it->at;
  const auto [s, e] = map_point(g);
  INFO("end at alpha = " << g.parameter(Parameter::alpha) << ", y* = " << g.z.y << ", vy* = " << g.z.vy);
  CHECK(std::fabs(g.z.vy) > 0.1);
  CHECK(g.z.y < 0.97); // the VLO far below l0: the leg is longest within the stride
  CHECK(fixed_point_residual(g) < 1e-9);
  CHECK(std::fabs(longest_lead(s, e, g.z) - (ModelParameters{}.leg_length - kLegLengthMargin)) < 1e-9);
  CHECK(stride(s, e, {g.z.y + 1e-4, g.z.vy}).status == Status::flight);
}

TEST_CASE(
    "A family of stable gaits that reaches l0 ends kLegLengthMargin below it, located, and so does the "
    "end's curve, up to where its gaits stop being stable",
    "[numeric][continuation][curves][heavy]") {
  // At 839 J the symmetric family's stable gaits reach l0 near alpha = 1.19 (a stride from above
  // l0 fails at once, so the end lies kLegLengthMargin below it); the stance leg is longest at
  // the VLO there.
  const Families& f = at_839(1.0);
  const auto it = std::find_if(f.bifurcations.begin(), f.bifurcations.end(), [](const Bifurcation& b) {
    return b.kind == BifurcationKind::end && b.end == EndReason::reaches_l0 && b.at.stable;
  });
  REQUIRE(it != f.bifurcations.end());
  const Bifurcation& b = *it;
  const double l0 = ModelParameters{}.leg_length;
  INFO("end at alpha = " << b.at.parameter(Parameter::alpha) << ", y* = " << b.at.z.y);
  CHECK(std::fabs(b.at.z.y - (l0 - kLegLengthMargin)) < 1e-9);
  CHECK(fixed_point_residual(b.at) < 1e-9);
  CHECK(starts_boundary(b));

  const auto [settings, energy] = map_point(b.at);
  const ParameterBox box = alpha_energy_box(800.0, 840.0);
  CurveOptions o;
  o.continuation.tolerance = 1e-9; // gait_atlas's (atlas_options)
  const std::optional<BoundaryCurve> curve = follow_curve(settings, energy, b, box, o);
  REQUIRE(curve);
  REQUIRE(curve->points.size() > 3);
  INFO("ends " << end_reason_name(curve->ends[0]) << " | " << end_reason_name(curve->ends[1]) << ", "
               << curve->points.size() << " points");
  double low = energy;
  for (const CurveSample& p : curve->points) {
    const GaitSample& g = p.gait;
    INFO("alpha = " << g.parameter(Parameter::alpha) << ", E = " << g.parameter(Parameter::energy));
    CHECK(fixed_point_residual(g) < 1e-9);
    CHECK(std::fabs(g.z.y - (l0 - kLegLengthMargin)) < 1e-9);
    low = std::min(low, g.parameter(Parameter::energy));
  }
  CHECK(low < energy - 1.0);
  // Where its gaits stop being stable, an eigenvalue reaches +1 (it meets the branch-point
  // curve), and the curves of a fold and a branch point are tried from there.
  const auto unstable = std::find(curve->ends.begin(), curve->ends.end(), EndReason::end_becomes_unstable);
  REQUIRE(unstable != curve->ends.end());
  const int side = unstable == curve->ends.begin() ? 0 : 1;
  const GaitSample& end = side == 0 ? curve->points.front().gait : curve->points.back().gait;
  CHECK(std::fabs((jacobian_at(end) - Eigen::Matrix2d::Identity()).determinant()) < 1e-8);
  const std::vector<Bifurcation> next = continuing_starts(*curve, side);
  REQUIRE(next.size() == 2);
  CHECK(next[0].kind == BifurcationKind::fold);
  CHECK(next[1].kind == BifurcationKind::branch_point);
}
