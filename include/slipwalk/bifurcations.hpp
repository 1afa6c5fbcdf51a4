#pragma once
/// \file
/// The bifurcations of a family of gaits and their test functions: smooth functions of a
/// point of the family, each zero where its bifurcation sits. With J = d(P^period)/dz:
///
///   fold            an eigenvalue through +1 and the family turns back in its parameter:
///                   det(J - I) = 0 where the tangent's parameter component changes sign
///   branch point    an eigenvalue through +1 without a turn, where another family crosses
///   flip            an eigenvalue through -1 (a period-two family is born): det(J + I) = 0
///   neimark_sacker  a complex pair through the unit circle: det(J) - 1 = 0 with
///                   tr(J)^2 < 4 det(J) (with real eigenvalues it is a neutral saddle,
///                   lambda_1 lambda_2 = 1, and no bifurcation)
///   end             the family leaves the walking region, with its reason
///
/// On a general family det(J - I) changes sign at folds and branch points alike; the
/// tangent's parameter component tells them apart (it changes sign at a fold only: the
/// determinant of the continuation's bordered Jacobian has the sign of det(J - I) times it,
/// and changes sign at a branch point only). On the symmetric family (vy pinned at 0, see
/// gait_system.hpp) the symmetry splits det(J - I) into one factor for each. There
/// M = [grad g; grad k] = sigma d n^T has rank one, so the columns of J - I belonging to y,
/// (J_11 - 1, J_21) = sigma d n_y, are parallel to d, and
///
///     det(J - I) = n_y beta,   beta = (M n) . (J_22 - 1, -J_12) = sigma (d_g (J_22 - 1) - d_k J_12).
///
/// n_y = 0 is a fold of the symmetric family (its normal has no y part: the family turns in
/// every parameter, and the eigenvector of +1 is (1, 0), symmetric); beta = 0 is a branch
/// point (J - I has rank one with [J - I | dP/dq]: another family crosses, and the eigenvector
/// of +1 has vy != 0, asymmetric). Each is a smooth test function of its own, with n oriented
/// along the family, so neither is taken for the other.
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdint>
#include <limits>
#include <string_view>

#include <slipwalk/enum_names.hpp>
#include <slipwalk/gait_system.hpp>

namespace slipwalk {

enum class BifurcationKind : std::int8_t { fold, flip, neimark_sacker, branch_point, end };

/// Every kind's name, in value order: the `flag_values` and `flag_meanings` of the atlas file.
inline constexpr EnumNames<BifurcationKind, 5> kBifurcationKindNames{{{
    {BifurcationKind::fold, "fold"},
    {BifurcationKind::flip, "flip"},
    {BifurcationKind::neimark_sacker, "neimark_sacker"},
    {BifurcationKind::branch_point, "branch_point"},
    {BifurcationKind::end, "end"},
}}};

inline constexpr std::array<BifurcationKind, 5> kBifurcationKinds = kBifurcationKindNames.values();

constexpr std::string_view bifurcation_kind_name(BifurcationKind k) { return kBifurcationKindNames(k); }

/// Why a family or a curve ends. The values are those written to files (`flag_values`).
enum class EndReason : std::int8_t {
  none = 0,                         ///< not an end: a bifurcation
  range_start = 1,                  ///< a parameter reaches the start of its range
  range_end = 2,                    ///< a parameter reaches the end of its range
  reaches_l0 = 3,                   ///< the stance leg reaches l0: at the VLO (y* = l0), or within the stride
  reaches_touchdown_height = 4,     ///< y* reaches l0 sin(alpha) with vy* <= 0: below it, no touchdown
  stride_fails = 5,                 ///< a stride fails (its status says how)
  stencil_fails = 6,                ///< a stride of the derivatives' difference stencil fails
  no_convergence = 7,               ///< the corrector does not converge at the smallest step
  tangential_touchdown = 8,         ///< the touchdown velocity goes to 0 and the map's derivative diverges
  contact_sequence_changes = 9,     ///< the stride's touchdowns and take-offs change
  meets_period_one = 10,            ///< a period-two family meets the period-one family
  closes = 11,                      ///< it closes on itself
  max_points = 12,                  ///< it has more points than are followed
  leaves_symmetric = 13,            ///< P_vy = 0 no longer holds on the symmetric family
  strong_resonance = 14,            ///< a Neimark-Sacker pair becomes real (1:1 or 1:2 resonance)
  stops_bounding_stable_gaits = 15, ///< the other eigenvalue leaves the unit circle: no stable gait beside it
  end_becomes_unstable = 16,        ///< the gait at a family's end becomes unstable
  derivative_diverges = 17,         ///< an eigenvalue exceeds kDivergingModulus
};

/// Every reason's name, in value order: the `flag_values` and `flag_meanings` of the atlas file.
inline constexpr EnumNames<EndReason, 18> kEndReasonNames{{{
    {EndReason::none, "none"},
    {EndReason::range_start, "range_start"},
    {EndReason::range_end, "range_end"},
    {EndReason::reaches_l0, "reaches_l0"},
    {EndReason::reaches_touchdown_height, "reaches_touchdown_height"},
    {EndReason::stride_fails, "stride_fails"},
    {EndReason::stencil_fails, "stencil_fails"},
    {EndReason::no_convergence, "no_convergence"},
    {EndReason::tangential_touchdown, "tangential_touchdown"},
    {EndReason::contact_sequence_changes, "contact_sequence_changes"},
    {EndReason::meets_period_one, "meets_period_one"},
    {EndReason::closes, "closes"},
    {EndReason::max_points, "max_points"},
    {EndReason::leaves_symmetric, "leaves_symmetric"},
    {EndReason::strong_resonance, "strong_resonance"},
    {EndReason::stops_bounding_stable_gaits, "stops_bounding_stable_gaits"},
    {EndReason::end_becomes_unstable, "end_becomes_unstable"},
    {EndReason::derivative_diverges, "derivative_diverges"},
}}};

inline constexpr std::array<EndReason, 18> kEndReasons = kEndReasonNames.values();

/// A family is not followed beyond gaits with an eigenvalue of this modulus: there a touchdown
/// becomes tangential (its vertical velocity goes to 0), the stride's sensitivity to its start
/// diverges like 1 / vy, and the steps of the continuation shrink without end.
inline constexpr double kDivergingModulus = 1e3;

constexpr std::string_view end_reason_name(EndReason r) { return kEndReasonNames(r); }

/// The sentence the JSON and the tables give for an end (its details follow it).
constexpr std::string_view end_reason_text(EndReason r) {
  switch (r) {
  case EndReason::none: return "";
  case EndReason::range_start: return "the parameter reaches the start of its range";
  case EndReason::range_end: return "the parameter reaches the end of its range";
  case EndReason::reaches_l0:
    return "the stance leg reaches l0 (at the VLO, y* = l0, or within the stride, where beyond it the leg "
           "would leave the ground: flight)";
  case EndReason::reaches_touchdown_height:
    return "y* reaches the touchdown height l0 sin(alpha) with vy* <= 0";
  case EndReason::stride_fails: return "a stride fails";
  case EndReason::stencil_fails: return "a stride of the derivatives' difference stencil fails";
  case EndReason::no_convergence: return "the corrector does not converge at the smallest step";
  case EndReason::tangential_touchdown: return "the touchdown becomes tangential";
  case EndReason::contact_sequence_changes: return "the contact sequence of the stride changes";
  case EndReason::meets_period_one: return "the period-two family meets the period-one family";
  case EndReason::closes: return "it closes on itself";
  case EndReason::max_points: return "it has more points than are followed";
  case EndReason::leaves_symmetric: return "vy* = 0 no longer holds on the symmetric family";
  case EndReason::strong_resonance:
    return "the eigenvalues on the unit circle become real (a strong resonance, where a fold or flip curve "
           "begins)";
  case EndReason::stops_bounding_stable_gaits:
    return "the other eigenvalue leaves the unit circle: no stable gait beside the curve";
  case EndReason::end_becomes_unstable: return "the gait at the end becomes unstable";
  case EndReason::derivative_diverges: return "an eigenvalue exceeds 1e3: the map's derivative diverges";
  }
  return "";
}

/// The determinant that vanishes at bifurcation `kind` (not `end`) of J = d(P^period)/dz:
/// det(J - I) for folds and branch points, det(J + I) for flips, det(J) - 1 for
/// Neimark-Sacker points.
inline double determinant_test(BifurcationKind kind, const Eigen::Matrix2d& j) {
  switch (kind) {
  case BifurcationKind::fold:
  case BifurcationKind::branch_point: return (j - Eigen::Matrix2d::Identity()).determinant();
  case BifurcationKind::flip: return (j + Eigen::Matrix2d::Identity()).determinant();
  case BifurcationKind::neimark_sacker: return j.determinant() - 1.0;
  case BifurcationKind::end: return 0.0;
  }
  return 0.0;
}

/// The unit normal n of the symmetric family at `v` over the pinned unknowns (y, q...),
/// oriented along `reference`, and M n = sigma d (see the file comment).
struct SymmetricNormal {
  Eigen::VectorXd n;
  Eigen::Vector2d image;
};

inline SymmetricNormal symmetric_normal(const GaitValue& v, const Eigen::VectorXd& reference) {
  const Eigen::MatrixXd m = pinned_rows(v);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(m, Eigen::ComputeFullV);
  Eigen::VectorXd n = svd.matrixV().col(0);
  if (n.dot(reference) < 0.0) n = -n;
  return {n, m * n};
}

/// beta: zero at a branch point of the symmetric family (see the file comment).
inline double symmetric_branch_test(const GaitValue& v, const SymmetricNormal& s) {
  const Eigen::Matrix2d& j = v.map_jacobian;
  return s.image(0) * (j(1, 1) - 1.0) - s.image(1) * j(0, 1);
}

/// Whether J has a complex pair (the Neimark-Sacker test function means something).
inline bool complex_pair(const Eigen::Matrix2d& j) {
  const double trace = j.trace();
  return trace * trace < 4.0 * j.determinant();
}

/// Positive while a curve of bifurcation `kind` bounds stable gaits, a function of J on the
/// curve: for a Neimark-Sacker point the discriminant 4 det(J) - tr(J)^2 (the pair is
/// complex); for a fold, branch point or flip, whose other eigenvalue is det(J) or -det(J),
/// 1 - det(J)^2; for an end, 1 - (largest modulus)^2.
inline auto stability_margin(BifurcationKind kind) {
  return [kind](const Eigen::Matrix2d& j) {
    switch (kind) {
    case BifurcationKind::neimark_sacker: return 4.0 * j.determinant() - j.trace() * j.trace();
    case BifurcationKind::end: {
      const double m = eigenpairs(j).max_modulus;
      return 1.0 - m * m;
    }
    default: return 1.0 - j.determinant() * j.determinant();
    }
  };
}

/// How close a gait is to a bifurcation: the smallest distance of an eigenvalue of J to +1,
/// to -1, or (for a complex pair) of its modulus to 1.
inline double bifurcation_distance(const std::array<std::complex<double>, 2>& eigenvalues) {
  double d = std::numeric_limits<double>::infinity();
  for (const std::complex<double>& l : eigenvalues) {
    d = std::min({d, std::abs(l - 1.0), std::abs(l + 1.0)});
    if (l.imag() != 0.0) d = std::min(d, std::fabs(std::abs(l) - 1.0));
  }
  return d;
}

/// A gait is reported as near a bifurcation when an eigenvalue lies this close to one (see
/// bifurcation_distance): there a parameter change of this order, times the eigenvalue's
/// rate, can create or merge gaits or change the verdict of stability.
inline constexpr double kNearBifurcation = 1e-3;

} // namespace slipwalk
