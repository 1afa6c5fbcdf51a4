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

#include <slipwalk/gait_system.hpp>

namespace slipwalk {

enum class BifurcationKind : std::int8_t { fold, flip, neimark_sacker, branch_point, end };

/// Every kind, in value order: the `flag_values` of the atlas file.
inline constexpr std::array<BifurcationKind, 5> kBifurcationKinds{
    BifurcationKind::fold, BifurcationKind::flip, BifurcationKind::neimark_sacker,
    BifurcationKind::branch_point, BifurcationKind::end};

constexpr std::string_view bifurcation_kind_name(BifurcationKind k) {
  switch (k) {
  case BifurcationKind::fold: return "fold";
  case BifurcationKind::flip: return "flip";
  case BifurcationKind::neimark_sacker: return "neimark_sacker";
  case BifurcationKind::branch_point: return "branch_point";
  case BifurcationKind::end: return "end";
  }
  return "unknown";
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
