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
  Matrix state() const {
    Matrix m;
    for (int i = 0; i < 4; ++i) m.row(i) = d_[static_cast<std::size_t>(i)];
    return m;
  }
  const std::array<Parameter, P>& parameters() const { return parameters_; }

  /// At the start `s0` of a run at (settings, energy) from `start`.
  void begin(const WalkSettings& settings, double energy, VloState start, const State<>& s0) {
    const ModelParameters& p = settings.model;
    for (Row& r : d_) r.setZero();
    lead_.setZero();
    trail_.setZero();
    start_known_ = false;
    d_[1](0) = 1.0;
    d_[3](1) = 1.0;
    if (!(s0.vx > 0.0)) return; // no start, or a degenerate one: nothing moves with q
    // vx0^2 = 2 (E - V) / m - vy0^2 with V = m g y0 + k (l0 - y0)^2 / 2 where y0 < l0.
    const double compression = std::max(p.leg_length - start.y, 0.0);
    const double per_vx = 1.0 / s0.vx;
    const double dv_dy = (p.mass * p.gravity - p.stiffness * compression) / p.mass; // dV/dy0 / m
    d_[2](0) = -dv_dy * per_vx;
    d_[2](1) = -start.vy * per_vx;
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
      d_[2](2 + j) = 0.5 * dv2 * per_vx;
    }
  }

  /// An RK4 step of length h [s] of the state from (s, f) and of the tangent with it, with the
  /// contacts of `mode`; returns the state's end, bit for bit rk4_step's, with its evaluation in
  /// `at_end` (the walker's next f and guards), and keeps the tangent's end until accept().
  ///
  /// The tangent costs no evaluation of its own: the legs' terms of each stage come from the
  /// state's evaluation there (the pulls evaluate hands out), those of the first stage from the
  /// last accepted step's end. Its stages are written out, not RK4 applied to a 4 x columns
  /// matrix: the field's position rows are the velocity rows (identity blocks), so only the
  /// velocity rows' rates need the legs' H.
  State<> step(const State<>& s, const State<>& f, double h, const Mode<>& mode, Clipping clip,
               Evaluation<>& at_end) {
    // k/m / l0^2, the factor of H's u u^T term per (l0/l)^3.
    const double c0 = mode.model.stiffness_per_mass / (mode.model.rest_length * mode.model.rest_length);
    const auto evaluate_at = [&](const State<>& x, Legs& legs) SLIPWALK_INLINE_LAMBDA {
      legs.lead.on = false;
      legs.trail.on = false;
      return evaluate(x, mode.contacts, mode.model, clip, [&](Leg leg, const LegPull<double>& pull) {
        const bool lead = leg == Leg::lead;
        set_leg_terms(lead ? legs.lead : legs.trail, x,
                      lead ? mode.contacts.lead_toe : mode.contacts.trail_toe, pull,
                      lead ? clip.lead : clip.trail, c0, mode.model);
      });
    };
    Legs& start = legs_[start_index_];
    if (!start_known_) evaluate_at(s, start); // after an event: the new contacts' legs at s

    // The tangent's rows: positions X, Y and velocities U, W at each stage; ku, kw the rates of
    // the velocity rows (those of the position rows are the stage's U, W).
    const double half = 0.5 * h;
    const Row& x0 = d_[0];
    const Row& y0 = d_[1];
    const Row& u0 = d_[2];
    const Row& w0 = d_[3];
    Row ku1;
    Row kw1;
    rate(start, x0, y0, ku1, kw1);
    std::array<Row, 3> u; // at stages 2, 3, 4
    std::array<Row, 3> w;
    std::array<Row, 3> ku;
    std::array<Row, 3> kw;
    Row xs = x0 + half * u0; // the positions at the stage being evaluated
    Row ys = y0 + half * w0;
    u[0] = u0 + half * ku1;
    w[0] = w0 + half * kw1;
    std::size_t stage = 0;
    const State<> end = rk4_step(
        [&](const State<>& x) SLIPWALK_INLINE_LAMBDA {
          Legs legs;
          const Evaluation<> e = evaluate_at(x, legs);
          const std::size_t i = stage++;
          rate(legs, xs, ys, ku[i], kw[i]);
          if (i < 2) { // the next stage's rows, as rk4_step moves the state: by h/2, then h
            const double a = i == 0 ? half : h;
            xs = x0 + a * u[i];
            ys = y0 + a * w[i];
            u[i + 1] = u0 + a * ku[i];
            w[i + 1] = w0 + a * kw[i];
          }
          return e.derivative;
        },
        s, f, h);
    const std::size_t next = 1 - start_index_;
    at_end = evaluate_at(end, legs_[next]);
    // RK4's combination, in rk4_step's order of operations.
    const double sixth = h / 6.0;
    pending_[0] = x0 + sixth * (u0 + 2.0 * u[0] + 2.0 * u[1] + u[2]);
    pending_[1] = y0 + sixth * (w0 + 2.0 * w[0] + 2.0 * w[1] + w[2]);
    pending_[2] = u0 + sixth * (ku1 + 2.0 * ku[0] + 2.0 * ku[1] + ku[2]);
    pending_[3] = w0 + sixth * (kw1 + 2.0 * kw[0] + 2.0 * kw[1] + kw[2]);
    return end;
  }

  /// Takes the pending end of the last step; the legs at its end are the next step's first
  /// stage's.
  void accept() {
    d_ = pending_;
    start_index_ = 1 - start_index_;
    start_known_ = true;
  }

  /// At an event whose guard has gradient `g` where the state's derivative (with the contacts
  /// before the reset) is `f`: D becomes the derivative of the state on the guard's surface.
  void cross(const GuardGradient& g, const State<>& f) {
    Row along = g.state.x * d_[0] + g.state.y * d_[1] + g.state.vx * d_[2] + g.state.vy * d_[3] +
                g.lead_toe * lead_ + g.trail_toe * trail_;
    for (int j = 0; j < P; ++j) {
      if (parameters_[j] == Parameter::leg_length) along(2 + j) += g.rest_length;
      if (parameters_[j] == Parameter::alpha) along(2 + j) += g.touchdown_angle;
    }
    const double rate = g.state.x * f.x + g.state.y * f.y + g.state.vx * f.vx + g.state.vy * f.vy;
    const Row dtau = -along / rate;
    d_[0] += f.x * dtau;
    d_[1] += f.y * dtau;
    d_[2] += f.vx * dtau;
    d_[3] += f.vy * dtau;
    start_known_ = false; // the reset that follows changes the contacts
  }

  /// After the reset of transition r: at a touchdown the stance toe trails and the new toe lands
  /// at x + l0 cos(alpha).
  void reset(const GuardRule& r, const WalkSettings& settings) {
    start_known_ = false;
    if (r.event != EventKind::touchdown) return;
    trail_ = lead_;
    lead_ = d_[0];
    for (int j = 0; j < P; ++j) {
      const double l0 = settings.model.leg_length;
      const double alpha = settings.touchdown_angle;
      if (parameters_[j] == Parameter::leg_length) lead_(2 + j) += std::cos(alpha);
      if (parameters_[j] == Parameter::alpha) lead_(2 + j) -= l0 * std::sin(alpha);
    }
  }

 private:
  /// A leg's part of da/dq at one state, a = per_length (x - x_toe, y) differentiated; left
  /// uninitialised (written at every evaluation) but for `on`.
  struct LegTerms {
    bool on;     ///< in contact and pulling (a clipped slack leg has no force, and none nearby)
    double h_xx; ///< H [1/s^2]
    double h_xy;
    double h_yy;
    double dx;                          ///< x - x_toe [m]
    double y;                           ///< [m]
    std::array<double, P> per_length_p; ///< d(per_length)/dp_j
  };
  struct Legs {
    LegTerms lead;
    LegTerms trail;
  };

  /// The terms `t` of a leg with its toe at `toe` pulling with `pull` at state s; c0 is
  /// (k/m) / l0^2. Written in place: a copy of a struct just written field by field stalls on
  /// its stores.
  SLIPWALK_INLINE void set_leg_terms(LegTerms& t, const State<>& s, double toe, const LegPull<double>& pull,
                                     bool clipped, double c0, const ModelConstants<>& m) const {
    t.on = !(clipped && pull.ratio < 1.0);
    if (!t.on) return;
    t.dx = s.x - toe;
    t.y = s.y;
    const double c = c0 * (pull.ratio * pull.ratio * pull.ratio);
    t.h_xx = pull.per_length - c * t.dx * t.dx;
    t.h_xy = -c * t.dx * s.y;
    t.h_yy = pull.per_length - c * s.y * s.y;
    for (int j = 0; j < P; ++j) {
      double per_length = 0.0;
      switch (parameters_[j]) {
      case Parameter::stiffness: per_length = pull.per_length / m.stiffness; break;
      case Parameter::mass: per_length = -pull.per_length / m.mass; break;
      case Parameter::leg_length: per_length = m.stiffness_per_mass * pull.ratio / m.rest_length; break;
      default: break;
      }
      t.per_length_p[static_cast<std::size_t>(j)] = per_length;
    }
  }

  /// The velocity rows' rates (du, dw) at a stage with legs `legs` and position rows (x, y).
  SLIPWALK_INLINE void rate(const Legs& legs, const Row& x, const Row& y, Row& du, Row& dw) const {
    if (legs.lead.on) {
      const Row du_x = x - lead_;
      du = legs.lead.h_xx * du_x + legs.lead.h_xy * y;
      dw = legs.lead.h_xy * du_x + legs.lead.h_yy * y;
      add_parameter_terms(legs.lead, du, dw);
    } else {
      du.setZero();
      dw.setZero();
    }
    if (legs.trail.on) {
      const Row du_x = x - trail_;
      du += legs.trail.h_xx * du_x + legs.trail.h_xy * y;
      dw += legs.trail.h_xy * du_x + legs.trail.h_yy * y;
      add_parameter_terms(legs.trail, du, dw);
    }
    for (int j = 0; j < P; ++j) {
      if (parameters_[j] == Parameter::gravity) dw(2 + j) -= 1.0;
    }
  }

  /// A leg's part of da/dp: d(per_length)/dp (x - x_toe, y).
  SLIPWALK_INLINE static void add_parameter_terms(const LegTerms& t, Row& du, Row& dw) {
    for (int j = 0; j < P; ++j) {
      du(2 + j) += t.per_length_p[static_cast<std::size_t>(j)] * t.dx;
      dw(2 + j) += t.per_length_p[static_cast<std::size_t>(j)] * t.y;
    }
  }

  std::array<Parameter, P> parameters_{};
  std::array<Row, 4> d_{};       ///< the rows of D: d(x, y, vx, vy)/dq
  std::array<Row, 4> pending_{}; ///< D at the end of the last step, until accepted
  Row lead_ = Row::Zero();       ///< d x_lead / dq
  Row trail_ = Row::Zero();      ///< d x_trail / dq
  std::array<Legs, 2> legs_{};   ///< the legs at the next step's start and at the last step's end
  std::size_t start_index_ = 0;  ///< which of legs_ is the start's
  bool start_known_ = false;     ///< the start's legs are of the current state and contacts
};

} // namespace slipwalk
