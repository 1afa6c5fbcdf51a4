#pragma once
/// \file
/// Fixed points of the stride map as the zeros of a system continuation can follow.
///
/// The unknowns are x = (y [m], vy [m/s], q_1, ...), q_i = p_i / scale(p_i) for the free
/// parameters p_i (continuation_scale), and the residual is one of:
///
///   symmetric    x = (y, q...):     d . (P_y(y, 0) - y, P_vy(y, 0))   (vy pinned at 0; d below)
///   asymmetric   x = (y, vy, q...): P(z) - z
///   period_two   x = (y, vy, q...): P(P(z)) - z                    (a fixed point of the two-stride map)
///
/// The symmetric family uses the model's time-reversal symmetry about the VLO: reversing time
/// and mirroring x takes a VLO state (y, vy) to (y, -vy). A gait whose trailing leg leaves the
/// ground at the touchdown angle is its own mirror image about the middle of double support,
/// so it passes its VLO with vy = 0 and returns to it: such symmetric gaits, one condition on
/// y for each parameter, form families of their own along which vy* stays 0. On them both
/// g = P_y(y, 0) - y and k = P_vy(y, 0) vanish, so their gradients over the pinned unknowns,
/// the rows of M = [grad g; grad k], are parallel: M = sigma d n^T, with d the direction in
/// which (g, k) leaves zero off the family and n the family's unit normal. Either of g and k
/// alone can be singular on the family (g is, at a branch point: its whole gradient vanishes
/// there), their combination d . (g, k), d taken from M at each point (the first left singular
/// vector), is not: its gradient is sigma n. Pinning vy = 0 keeps the continuation on the
/// symmetric family through a branch point where an asymmetric family crosses it, and makes that
/// point a regular point of the pinned system (J - I is singular there in a direction with
/// vy != 0). Which gait is the mirror image of an asymmetric one: reversed, a gait at touchdown
/// angle alpha whose trailing leg leaves the ground at angle beta is a gait at touchdown angle
/// beta (its take-offs become touchdowns and the reverse), through (y*, -vy*) (see
/// families.hpp).
///
/// Every derivative comes from stride_derivatives (stride_map.hpp): the rows [J - I | dP/dp],
/// for the two-stride map by the chain rule from two one-stride evaluations:
/// d(P o P)/dz = J(P(z)) J(z), d(P o P)/dp = J(P(z)) dP/dp(z) + dP/dp(P(z)).
#include <Eigen/Dense>
#include <cstdint>
#include <string_view>
#include <vector>

#include <slipwalk/enum_names.hpp>
#include <slipwalk/parameters.hpp>
#include <slipwalk/stride_map.hpp>

namespace slipwalk {

/// Which fixed points a family is made of.
enum class FamilyKind : std::int8_t { symmetric, asymmetric, period_two };

/// Every kind's name, in value order: the `flag_values` and `flag_meanings` of the atlas file.
inline constexpr EnumNames<FamilyKind, 3> kFamilyKindNames{{{
    {FamilyKind::symmetric, "symmetric"},
    {FamilyKind::asymmetric, "asymmetric"},
    {FamilyKind::period_two, "period_two"},
}}};

inline constexpr std::array<FamilyKind, 3> kFamilyKinds = kFamilyKindNames.values();

constexpr std::string_view family_kind_name(FamilyKind k) { return kFamilyKindNames(k); }

/// Strides of one gait of a family: 2 for period_two, else 1.
constexpr int period_of(FamilyKind k) { return k == FamilyKind::period_two ? 2 : 1; }

/// A gait system evaluated at one x.
struct GaitValue {
  bool ok = false;                 ///< every stride and derivative completed
  Status status = Status::running; ///< of the first stride that failed (ok where only the
                                   ///< derivatives' stencil failed)
  Eigen::VectorXd residual;        ///< F(x)
  Eigen::MatrixXd jacobian;        ///< F'(x) in the scaled unknowns
  WalkSettings settings;           ///< the map point
  double energy = 0.0;             ///< [J]
  VloState z;                      ///< the VLO state [m, m/s]
  Stride stride;                   ///< P(z)
  Stride second;                   ///< period_two: P(P(z))
  Eigen::Matrix2d map_jacobian = Eigen::Matrix2d::Zero(); ///< d(P^period)/dz
  /// [d(P^period)/dz - I | d(P^period)/dq]: both rows, every free parameter (scaled).
  Eigen::MatrixXd rows;
  /// The fixed-point residual P^period(z) - z, both components, also where vy is pinned.
  Eigen::Vector2d fixed_point_residual = Eigen::Vector2d::Zero();
};

/// M = [grad g; grad k] of a symmetric point: the rows of [J - I | dP/dq] without the vy column.
inline Eigen::MatrixXd pinned_rows(const GaitValue& v) {
  const Eigen::Index np = v.rows.cols() - 2;
  Eigen::MatrixXd m(2, 1 + np);
  m << v.rows.col(0), v.rows.rightCols(np);
  return m;
}

/// The fixed points of the stride map (symmetric, asymmetric or of period two) at the map point
/// (settings, energy), with `parameters` free.
template <class Walkers = Rk4Walkers>
struct GaitSystem {
  WalkSettings settings;
  double energy = 0.0;
  FamilyKind kind = FamilyKind::asymmetric;
  std::vector<Parameter> parameters;
  DerivativeOptions derivatives;
  Walkers walkers;
  /// Without them dP/dq is left zero (so are the residual's parameter columns): for callers
  /// that want J alone, which costs fewer strides by differences.
  bool parameter_derivatives = true;

  int state_size() const { return kind == FamilyKind::symmetric ? 1 : 2; }
  Eigen::Index size() const { return state_size() + static_cast<Eigen::Index>(parameters.size()); }

  /// x of the VLO state z at the map point (s, e).
  Eigen::VectorXd unknowns(VloState z, const WalkSettings& s, double e) const {
    Eigen::VectorXd x(size());
    x(0) = z.y;
    if (state_size() == 2) x(1) = z.vy;
    for (std::size_t i = 0; i < parameters.size(); ++i) {
      x(state_size() + i) = parameter_value(s, e, parameters[i]) / continuation_scale(parameters[i]);
    }
    return x;
  }

  /// The map point and VLO state of x.
  void map_point(const Eigen::VectorXd& x, WalkSettings& s, double& e, VloState& z) const {
    s = settings;
    e = energy;
    for (std::size_t i = 0; i < parameters.size(); ++i) {
      set_parameter(s, e, parameters[i], x(state_size() + i) * continuation_scale(parameters[i]));
    }
    z = {x(0), state_size() == 2 ? x(1) : 0.0};
  }

  /// The value of parameter p at x [its units].
  double parameter_at(const Eigen::VectorXd& x, Parameter p) const {
    WalkSettings s;
    double e = 0.0;
    VloState z;
    map_point(x, s, e, z);
    return parameter_value(s, e, p);
  }

  GaitValue evaluate(const Eigen::VectorXd& x) const {
    GaitValue v;
    map_point(x, v.settings, v.energy, v.z);
    ParameterSet free;
    if (parameter_derivatives) {
      for (Parameter p : parameters) free.set(index_of(p));
    }
    const StrideDerivatives first = stride_derivatives(v.settings, v.energy, v.z, free, derivatives, walkers);
    v.stride = first.stride;
    v.status = first.stride.status;
    if (!first.ok) return v;
    Eigen::Matrix2d j = first.dz;
    Eigen::MatrixXd dp(2, parameters.size());
    for (std::size_t i = 0; i < parameters.size(); ++i) {
      dp.col(i) = first.dp.col(index_of(parameters[i])) * continuation_scale(parameters[i]);
    }
    Eigen::Vector2d end(first.stride.next.y, first.stride.next.vy);
    if (kind == FamilyKind::period_two) {
      const StrideDerivatives second =
          stride_derivatives(v.settings, v.energy, first.stride.next, free, derivatives, walkers);
      v.second = second.stride;
      v.status = second.stride.status;
      if (!second.ok) return v;
      for (std::size_t i = 0; i < parameters.size(); ++i) {
        dp.col(i) = second.dz * dp.col(i) +
                    second.dp.col(index_of(parameters[i])) * continuation_scale(parameters[i]);
      }
      j = second.dz * j;
      end = {second.stride.next.y, second.stride.next.vy};
    }
    v.ok = true;
    v.map_jacobian = j;
    v.rows.resize(2, 2 + dp.cols());
    v.rows << j - Eigen::Matrix2d::Identity(), dp;
    const Eigen::Vector2d f = end - Eigen::Vector2d(v.z.y, v.z.vy);
    v.fixed_point_residual = f;
    if (kind == FamilyKind::symmetric) {
      const Eigen::MatrixXd m = pinned_rows(v);
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(m, Eigen::ComputeFullU);
      const Eigen::Vector2d d = svd.matrixU().col(0);
      v.residual = Eigen::VectorXd::Constant(1, d.dot(f));
      v.jacobian = d.transpose() * m;
    } else {
      v.residual.resize(2);
      v.residual << f(0), f(1); // element by element: GCC 12 warns of a vector load from f wrongly
      v.jacobian = v.rows;
    }
    return v;
  }
};

} // namespace slipwalk
