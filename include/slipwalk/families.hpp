#pragma once
/// \file
/// Families of gaits in one parameter: each followed by pseudo-arclength continuation
/// (continuation.hpp) from a fixed point both ways, with its bifurcations detected by sign
/// changes of their test functions between neighbouring points (bifurcations.hpp) and located
/// on the curve by the Illinois method, its ends found with their reasons, and new families
/// started where they are born:
///
///   at a branch point of the symmetric family, the asymmetric family that crosses it: the
///     point of the crossing family with vy = +offset, and the one with vy = -offset (both
///     found by Newton on P(z) = z with vy fixed, which the symmetric family, all at vy = 0,
///     cannot satisfy), each continued away from the crossing; the two halves are one family
///     through the branch point, whose gaits on one side are the time-reversed mirror images
///     (y*, -vy*) of those on the other (gait_system.hpp);
///   at a branch point of an asymmetric family with vy* = 0, the symmetric family it crosses;
///   at a flip, the period-two family: the fixed point of P o P at amplitude `offset` along
///     the eigenvector of -1, found by Newton in the hyperplane normal to that eigenvector's
///     part orthogonal to the period-one family (which it therefore does not meet nearby),
///     continued away from the period-one family. Its own flips are reported, not followed.
///
/// A family ends where its parameter leaves its range (located on the bound), where y*
/// reaches l0 or the touchdown height l0 sin(alpha) (located), where a stride of the map fails
/// (its status says how: flight, backward, vlo_in_double_support, ...; located to the step
/// control's smallest step), where the stride's contact sequence changes, where a period-two
/// family meets the period-one family again, or where it closes on itself.
///
/// A start that lies on a family already followed (of the same kind, within kSameFamily of the
/// family's point at the same parameter, found by correcting the family's interpolant there
/// onto it) is not followed again: each family is reported once.
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <slipwalk/bifurcations.hpp>
#include <slipwalk/continuation.hpp>
#include <slipwalk/gait_system.hpp>
#include <slipwalk/stride_map.hpp>

namespace slipwalk {

/// A point of a family, as the files and the JSON report it.
struct GaitSample {
  std::array<double, kParameterCount> parameters{};  ///< the map point, by index_of [their units]
  VloState z;                                        ///< [m, m/s]; period two: the orbit's first VLO
  std::array<std::complex<double>, 2> eigenvalues{}; ///< of d(P^period)/dz, largest modulus first
  double max_modulus = 0.0;
  bool stable = false;
  bool near_bifurcation = false; ///< an eigenvalue within kNearBifurcation of a bifurcation value
  double arclength = 0.0;        ///< along the family, in the scaled unknowns
  double step_length = 0.0;      ///< of the first stride [m]
  double step_time = 0.0;        ///< of the first stride, VLO to VLO [s]

  double parameter(Parameter p) const { return parameters[index_of(p)]; }
};

inline GaitSample sample_of(const GaitValue& v, double arclength) {
  GaitSample s;
  for (Parameter p : kParameters) s.parameters[index_of(p)] = parameter_value(v.settings, v.energy, p);
  s.z = v.z;
  const Eigenpairs e = eigenpairs(v.map_jacobian);
  s.eigenvalues = e.values;
  s.max_modulus = e.max_modulus;
  s.stable = e.ok && e.max_modulus < 1.0;
  s.near_bifurcation = bifurcation_distance(e.values) < kNearBifurcation;
  s.arclength = arclength;
  s.step_length = v.stride.step_length;
  s.step_time = v.stride.step_time;
  return s;
}

/// A located bifurcation, or an end of a family.
struct Bifurcation {
  BifurcationKind kind = BifurcationKind::end;
  EndReason end = EndReason::none;           ///< for an end: why
  Status status = Status::running;           ///< for an end where a stride fails: its status
  std::string reason;                        ///< what happens there, in words, with the details
  FamilyKind family = FamilyKind::symmetric; ///< of the family it was located on
  int branch = -1;                           ///< that family's index
  GaitSample at;
  double test_value = 0.0; ///< the located test function's value (0 for ends)
};

/// Whether bifurcation b bounds stable gaits where it was located (see stability_margin).
inline bool bounds_stable_gaits(const Bifurcation& b) {
  Eigen::Matrix2d j = Eigen::Matrix2d::Zero();
  // J is not kept, but its eigenvalues are, and the margins are functions of them.
  const std::complex<double> l1 = b.at.eigenvalues[0];
  const std::complex<double> l2 = b.at.eigenvalues[1];
  const double trace = (l1 + l2).real();
  const double det = (l1 * l2).real();
  j << trace, -det, 1.0, 0.0; // the companion matrix: the same trace and determinant
  if (b.kind == BifurcationKind::end) return b.at.stable;
  return stability_margin(b.kind)(j) > 0.0;
}

/// A family of gaits in one parameter: its curve of the continuation's unknowns (where a later
/// start is checked against the family) and what the files record of its points.
struct Branch : SampledCurve {
  FamilyKind kind = FamilyKind::symmetric;
  Parameter parameter = Parameter::alpha;
  std::vector<GaitSample> points; ///< in order of arclength
  int parent = -1;                ///< the family it was born from, or -1 for one started from a gait
};

/// A start of a family closer than this to a family already followed, at the same parameter,
/// is on it [m, m/s]. Families of one kind meet only at bifurcations, where each is followed
/// from one start anyway; two gaits this close at one parameter are one gait.
inline constexpr double kSameFamily = 1e-6;

/// How far [m, m/s] the interpolant between a family's points may be from the family: a start
/// nearer than this to it is corrected onto the family at the start's parameter and compared
/// there (the interpolant's own error, some h^4 / 384 at steps h up to 0.1 in the scaled
/// unknowns, is far above kSameFamily).
inline constexpr double kNearFamily = 1e-4;

/// Where a gait is on a family or a bifurcation curve, and where a walk closes on itself.
inline constexpr Closeness kGaitCloseness{kNearFamily, kSameFamily};

struct FamilyOptions {
  Parameter parameter = Parameter::alpha;
  double min = 0.0; ///< range of the parameter [its units]
  double max = 0.0;
  ContinuationOptions continuation;
  DerivativeOptions derivatives;
  /// vy [m/s] of the first point of an asymmetric family off a branch point; amplitude along
  /// the eigenvector [m, m/s] of the first period-two point off a flip.
  double branch_offset = 1e-4;
  double flip_offset = 1e-3;
  bool switch_branches = true; ///< follow the families born at branch points and flips
  /// Only those born where a stable gait loses its stability (the region's curves need no others).
  bool switch_only_at_stability_boundaries = false;
  int max_branches = 64;
  int max_points = 400; ///< of one family
};

/// Every family followed and every bifurcation located on them.
struct Families {
  std::vector<Branch> branches;
  std::vector<Bifurcation> bifurcations;
};

/// Where a touchdown's vertical velocity is this close to 0 [m/s], it is nearly tangential: a
/// family that ends there ends for that reason, and a bifurcation curve ends there (its test
/// function's gradient, from differences of the map's derivatives, which grow like 1/vy, is no
/// longer resolved beyond).
inline constexpr double kTangentialTouchdown = 1e-2;

/// A family ends, and an end's curve lies, where the stance leg's longest is this far below l0
/// [m]: a stride from a VLO above l0 fails at once (jumped), and one whose leg grows past l0
/// fails with flight, so that the map's differences need room beside the edge, which lies
/// within this of it (6e-5 rad in alpha at 840 J).
inline constexpr double kLegLengthMargin = 1e-5;

/// l0 - kLegLengthMargin less the stance leg's longest over the stride of gait v (both strides
/// of a period-two gait): positive while walking goes on. At the VLOs the leg is vertical, y
/// long (where y reaches l0, a stride fails at once: jumped); under the physical rules a leg
/// that grows to l0 within the stride leaves the ground (flight, whose guard l0 - l_lead it
/// then touches tangentially: at 830 J the stable asymmetric gaits end so), and its interior
/// maxima count too (longest_lead, a stride of its own: the map's run does not follow the leg,
/// and the lockstep lanes that run it could not). On a symmetric gait the leg is at an extremum
/// at the VLO, so that the two are one edge, whose maximum moves off the VLO as gaits become
/// asymmetric.
template <class Walkers>
double stance_margin(const GaitSystem<Walkers>& system, const GaitValue& v) {
  double longest = std::max(v.z.y, v.stride.next.y);
  if (system.kind == FamilyKind::period_two) longest = std::max(longest, v.second.next.y);
  if (active(rule_of(Guard::flight), Phase::single_after_vlo, v.settings.rules)) {
    longest = std::max(longest, longest_lead(v.settings, v.energy, v.z, system.walkers));
    if (system.kind == FamilyKind::period_two)
      longest = std::max(longest, longest_lead(v.settings, v.energy, v.stride.next, system.walkers));
  }
  return v.settings.model.leg_length - kLegLengthMargin - longest;
}

/// |vy| at the touchdown of a gait's stride less kTangentialTouchdown: positive where the
/// touchdown is not nearly tangential.
inline double tangential_margin(const GaitValue& v) {
  return std::fabs(v.stride.touchdown_vy) - kTangentialTouchdown;
}

namespace detail {

using GaitPoint = CurvePoint<GaitValue>;

/// Unknowns of the symmetric or period-two system from an asymmetric one's (y, vy, q) and back.
inline Eigen::VectorXd convert_unknowns(const Eigen::VectorXd& x, FamilyKind from, FamilyKind to) {
  const bool from_pinned = from == FamilyKind::symmetric;
  const bool to_pinned = to == FamilyKind::symmetric;
  if (from_pinned == to_pinned) return x;
  const Eigen::Index q = x.size() - (from_pinned ? 1 : 2);
  Eigen::VectorXd out(to_pinned ? 1 + q : 2 + q);
  if (to_pinned) {
    out << x(0), x.tail(q);
  } else {
    out << x(0), 0.0, x.tail(q);
  }
  return out;
}

inline std::string format_number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", v);
  return text;
}

/// Why something ends, as the files and the words report it.
struct Ending {
  EndReason end = EndReason::none;
  Status status = Status::running;
  std::string detail; ///< appended to end_reason_text in the words

  std::string words() const {
    std::string w(end_reason_text(end));
    if (end == EndReason::stride_fails) w += ": " + std::string(status_name(status));
    return detail.empty() ? w : w + " (" + detail + ")";
  }
};

/// Why a walk along a curve ended where no further step succeeded: `failure` is the value of
/// the last failed evaluation (walk_curve).
template <class Value>
Ending failure_ending(const Value& failure) {
  if (failure.ok) return {EndReason::no_convergence, Status::running, {}};
  if (failure.status == Status::ok) return {EndReason::stencil_fails, Status::running, {}};
  return {EndReason::stride_fails, failure.status, {}};
}

/// What the stride of a family's gait `g` at its end shows, if anything: its height at l0, or
/// a touchdown that only just happens (and the sensitivity it causes).
inline std::optional<Ending> end_diagnosis(const GaitValue& g) {
  if (g.settings.model.leg_length - g.z.y < 1e-4) {
    return Ending{EndReason::reaches_l0, Status::running, "y* = " + format_number(g.z.y) + " m"};
  }
  if (tangential_margin(g) < 0.0) {
    return Ending{EndReason::tangential_touchdown, Status::running,
                  "vy = " + format_number(g.stride.touchdown_vy) + " m/s at touchdown, |lambda| = " +
                      format_number(eigenpairs(g.map_jacobian).max_modulus)};
  }
  return std::nullopt;
}

/// Why a family ends where no further step succeeded after its gait `last`: the diagnosis of
/// `last`, with the failure it causes, else the failure.
inline Ending family_ending(const GaitValue& failure, const GaitValue& last) {
  Ending e = failure_ending(failure);
  if (std::optional<Ending> d = end_diagnosis(last)) {
    d->status = e.status;
    d->detail += "; " + e.words();
    return *d;
  }
  return e;
}

} // namespace detail

/// Follows families of gaits in one parameter from starting fixed points, and the families
/// born on them (see the file comment).
template <class Walkers = Rk4Walkers>
class FamilyTracer {
 public:
  FamilyTracer(const WalkSettings& settings, double energy, const FamilyOptions& options,
               const Walkers& walkers = {})
      : settings_(settings), energy_(energy), o_(options), walkers_(walkers) {}

  /// Follows the family through the fixed point z at the tracer's map point with its
  /// parameter at `value`, unless it lies on one followed already; symmetric where
  /// |vy| < kSymmetric. Returns its branch index or -1.
  int follow(VloState z, double value) {
    const FamilyKind kind = std::fabs(z.vy) < kSymmetric ? FamilyKind::symmetric : FamilyKind::asymmetric;
    const GaitSystem<Walkers> system = system_of(kind);
    if (kind == FamilyKind::symmetric) z.vy = 0.0;
    WalkSettings s = settings_;
    double e = energy_;
    set_parameter(s, e, o_.parameter, value);
    return follow_both_ways(system, system.unknowns(z, s, e), -1);
  }

  /// The same at the tracer's own map point.
  int follow(VloState z) { return follow(z, parameter_value(settings_, energy_, o_.parameter)); }

  /// Follows the families born on those followed so far (and on those, in turn).
  void switch_branches() {
    for (std::size_t i = 0; i < result_.bifurcations.size(); ++i) {
      if (static_cast<int>(result_.branches.size()) >= o_.max_branches) return;
      // Copies: following a family appends to both lists.
      const Bifurcation b = result_.bifurcations[i];
      const LocatedPoint at = located_[i];
      if (o_.switch_only_at_stability_boundaries && !bounds_stable_gaits(b)) continue;
      if (b.kind == BifurcationKind::branch_point && b.family == FamilyKind::symmetric) {
        asymmetric_from_branch_point(at, b.branch);
      } else if (b.kind == BifurcationKind::branch_point && std::fabs(b.at.z.vy) < kSymmetric) {
        const GaitSystem<Walkers> symmetric = system_of(FamilyKind::symmetric);
        follow_both_ways(symmetric, detail::convert_unknowns(at.x, b.family, FamilyKind::symmetric),
                         b.branch);
      } else if (b.kind == BifurcationKind::flip && b.family != FamilyKind::period_two) {
        period_two_from_flip(at, b.family, b.branch);
      }
    }
  }

  const Families& families() const { return result_; }

  /// |vy| [m/s] below which a start is taken as symmetric.
  static constexpr double kSymmetric = 1e-9;

 private:
  struct LocatedPoint {
    Eigen::VectorXd x;
    Eigen::VectorXd tangent;
  };

  GaitSystem<Walkers> system_of(FamilyKind kind) const {
    return {settings_, energy_, kind, {o_.parameter}, o_.derivatives, walkers_};
  }

  using Point = detail::GaitPoint;
  using Event = std::pair<Bifurcation, LocatedPoint>; // arclength in .at, from its walk's start

  // One walk along a family: its points, and what was located on the way.
  struct FamilyWalk {
    Walk<GaitValue> curve;
    std::vector<Event> events;
  };

  // The stance margin of a family's gaits, for Remembered.
  struct StanceMargin {
    const GaitSystem<Walkers>* system;
    double operator()(const Point& p) const { return stance_margin(*system, p.value); }
  };

  // The visitor of one walk along a family (walk_along): what a step from a to b reaches, each
  // end and bifurcation a named predicate of the step's points, and the events located.
  class StepJudge {
   public:
    StepJudge(const GaitSystem<Walkers>& system, const FamilyOptions& o, const ContinuationOptions& c,
              const Point& start)
        : system_(system),
          c_(c),
          qi_(system.size() - 1),
          q_min_(o.min / continuation_scale(o.parameter)),
          q_max_(o.max / continuation_scale(o.parameter)),
          touchdowns_(start.value.stride.touchdowns),
          takeoffs_(start.value.stride.takeoffs),
          height_(StanceMargin{&system}) {}

    Step operator()(Walk<GaitValue>& w, const Point& a, const Point& b, double step) {
      // Ends located on the curve: the first crossed ends the walk, after the bifurcations before it.
      FirstCrossing<GaitSystem<Walkers>, GaitValue, EndReason> ends(system_, a, step, c_);
      check_bounds(ends, a, b);
      if (ends.unresolved()) return Step::shorter;
      const double s = w.length();
      if (contact_sequence_changes(b)) {
        end_at({EndReason::contact_sequence_changes, Status::running,
                std::to_string(b.value.stride.touchdowns) + " touchdowns, " +
                    std::to_string(b.value.stride.takeoffs) + " take-offs a stride"},
               a, s);
        return Step::stop;
      }
      if (meets_period_one(b)) {
        w.add(b, s + step);
        end_at({EndReason::meets_period_one, Status::running, {}}, b, s + step);
        return Step::stop;
      }
      if (const double m = eigenpairs(b.value.map_jacobian).max_modulus; m > kDivergingModulus) {
        const std::optional<detail::Ending> d = detail::end_diagnosis(a.value);
        end_at(d ? *d
                 : detail::Ending{EndReason::derivative_diverges, Status::running,
                                  "|lambda| = " + detail::format_number(m)},
               a, s);
        return Step::stop;
      }
      if (jumps_onto_symmetric(b)) return Step::shorter;
      if (leaves_symmetric(b)) {
        end_at({EndReason::leaves_symmetric, Status::running, {}}, a, s);
        return Step::stop;
      }
      std::optional<Point>& end_point = ends.point();
      const double limit_s = end_point ? s + ends.along(*end_point) : s + step;
      locate_bifurcations(a, b, step, s, limit_s);
      if (end_point) {
        w.add(*end_point, limit_s);
        end_at({ends.reason(), Status::running, {}}, *end_point, limit_s);
        return Step::stop;
      }
      return Step::accept;
    }

    void end_at(const detail::Ending& e, const Point& p, double at_s) {
      add_event(BifurcationKind::end, e, e.words(), p, at_s, 0.0);
    }

    std::vector<Event> events() && { return std::move(events_); }

   private:
    double q_of(const Point& p) const { return p.x(qi_); }

    // Below the touchdown height a VLO with vy <= 0 never touches down (its guard never
    // becomes positive); rising, it does, so that is no end.
    static double touchdown_margin(const Point& p) {
      return p.value.z.y - p.value.settings.model.leg_length * std::sin(p.value.settings.touchdown_angle);
    }

    // The bounds of the walk, each f(point) > 0 inside: the parameter's range, y* at l0 (the
    // stance margin), and, falling, y* at the touchdown height.
    void check_bounds(FirstCrossing<GaitSystem<Walkers>, GaitValue, EndReason>& ends, const Point& a,
                      const Point& b) {
      ends.check(EndReason::range_end, q_max_ - q_of(a), q_max_ - q_of(b),
                 [&](const Point& p) { return q_max_ - q_of(p); });
      ends.check(EndReason::range_start, q_of(a) - q_min_, q_of(b) - q_min_,
                 [&](const Point& p) { return q_of(p) - q_min_; });
      const auto height = [&](const Point& p) { return height_(p); };
      ends.check(EndReason::reaches_l0, height(a), height(b), height);
      if (b.value.z.vy <= 0.0) {
        ends.check(EndReason::reaches_touchdown_height, touchdown_margin(a), touchdown_margin(b),
                   touchdown_margin);
      }
    }

    bool contact_sequence_changes(const Point& b) const {
      return b.value.stride.touchdowns != touchdowns_ || b.value.stride.takeoffs != takeoffs_;
    }

    // A period-two gait whose two VLOs coincide is a period-one gait.
    bool meets_period_one(const Point& b) const {
      return system_.kind == FamilyKind::period_two &&
             std::max(std::fabs(b.value.stride.next.y - b.value.z.y),
                      std::fabs(b.value.stride.next.vy - b.value.z.vy)) < kSameFamily;
    }

    // An asymmetric family crosses the symmetric one only at isolated branch points; a point
    // on it is a jump onto the symmetric family.
    bool jumps_onto_symmetric(const Point& b) const {
      return system_.kind == FamilyKind::asymmetric && std::fabs(b.value.z.vy) < FamilyTracer::kSymmetric;
    }

    // A symmetric gait whose stride is not a fixed point of the full map (vy free).
    bool leaves_symmetric(const Point& b) const {
      return system_.kind == FamilyKind::symmetric &&
             b.value.fixed_point_residual.cwiseAbs().maxCoeff() > 1e3 * c_.tolerance;
    }

    static auto determinant(BifurcationKind k) {
      return [k](const Point& p) { return determinant_test(k, p.value.map_jacobian); };
    }

    // The symmetric family's branch-point factor, its normal oriented by the tangent (y, q).
    static double symmetric_branch(const Point& p) {
      Eigen::VectorXd normal(2);
      normal << -p.tangent(1), p.tangent(0);
      return symmetric_branch_test(p.value, symmetric_normal(p.value, normal));
    }

    // Sign changes of the test functions on the step, each located, those before `limit_s` kept.
    void locate_bifurcations(const Point& a, const Point& b, double step, double s, double limit_s) {
      // A fold is located on det(J - I), which changes sign there with the tangent's parameter
      // component (for the symmetric family through its factor n_y).
      const bool turned = (a.tangent(qi_) > 0.0) != (b.tangent(qi_) > 0.0);
      if (turned)
        locate(BifurcationKind::fold, determinant(BifurcationKind::fold),
               "a real eigenvalue through +1; the family turns back", a, b, step, s, limit_s);
      if (system_.kind == FamilyKind::symmetric) {
        locate(BifurcationKind::branch_point, symmetric_branch,
               "a real eigenvalue through +1 without a turn: asymmetric gaits cross the symmetric family", a,
               b, step, s, limit_s);
      } else if (!turned) {
        locate(BifurcationKind::branch_point, determinant(BifurcationKind::branch_point),
               "a real eigenvalue through +1 without a turn: another family crosses this one", a, b, step, s,
               limit_s);
      }
      locate(BifurcationKind::flip, determinant(BifurcationKind::flip),
             "a real eigenvalue through -1: a period-two family is born", a, b, step, s, limit_s);
      locate(BifurcationKind::neimark_sacker, determinant(BifurcationKind::neimark_sacker),
             "a complex pair through the unit circle", a, b, step, s, limit_s);
    }

    template <class F>
    void locate(BifurcationKind k, F f, const char* words, const Point& a, const Point& b, double step,
                double s, double limit_s) {
      const double fa = f(a);
      const double fb = f(b);
      if ((fa > 0.0) == (fb > 0.0) || fa == 0.0) return;
      auto p = locate_along(system_, a, step, fa, fb, f, c_);
      if (!p) return;
      const double at_s = s + a.tangent.dot(p->x - a.x);
      if (at_s > limit_s) return;
      const Eigen::Matrix2d& j = p->value.map_jacobian;
      if (k == BifurcationKind::neimark_sacker && !complex_pair(j)) return; // a neutral saddle
      // A sign change that is not a zero of the determinant is a test function's jump where
      // the map's derivatives are no longer resolved (at a family's singular end).
      if (std::fabs(determinant_test(k, j)) > 1e-6 * (1.0 + j.norm())) return;
      add_event(k, {}, words, *p, at_s, determinant_test(k, j));
    }

    void add_event(BifurcationKind k, const detail::Ending& e, const std::string& words, const Point& p,
                   double at_s, double value) {
      Bifurcation b{k, e.end, e.status, words, system_.kind, -1, sample_of(p.value, at_s), value};
      events_.push_back({b, LocatedPoint{p.x, p.tangent}});
    }

    const GaitSystem<Walkers>& system_;
    const ContinuationOptions& c_;
    Eigen::Index qi_;
    double q_min_;
    double q_max_;
    int touchdowns_;
    int takeoffs_;
    Remembered<GaitValue, StanceMargin> height_;
    std::vector<Event> events_;
  };

  // One walk from `start` in its direction, its end located.
  FamilyWalk walk(const GaitSystem<Walkers>& system, const Point& start) const {
    ContinuationOptions c = o_.continuation;
    c.max_points = o_.max_points;
    StepJudge judge(system, o_, c, start);
    Walk<GaitValue> w = walk_along(system, start, c, kGaitCloseness, std::ref(judge));
    const Point& last = w.points.empty() ? start : w.points.back();
    if (w.end == WalkEnd::min_step)
      judge.end_at(detail::family_ending(w.failure, last.value), last, w.length());
    if (w.end == WalkEnd::max_points)
      judge.end_at({EndReason::max_points, Status::running, {}}, last, w.length());
    if (w.end == WalkEnd::closed) judge.end_at({EndReason::closes, Status::running, {}}, last, w.length());
    return {std::move(w), std::move(judge).events()};
  }

  // A corrected start with its tangent along `toward`.
  std::optional<Point> start_on(const GaitSystem<Walkers>& system, const Eigen::VectorXd& x0,
                                const Eigen::VectorXd& normal, const Eigen::VectorXd& toward) const {
    std::optional<Point> p = start_point(system, x0, normal, system.size() - 1, o_.continuation);
    if (p && p->tangent.dot(toward) < 0.0) p->tangent = -p->tangent;
    return p;
  }

  /// Whether x lies on a family of `kind` followed already (SampledCurve::contains).
  bool on_existing(FamilyKind kind, const Eigen::VectorXd& x) const {
    const GaitSystem<Walkers> system = system_of(kind);
    return std::any_of(result_.branches.begin(), result_.branches.end(), [&](const Branch& b) {
      return b.kind == kind && b.contains(system, x, x.size() - 1, kGaitCloseness, o_.continuation);
    });
  }

  // Appends the branch followed both ways from `start` (curve_order), with its events.
  int add_branch(FamilyKind kind, int parent, const Point& start, FamilyWalk backward, FamilyWalk forward) {
    Branch branch;
    branch.kind = kind;
    branch.parameter = o_.parameter;
    branch.parent = parent;
    const int index = static_cast<int>(result_.branches.size());
    const double offset = in_curve_order(start, backward.curve, forward.curve,
                                         [&](const Point& p, double s, double orientation) {
                                           branch.points.push_back(sample_of(p.value, s));
                                           branch.add(p, orientation);
                                         });
    const auto record = [&](FamilyWalk& w, double sign) {
      for (auto& [b, at] : w.events) {
        b.branch = index;
        b.at.arclength = offset + sign * b.at.arclength;
        result_.bifurcations.push_back(b);
        located_.push_back(at);
      }
    };
    record(backward, -1.0);
    record(forward, 1.0);
    result_.branches.push_back(std::move(branch));
    return index;
  }

  int follow_both_ways(const GaitSystem<Walkers>& system, const Eigen::VectorXd& x0, int parent) {
    if (on_existing(system.kind, x0)) return -1;
    Eigen::VectorXd fix_q = Eigen::VectorXd::Zero(system.size());
    fix_q(system.size() - 1) = 1.0;
    auto start = start_on(system, x0, fix_q, fix_q);
    if (!start) return -1;
    auto [backward, forward] =
        slipwalk::follow_both_ways(*start, [&](const Point& p) { return walk(system, p); });
    return add_branch(system.kind, parent, *start, std::move(backward), std::move(forward));
  }

  void asymmetric_from_branch_point(const LocatedPoint& at, int parent) {
    const GaitSystem<Walkers> system = system_of(FamilyKind::asymmetric);
    const Eigen::VectorXd x_bp =
        detail::convert_unknowns(at.x, FamilyKind::symmetric, FamilyKind::asymmetric);
    Eigen::VectorXd e_vy = Eigen::VectorXd::Zero(3);
    e_vy(1) = 1.0;
    std::array<std::optional<Point>, 2> halves;
    for (int side = 0; side < 2; ++side) {
      const double sign = side == 0 ? 1.0 : -1.0;
      Eigen::VectorXd x0 = x_bp;
      x0(1) = sign * o_.branch_offset;
      halves[side] = start_on(system, x0, e_vy, sign * e_vy);
      if (!halves[side] || on_existing(FamilyKind::asymmetric, halves[side]->x)) return;
    }
    // The crossing itself, as the asymmetric system's point between the halves.
    auto c = correct(system, x_bp, x_bp, halves[0]->tangent, o_.continuation);
    if (!c) return;
    const Point middle{c->first, c->second, halves[0]->tangent};
    FamilyWalk forward = walk(system, *halves[0]);
    FamilyWalk backward = walk(system, *halves[1]);
    // Each half starts branch_offset away from the crossing: put the half's start first.
    const auto prepend = [&](FamilyWalk& w, const Point& p) {
      const double d = (p.x - middle.x).norm();
      for (auto& e : w.events) e.first.at.arclength += d;
      w.curve.prepend(p, d);
    };
    prepend(forward, *halves[0]);
    prepend(backward, *halves[1]);
    add_branch(FamilyKind::asymmetric, parent, middle, std::move(backward), std::move(forward));
  }

  void period_two_from_flip(const LocatedPoint& at, FamilyKind family, int parent) {
    const GaitSystem<Walkers> system = system_of(FamilyKind::period_two);
    const Eigen::VectorXd x_f = detail::convert_unknowns(at.x, family, FamilyKind::asymmetric);
    const Eigen::VectorXd t_f = detail::convert_unknowns(at.tangent, family, FamilyKind::asymmetric);
    const GaitValue v = system_of(FamilyKind::asymmetric).evaluate(x_f);
    if (!v.ok) return;
    const Eigenpairs e = eigenpairs(v.map_jacobian);
    const int i = std::abs(e.values[0] + 1.0) < std::abs(e.values[1] + 1.0) ? 0 : 1;
    Eigen::VectorXd n = Eigen::VectorXd::Zero(3);
    n.head<2>() = e.vectors.col(i).real().normalized();
    n -= n.dot(t_f) * t_f;
    n.normalize();
    const Eigen::VectorXd x0 = x_f + o_.flip_offset * n;
    auto start = start_on(system, x0, n, n);
    if (!start || on_existing(FamilyKind::period_two, start->x)) return;
    // Also its other VLO: the orbit's second point lies on the family too.
    Eigen::VectorXd other = start->x;
    other(0) = start->value.stride.next.y;
    other(1) = start->value.stride.next.vy;
    if (on_existing(FamilyKind::period_two, other)) return;
    add_branch(FamilyKind::period_two, parent, *start, FamilyWalk{}, walk(system, *start));
  }

  WalkSettings settings_;
  double energy_;
  FamilyOptions o_;
  Walkers walkers_;
  Families result_;
  std::vector<LocatedPoint> located_; ///< where each of result_.bifurcations lies
};

} // namespace slipwalk
