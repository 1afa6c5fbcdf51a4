#pragma once
/// \file
/// The variational equations of the walker: the derivatives of its state with respect to its
/// start (y0, vy0) and to P parameters (parameters.hpp), integrated along the same RK4 steps as
/// the state, with the saltation at each event. One run then gives the stride map and its
/// exact Jacobian, where central differences need four runs a column.
///
/// The tangent D = d(x, y, vx, vy)/dq, q = (y0, vy0, p_1 .. p_P), and the toes' derivatives
/// d x_lead/dq, d x_trail/dq (rows) evolve between events by
///
///   dD/dt = [D_vx; D_vy; da/dq],   da/dq = sum over the legs in contact of
///           H (d(x - x_toe)/dq, dy/dq) + da/dp,
///   H = (k/m) [(l0/l - 1) I - (l0 / l^3) u u^T],  u = (x - x_toe, y),
///
/// integrated by the RK4 stages of the state's own step (RK4 applied to the state and its
/// tangent together is the derivative of the RK4 step). At an event of guard g at state s_e
/// after a step of length tau within its step, the event's time moves with q:
///
///   dtau/dq = -(grad g . D + dg/dp) / (grad g . f(s_e)),   D <- D + f(s_e) dtau/dq,
///
/// so that D is the derivative of the state at the event (on the guard's surface), and the
/// integration goes on from the event with full steps, as the state's does. A touchdown places
/// the new toe at x + l0 cos(alpha): its derivative is that of x plus the reach's in l0 and
/// alpha. At the start, vx0 = sqrt(2 (E - V(y0)) / m - vy0^2) gives the vx row.
///
/// D is the derivative of the numerical map to within the error of the interpolated event
/// time (RK4's local error): the tests check it against central differences of the map.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>

#include <slipwalk/guards.hpp>
#include <slipwalk/model.hpp>
#include <slipwalk/parameters.hpp>
#include <slipwalk/phase_machine.hpp>
#include <slipwalk/rk4.hpp>

namespace slipwalk {

/// The tangent of a walker with respect to (y0, vy0) and the P parameters `parameters`.
template <int P>
class Sensitivity {
 public:
  static constexpr int columns = 2 + P;
  using Matrix = Eigen::Matrix<double, 4, columns>;
  using Row = Eigen::Matrix<double, 1, columns>;

  Sensitivity() = default;
  explicit Sensitivity(const std::array<Parameter, P>& parameters) : parameters_(parameters) {}

  /// d(x, y, vx, vy)/dq, columns (y0, vy0, parameters...).
  const Matrix& state() const { return d_; }
  const std::array<Parameter, P>& parameters() const { return parameters_; }

  /// At the start `s0` of a run at (settings, energy) from `start`.
  void begin(const WalkSettings& settings, double energy, VloState start, const State<>& s0) {
    const ModelParameters& p = settings.model;
    d_.setZero();
    lead_.setZero();
    trail_.setZero();
    d_(1, 0) = 1.0;
    d_(3, 1) = 1.0;
    if (!(s0.vx > 0.0)) return; // no start, or a degenerate one: nothing moves with q
    // vx0^2 = 2 (E - V) / m - vy0^2 with V = m g y0 + k (l0 - y0)^2 / 2 where y0 < l0.
    const double compression = std::max(p.leg_length - start.y, 0.0);
    const double per_vx = 1.0 / s0.vx;
    const double dv_dy = (p.mass * p.gravity - p.stiffness * compression) / p.mass; // dV/dy0 / m
    d_(2, 0) = -dv_dy * per_vx;
    d_(2, 1) = -start.vy * per_vx;
    const double potential = vlo_potential(p, start.y);
    for (int j = 0; j < P; ++j) {
      double dv2 = 0.0; // d(vx0^2)/dp
      switch (parameters_[j]) {
      case Parameter::energy: dv2 = 2.0 / p.mass; break;
      case Parameter::mass:
        dv2 = -2.0 * (energy - potential) / (p.mass * p.mass) - 2.0 * p.gravity * start.y / p.mass;
        break;
      case Parameter::stiffness: dv2 = -compression * compression / p.mass; break;
      case Parameter::leg_length: dv2 = -2.0 * p.stiffness * compression / p.mass; break;
      case Parameter::gravity: dv2 = -2.0 * start.y; break;
      case Parameter::alpha: break;
      }
      d_(2, 2 + j) = 0.5 * dv2 * per_vx;
    }
  }

  /// An RK4 step of length h [s] of the state from (s, f) and of the tangent with it, with the
  /// contacts of `mode`; returns the state's end, bit for bit rk4_step's, and keeps the
  /// tangent's end until accept().
  State<> step(const State<>& s, const State<>& f, double h, const Mode<>& mode, Clipping clip) {
    const auto system = [&](const Augmented& a) {
      Augmented r{{}, Matrix::Zero()};
      r.s = evaluate(a.s, mode.contacts, mode.model, clip, [&](Leg leg, const LegPull<double>& pull) {
              const bool lead = leg == Leg::lead;
              add_leg(r.d, a.s, a.d, lead ? mode.contacts.lead_toe : mode.contacts.trail_toe,
                      lead ? lead_ : trail_, pull, lead ? clip.lead : clip.trail, mode.model);
            }).derivative;
      r.d.row(0) = a.d.row(2);
      r.d.row(1) = a.d.row(3);
      for (int j = 0; j < P; ++j) {
        if (parameters_[j] == Parameter::gravity) r.d(3, 2 + j) -= 1.0;
      }
      return r;
    };
    // The first stage's state derivative is the walker's f, as in its plain step; its tangent
    // derivative needs the legs at s, evaluated afresh.
    Augmented k1 = system(Augmented{s, d_});
    k1.s = f;
    const Augmented end = rk4_step(system, Augmented{s, d_}, k1, h);
    pending_ = end.d;
    return end.s;
  }

  /// Takes the pending end of the last step.
  void accept() { d_ = pending_; }

  /// At an event whose guard has gradient `g` where the state's derivative (with the contacts
  /// before the reset) is `f`: D becomes the derivative of the state on the guard's surface.
  void cross(const GuardGradient& g, const State<>& f) {
    Row along = g.state.x * d_.row(0) + g.state.y * d_.row(1) + g.state.vx * d_.row(2) +
                g.state.vy * d_.row(3) + g.lead_toe * lead_ + g.trail_toe * trail_;
    for (int j = 0; j < P; ++j) {
      if (parameters_[j] == Parameter::leg_length) along(2 + j) += g.rest_length;
      if (parameters_[j] == Parameter::alpha) along(2 + j) += g.touchdown_angle;
    }
    const double rate = g.state.x * f.x + g.state.y * f.y + g.state.vx * f.vx + g.state.vy * f.vy;
    const Row dtau = -along / rate;
    const Eigen::Vector4d velocity(f.x, f.y, f.vx, f.vy);
    d_ += velocity * dtau;
  }

  /// After the reset of transition r: at a touchdown the stance toe trails and the new toe lands
  /// at x + l0 cos(alpha).
  void reset(const GuardRule& r, const WalkSettings& settings) {
    if (r.event != EventKind::touchdown) return;
    trail_ = lead_;
    lead_ = d_.row(0);
    for (int j = 0; j < P; ++j) {
      const double l0 = settings.model.leg_length;
      const double alpha = settings.touchdown_angle;
      if (parameters_[j] == Parameter::leg_length) lead_(2 + j) += std::cos(alpha);
      if (parameters_[j] == Parameter::alpha) lead_(2 + j) -= l0 * std::sin(alpha);
    }
  }

 private:
  /// The state and its tangent, as RK4 combines them.
  struct Augmented {
    State<> s;
    Matrix d;
    friend Augmented operator+(const Augmented& a, const Augmented& b) { return {a.s + b.s, a.d + b.d}; }
    friend Augmented operator*(double h, const Augmented& a) { return {h * a.s, h * a.d}; }
  };

  /// Adds a leg's part of da/dq at state s with tangent d to the rate r.
  void add_leg(Matrix& r, const State<>& s, const Matrix& d, double toe, const Row& toe_d,
               const LegPull<double>& pull, bool clipped, const ModelConstants<>& m) const {
    if (clipped && pull.ratio < 1.0) return; // a slack leg: no force, and none nearby
    const double dx = s.x - toe;
    const double c =
        m.stiffness_per_mass * pull.ratio * pull.ratio * pull.ratio / (m.rest_length * m.rest_length);
    const double h_xx = pull.per_length - c * dx * dx;
    const double h_xy = -c * dx * s.y;
    const double h_yy = pull.per_length - c * s.y * s.y;
    const Row du_x = d.row(0) - toe_d;
    r.row(2) += h_xx * du_x + h_xy * d.row(1);
    r.row(3) += h_xy * du_x + h_yy * d.row(1);
    for (int j = 0; j < P; ++j) {
      double per_length = 0.0; // d(per_length)/dp: a = per_length (x - x_toe, y)
      switch (parameters_[j]) {
      case Parameter::stiffness: per_length = pull.per_length / m.stiffness; break;
      case Parameter::mass: per_length = -pull.per_length / m.mass; break;
      case Parameter::leg_length: per_length = m.stiffness_per_mass * pull.ratio / m.rest_length; break;
      default: break;
      }
      r(2, 2 + j) += per_length * dx;
      r(3, 2 + j) += per_length * s.y;
    }
  }

  std::array<Parameter, P> parameters_{};
  Matrix d_ = Matrix::Zero();
  Matrix pending_ = Matrix::Zero();
  Row lead_ = Row::Zero();  ///< d x_lead / dq
  Row trail_ = Row::Zero(); ///< d x_trail / dq
};

} // namespace slipwalk
