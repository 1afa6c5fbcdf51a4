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
#include <string_view>
#include <type_traits>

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
};

namespace detail {
struct NextVlo {
  Stride* out;
  template <class AnyWalker>
  void on_event(const AnyWalker&, const Event& e) {
    if (e.kind == EventKind::touchdown) ++out->touchdowns;
    if (e.kind == EventKind::takeoff) ++out->takeoffs;
    if (e.kind != EventKind::vlo) return;
    out->next = {e.state.y, e.state.vy};
    out->step_length = e.step_length;
    out->step_time = e.t;
  }
};
} // namespace detail

/// P(z): one stride from the VLO state `z` at energy `energy` [J]. Only `settings`' goal is
/// ignored (it is one stride).
template <class Walkers = Rk4Walkers>
Stride stride(const WalkSettings& settings, double energy, VloState z, const Walkers& walkers = {}) {
  WalkSettings one = settings;
  one.goal = {1, 0};
  Stride result;
  detail::NextVlo observer{&result};
  auto walker = walkers(one, energy, z);
  result.status = walker.run(observer);
  return result;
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
} // namespace detail

/// P at each of `zs`: RK4 walkers in one lockstep batch, other walkers one after the other.
template <std::size_t N, class Walkers = Rk4Walkers>
std::array<Stride, N> strides(const WalkSettings& settings, double energy, const std::array<VloState, N>& zs,
                              const Walkers& walkers = {}) {
  std::array<Stride, N> out{};
  if constexpr (std::is_same_v<Walkers, Rk4Walkers>) {
    WalkSettings one = settings;
    one.goal = {1, 0};
    std::size_t next = 0;
    Lockstep<kLanes, detail::MapJob>::run(
        [&](std::optional<detail::MapJob>& job) {
          if (next == N) return false;
          job.emplace(detail::MapJob{Walker(one, energy, zs[next]), detail::NextVlo{&out[next]}});
          ++next;
          return true;
        },
        [&](detail::MapJob& job) {
          const std::size_t i = static_cast<std::size_t>(job.observer.out - out.data());
          out[i].status = job.walker.status();
        });
  } else {
    for (std::size_t i = 0; i < N; ++i) out[i] = stride(settings, energy, zs[i], walkers);
  }
  return out;
}

/// dP/dz at z by central differences with step h (in m for y, m/s for vy); `ok` is false where
/// a stride of the stencil fails. The four strides of the stencil run as one lockstep batch.
template <class Walkers = Rk4Walkers>
StrideJacobian stride_jacobian(const WalkSettings& settings, double energy, VloState z, double h,
                               const Walkers& walkers = {}) {
  StrideJacobian j;
  const std::array<VloState, 4> stencil{VloState{z.y + h, z.vy}, VloState{z.y - h, z.vy},
                                        VloState{z.y, z.vy + h}, VloState{z.y, z.vy - h}};
  const std::array<Stride, 4> p = strides(settings, energy, stencil, walkers);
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
  /// stride, exact to RK4's accuracy. RK4 walkers only; others fall back to differences.
  variational,
  /// Central differences of P with steps h and h/2, Richardson-extrapolated (which cancels their
  /// h^2 error): 4 strides a column at each step. The cross-check.
  differences,
};

constexpr std::string_view jacobian_name(JacobianMethod m) {
  return m == JacobianMethod::variational ? "variational" : "differences";
}

struct DerivativeOptions {
  JacobianMethod method = JacobianMethod::variational;
  /// Differences: h for z [m, m/s]; for a parameter p, h max(|p|, 1) in p's units.
  double difference_step = 1e-6;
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

/// One stride of a walker with the tangent in `parameters`, its derivatives read at the VLO.
template <int P>
StrideDerivatives variational_stride(const WalkSettings& settings, double energy, VloState z,
                                     const std::array<Parameter, P>& parameters) {
  using Tangent = Sensitivity<P>;
  struct AtVlo {
    StrideDerivatives* out;
    NextVlo stride{&out->stride};
    void on_event(const BasicWalker<Tangent>& w, const Event& e) {
      stride.on_event(w, e);
      if (e.kind != EventKind::vlo) return;
      const typename Tangent::Matrix& d = w.tangent().state();
      out->dz << d(1, 0), d(1, 1), d(3, 0), d(3, 1);
      for (int j = 0; j < P; ++j) out->dp.col(index_of(parameters[j])) << d(1, 2 + j), d(3, 2 + j);
    }
    const std::array<Parameter, P>& parameters;
  };
  WalkSettings one = settings;
  one.goal = {1, 0};
  StrideDerivatives d;
  AtVlo observer{&d, NextVlo{&d.stride}, parameters};
  BasicWalker<Tangent> walker(one, energy, z, Tangent(parameters));
  d.stride.status = walker.run(observer);
  d.ok = d.stride.status == Status::ok;
  return d;
}

} // namespace detail

/// P(z) with dP/dz and dP/dp for `parameters` (only `settings`' goal is ignored).
template <class Walkers = Rk4Walkers>
StrideDerivatives stride_derivatives(const WalkSettings& settings, double energy, VloState z,
                                     ParameterSet parameters = {}, const DerivativeOptions& options = {},
                                     const Walkers& walkers = {}) {
  if constexpr (std::is_same_v<Walkers, Rk4Walkers>) {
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
  double tolerance = 1e-10; ///< on max(|P_y - y| [m], |P_vy - vy| [m/s])
  int max_iterations = 30;
  double max_step = 0.05; ///< bound on a step's largest component [m, m/s]
  /// How the Jacobian is computed (variational for RK4 walkers; differences otherwise).
  JacobianMethod jacobian = JacobianMethod::variational;
  double difference_step = 1e-6; ///< differences: h of the Jacobian [m, m/s]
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
template <class Walkers = Rk4Walkers>
FixedPoint refine_fixed_point(const WalkSettings& settings, double energy, VloState start,
                              const NewtonOptions& options = {}, const Walkers& walkers = {}) {
  const bool variational =
      std::is_same_v<Walkers, Rk4Walkers> && options.jacobian == JacobianMethod::variational;
  // P at z, with its Jacobian where it comes with the stride.
  const auto map = [&](VloState z) {
    if (variational) return stride_derivatives(settings, energy, z, {}, {}, walkers);
    StrideDerivatives d;
    d.stride = stride(settings, energy, z, walkers);
    return d;
  };
  FixedPoint fp;
  fp.energy = energy;
  fp.alpha = settings.touchdown_angle;
  VloState z = start;
  StrideDerivatives at = map(z);
  fp.status = at.stride.status;
  if (at.stride.status != Status::ok) return fp;
  double residual = detail::residual_of(at.stride, z);
  int iteration = 0;
  for (; residual >= options.tolerance && iteration < options.max_iterations; ++iteration) {
    Eigen::Matrix2d jacobian = at.dz;
    if (!variational) {
      const StrideJacobian j = stride_jacobian(settings, energy, z, options.difference_step, walkers);
      if (!j.ok) return fp;
      jacobian = j.matrix;
    }
    const Eigen::Matrix2d a = jacobian - Eigen::Matrix2d::Identity();
    const Eigen::Vector2d f(at.stride.next.y - z.y, at.stride.next.vy - z.vy);
    if (std::fabs(a.determinant()) < 1e-14) return fp; // an eigenvalue at 1: no isolated gait
    Eigen::Vector2d step = -a.partialPivLu().solve(f);
    const double largest = step.cwiseAbs().maxCoeff();
    if (largest > options.max_step) step *= options.max_step / largest;
    bool accepted = false;
    for (int halving = 0; halving < 12 && !accepted; ++halving, step *= 0.5) {
      const VloState trial{z.y + step(0), z.vy + step(1)};
      const StrideDerivatives q = map(trial);
      if (q.stride.status != Status::ok) continue;
      const double r = detail::residual_of(q.stride, trial);
      if (r < residual) {
        z = trial;
        at = q;
        residual = r;
        accepted = true;
      }
    }
    if (!accepted) break;
  }
  const Stride& p = at.stride;
  fp.iterations = iteration;
  fp.residual = residual;
  fp.z = z;
  if (residual >= options.tolerance) return fp;

  // With differences, the Jacobian the eigenvalues come from is Richardson-extrapolated from
  // steps h and h/2, which cancels the central differences' h^2 error. It matters where the map
  // curves sharply: at a gait whose VLO lies a fraction of a millimetre above the touchdown
  // height, h = 1e-5 and 1e-6 alone give eigenvalues 8e-4 apart, extrapolated 4e-7.
  if (variational) {
    fp.jacobian = at.dz;
  } else {
    const StrideDerivatives d = stride_derivatives(
        settings, energy, z, {}, {JacobianMethod::differences, options.difference_step}, walkers);
    if (!d.ok) return fp;
    fp.jacobian = d.dz;
  }
  fp.eig = eigenpairs(fp.jacobian);
  if (!fp.eig.ok) return fp;
  fp.converged = true;
  fp.status = Status::ok;
  fp.stable = fp.eig.max_modulus < 1.0;
  fp.step_length = p.step_length;
  fp.step_time = p.step_time;
  fp.speed = p.step_length / p.step_time;
  fp.vx = std::sqrt(vlo_horizontal_speed_squared(settings.model, energy, z.y, z.vy));
  return fp;
}

} // namespace slipwalk
