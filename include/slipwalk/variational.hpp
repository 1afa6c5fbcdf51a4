#pragma once
/// \file
/// The variational equations of the walker: the derivatives of its state with respect to its
/// start (y0, vy0) and to P parameters (the map's, parameters.hpp), integrated along the same RK4 steps as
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
/// alpha. A flight (flight rules) is solved exactly, and so is its tangent: through a segment
/// of fixed length tau the flow's derivative is [I, tau I; 0, I] (and -g's terms), and each of
/// its events (apex, landing) is crossed as above, the apex with the guard vy, the landing with
/// y - l0 sin(alpha); the take-off into flight is crossed as any stance event. At the start,
/// vx0 = sqrt(2 (E - V(y0)) / m - vy0^2) gives the vx row.
///
/// D is the derivative of the numerical map to within the error of the interpolated event
/// time (RK4's local error): the tests check it against central differences of the map.
///
/// The steps between events are templates on the number type, like the state's (model.hpp): a
/// Sensitivity of packs is the tangent of a lockstep batch's lanes (lockstep.hpp), each lane's
/// bit for bit the one walker's. Events (cross, reset) and the start are the single walker's.
///
/// Between events the tangent's arithmetic is fused multiply-adds (detail::multiply_add, one
/// rounding each), where the state's has none. Its hundred-odd operations a step compete with
/// the state's for the floating-point units, and fused they are far fewer.
/// An explicit FMA rounds the same in a lane and in a walker, so the lanes stay bit-identical to
/// it.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include <slipwalk/detail/lanes.hpp>
#include <slipwalk/guards.hpp>
#include <slipwalk/model.hpp>
#include <slipwalk/parameters.hpp>
#include <slipwalk/phase_machine.hpp>
#include <slipwalk/rk4.hpp>

namespace slipwalk {

/// A row of the tangent, one state component's derivatives with respect to the C columns q, for
/// a walker (T = double) or a pack of lanes: element by element, in the order of Eigen's row.
template <class T, int C>
struct TangentRow {
  std::array<T, C> v{};

  SLIPWALK_INLINE T& operator()(int j) { return v[static_cast<std::size_t>(j)]; }
  SLIPWALK_INLINE const T& operator()(int j) const { return v[static_cast<std::size_t>(j)]; }

  SLIPWALK_INLINE friend TangentRow operator+(const TangentRow& a, const TangentRow& b) {
    TangentRow r;
    for (int j = 0; j < C; ++j) r(j) = a(j) + b(j);
    return r;
  }
  SLIPWALK_INLINE friend TangentRow operator-(const TangentRow& a, const TangentRow& b) {
    TangentRow r;
    for (int j = 0; j < C; ++j) r(j) = a(j) - b(j);
    return r;
  }
  SLIPWALK_INLINE friend TangentRow operator*(const T& c, const TangentRow& a) {
    TangentRow r;
    for (int j = 0; j < C; ++j) r(j) = c * a(j);
    return r;
  }
  SLIPWALK_INLINE TangentRow& operator+=(const TangentRow& b) { return *this = *this + b; }
};

namespace detail {
/// c a + b, element by element, each rounded once.
template <class T, int C>
SLIPWALK_INLINE TangentRow<T, C> multiply_add(const T& c, const TangentRow<T, C>& a,
                                              const TangentRow<T, C>& b) {
  TangentRow<T, C> r;
  for (int j = 0; j < C; ++j) r(j) = multiply_add(c, a(j), b(j));
  return r;
}

/// a where m, else b, element by element.
template <class M, class T, int C>
SLIPWALK_INLINE TangentRow<T, C> select(const M& m, const TangentRow<T, C>& a, const TangentRow<T, C>& b) {
  TangentRow<T, C> r;
  for (int j = 0; j < C; ++j) r(j) = select(m, a(j), b(j));
  return r;
}
} // namespace detail

/// A leg's part of da/dq at one state, a = per_length (x - x_toe, y) differentiated.
template <int P, class T = double>
struct LegTerms {
  typename detail::MaskOf<T>::type on; ///< in contact and pulling (a clipped slack leg has no force)
  T h_xx;                              ///< H [1/s^2]
  T h_xy;                              ///< H_xy = -c (x - x_toe) y, c = (k/m) l0 / l^3 [1/s^2]
  T h_yy;
  T dx;                          ///< x - x_toe [m]
  T y;                           ///< [m]
  std::array<T, P> per_length_p; ///< d(per_length)/dp_j
};

template <int P, class T = double>
struct LegsTerms {
  LegTerms<P, T> lead;
  LegTerms<P, T> trail;
};

/// The part of a tangent that changes at every step: what a lockstep lane takes from its walker
/// and gives back (T = double), or the lanes' together (a pack; `start` is then the lanes').
template <int P, class T = double>
struct TangentFlow {
  using Row = TangentRow<T, 2 + P>;
  /// The rows of D, d(x, y, vx, vy)/dq, at the next step's start and at the last step's end
  /// (pending until accepted), as legs.
  std::array<std::array<Row, 4>, 2> d{};
  Row lead{};                                     ///< d x_lead / dq
  Row trail{};                                    ///< d x_trail / dq
  std::array<LegsTerms<P, T>, 2> legs{};          ///< at the next step's start and at the last step's end
  int start = 0;                                  ///< which of d and legs is the start's
  typename detail::MaskOf<T>::type start_known{}; ///< the start's legs are of the current state and contacts
};

/// The tangent of a walker (T = double) or of a lockstep batch's lanes (T a pack) with respect
/// to (y0, vy0) and the P parameters `parameters`.
template <int P, class T = double>
class Sensitivity {
  using M = typename detail::MaskOf<T>::type;
  using Legs = LegsTerms<P, T>;

 public:
  static constexpr int columns = 2 + P;
  using Row = TangentRow<T, columns>;
  using Matrix = Eigen::Matrix<double, 4, columns>;
  /// One walker's tangent flow, as a lane takes and gives it.
  using Lane = TangentFlow<P>;
  /// The same tangent over a pack of lanes.
  template <class U>
  using OfLanes = Sensitivity<P, U>;

  Sensitivity() = default;
  explicit Sensitivity(const std::array<Parameter, P>& parameters) : parameters_(parameters) {}

  /// d(x, y, vx, vy)/dq, columns (y0, vy0, parameters...).
  Matrix state() const {
    Matrix m;
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < columns; ++j) m(i, j) = d(i)(j);
    }
    return m;
  }
  const std::array<Parameter, P>& parameters() const { return parameters_; }

  /// The flow, to hand to a lane, and taking it back.
  const Lane& flow() const { return flow_; }
  void resume(const Lane& flow) { flow_ = flow; }

  /// A pack's lane i, as the walker's flow (the start's rows and legs first).
  Lane lane(int i) const {
    Lane out;
    for (std::size_t r = 0; r < 4; ++r) {
      out.d[0][r] = lane_of(flow_.d[static_cast<std::size_t>(flow_.start)][r], i);
      out.d[1][r] = lane_of(flow_.d[static_cast<std::size_t>(1 - flow_.start)][r], i);
    }
    out.lead = lane_of(flow_.lead, i);
    out.trail = lane_of(flow_.trail, i);
    out.legs[0] = lane_of(flow_.legs[static_cast<std::size_t>(flow_.start)], i);
    out.legs[1] = lane_of(flow_.legs[static_cast<std::size_t>(1 - flow_.start)], i);
    out.start = 0;
    out.start_known = detail::lane(flow_.start_known, i);
    return out;
  }

  /// Sets a pack's lane i from a walker's flow.
  void set_lane(int i, const Lane& in) {
    for (std::size_t r = 0; r < 4; ++r) {
      set_lane_of(flow_.d[static_cast<std::size_t>(flow_.start)][r], i,
                  in.d[static_cast<std::size_t>(in.start)][r]);
      set_lane_of(flow_.d[static_cast<std::size_t>(1 - flow_.start)][r], i,
                  in.d[static_cast<std::size_t>(1 - in.start)][r]);
    }
    set_lane_of(flow_.lead, i, in.lead);
    set_lane_of(flow_.trail, i, in.trail);
    set_lane_of(flow_.legs[static_cast<std::size_t>(flow_.start)], i,
                in.legs[static_cast<std::size_t>(in.start)]);
    set_lane_of(flow_.legs[static_cast<std::size_t>(1 - flow_.start)], i,
                in.legs[static_cast<std::size_t>(1 - in.start)]);
    detail::set_lane(flow_.start_known, i, in.start_known);
  }

  /// At the start `s0` of a run at (settings, energy) from `start`.
  void begin(const WalkSettings& settings, double energy, VloState start, const State<>& s0) {
    const ModelParameters& p = settings.model;
    flow_ = Lane{};
    d(1)(0) = 1.0;
    d(3)(1) = 1.0;
    if (!(s0.vx > 0.0)) return; // no start, or a degenerate one: nothing moves with q
    // vx0^2 = 2 (E - V) / m - vy0^2 with V = m g y0 + k (l0 - y0)^2 / 2 where y0 < l0.
    const double compression = std::max(p.leg_length - start.y, 0.0);
    const double per_vx = 1.0 / s0.vx;
    const double dv_dy = (p.mass * p.gravity - p.stiffness * compression) / p.mass; // dV/dy0 / m
    d(2)(0) = -dv_dy * per_vx;
    d(2)(1) = -start.vy * per_vx;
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
      default: break; // alpha, and the registry's rows that are no map parameters
      }
      d(2)(2 + j) = 0.5 * dv2 * per_vx;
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
  SLIPWALK_INLINE State<T> step(const State<T>& s, const State<T>& f, double h, const Mode<T, M>& mode,
                                Clipping clip, Evaluation<T>& at_end) {
    // -(k/m) / l0^2, the factor of H's u u^T term per (l0/l)^3.
    const T minus_c0 = -mode.model.stiffness_per_mass / (mode.model.rest_length * mode.model.rest_length);
    const auto evaluate_at = [&](const State<T>& x, Legs& legs) SLIPWALK_INLINE_LAMBDA {
      legs.lead.on = M(false);
      legs.trail.on = M(false);
      return evaluate(x, mode.contacts, mode.model, clip,
                      [&](Leg leg, const LegPull<T>& pull) SLIPWALK_INLINE_LAMBDA {
                        if (leg == Leg::lead) {
                          set_leg_terms(legs.lead, x, mode.contacts.lead_toe, pull, M(true), clip.lead,
                                        minus_c0, mode.model);
                        } else {
                          set_leg_terms(legs.trail, x, mode.contacts.trail_toe, pull,
                                        mode.contacts.double_support, clip.trail, minus_c0, mode.model);
                        }
                      });
    };
    Legs& start = flow_.legs[static_cast<std::size_t>(flow_.start)];
    if (!detail::all_of(flow_.start_known)) { // after an event: the new contacts' legs at s
      Legs fresh{};
      evaluate_at(s, fresh);
      start = select_legs(flow_.start_known, start, fresh);
    }

    // The tangent's rows: positions X, Y and velocities U, W at each stage; ku, kw the rates of
    // the velocity rows (those of the position rows are the stage's U, W).
    const double half = 0.5 * h;
    const Row& x0 = d(0);
    const Row& y0 = d(1);
    const Row& u0 = d(2);
    const Row& w0 = d(3);
    Row ku1;
    Row kw1;
    rate(start, x0, y0, clip.lead, ku1, kw1);
    std::array<Row, 3> u; // at stages 2, 3, 4
    std::array<Row, 3> w;
    std::array<Row, 3> ku;
    std::array<Row, 3> kw;
    using detail::multiply_add;
    Row xs = multiply_add(T(half), u0, x0); // the positions at the stage being evaluated
    Row ys = multiply_add(T(half), w0, y0);
    u[0] = multiply_add(T(half), ku1, u0);
    w[0] = multiply_add(T(half), kw1, w0);
    std::size_t stage = 0;
    const State<T> end = rk4_step(
        [&](const State<T>& x) SLIPWALK_INLINE_LAMBDA {
          Legs legs;
          const Evaluation<T> e = evaluate_at(x, legs);
          const std::size_t i = stage++;
          rate(legs, xs, ys, clip.lead, ku[i], kw[i]);
          if (i < 2) { // the next stage's rows, as rk4_step moves the state: by h/2, then h
            const T a(i == 0 ? half : h);
            xs = multiply_add(a, u[i], x0);
            ys = multiply_add(a, w[i], y0);
            u[i + 1] = multiply_add(a, ku[i], u0);
            w[i + 1] = multiply_add(a, kw[i], w0);
          }
          return e.derivative;
        },
        s, f, h);
    at_end = evaluate_at(end, flow_.legs[static_cast<std::size_t>(1 - flow_.start)]);
    // RK4's combination, k1 + 2 k2 + 2 k3 + k4 in rk4_step's order.
    const T sixth(h / 6.0);
    const T two(2.0);
    std::array<Row, 4>& pending = flow_.d[static_cast<std::size_t>(1 - flow_.start)];
    const auto combine = [&](const Row& z, const Row& k1,
                             const std::array<Row, 3>& k) SLIPWALK_INLINE_LAMBDA {
      return multiply_add(sixth, multiply_add(two, k[1], multiply_add(two, k[0], k1)) + k[2], z);
    };
    pending[0] = combine(x0, u0, u);
    pending[1] = combine(y0, w0, w);
    pending[2] = combine(u0, ku1, ku);
    pending[3] = combine(w0, kw1, kw);
    return end;
  }

  /// Takes the pending end of the last step: D and the legs at its end become the next step's
  /// start (a flip of `start`, no copy).
  SLIPWALK_INLINE void accept() {
    flow_.start = 1 - flow_.start;
    flow_.start_known = M(true);
  }

  /// At an event whose guard has gradient `g` where the state's derivative (with the contacts
  /// before the reset) is `f`: D becomes the derivative of the state on the guard's surface.
  void cross(const GuardGradient& g, const State<>& f) {
    Row along = g.state.x * d(0) + g.state.y * d(1) + g.state.vx * d(2) + g.state.vy * d(3) +
                g.lead_toe * flow_.lead + g.trail_toe * flow_.trail;
    for (int j = 0; j < P; ++j) {
      if (parameters_[j] == Parameter::leg_length) along(2 + j) += g.rest_length;
      if (parameters_[j] == Parameter::alpha) along(2 + j) += g.touchdown_angle;
    }
    const double rate = g.state.x * f.x + g.state.y * f.y + g.state.vx * f.vx + g.state.vy * f.vy;
    Row dtau;
    for (int j = 0; j < columns; ++j) dtau(j) = -along(j) / rate;
    d(0) += f.x * dtau;
    d(1) += f.y * dtau;
    d(2) += f.vx * dtau;
    d(3) += f.vy * dtau;
    flow_.start_known = false; // the reset that follows changes the contacts
  }

  /// Through a flight segment of length tau [s], exactly as the flight is solved: x += vx tau,
  /// y += vy tau - g tau^2 / 2, vy -= g tau at the segment's length (the crossing of the event
  /// that ends it, cross, then moves its end with q).
  void fly(double tau) {
    d(0) += tau * d(2);
    d(1) += tau * d(3);
    for (int j = 0; j < P; ++j) {
      if (parameters_[j] != Parameter::gravity) continue;
      d(1)(2 + j) -= 0.5 * tau * tau;
      d(3)(2 + j) -= tau;
    }
    flow_.start_known = false;
  }

  /// After the reset of transition r: at a touchdown the stance toe trails and the new toe lands
  /// at x + l0 cos(alpha).
  void reset(const GuardRule& r, const WalkSettings& settings) {
    flow_.start_known = false;
    if (r.event != EventKind::touchdown) return;
    flow_.trail = flow_.lead;
    flow_.lead = d(0);
    for (int j = 0; j < P; ++j) {
      const double l0 = settings.model.leg_length;
      const double alpha = settings.touchdown_angle;
      if (parameters_[j] == Parameter::leg_length) flow_.lead(2 + j) += std::cos(alpha);
      if (parameters_[j] == Parameter::alpha) flow_.lead(2 + j) -= l0 * std::sin(alpha);
    }
  }

 private:
  Row& d(int i) { return flow_.d[static_cast<std::size_t>(flow_.start)][static_cast<std::size_t>(i)]; }
  const Row& d(int i) const {
    return flow_.d[static_cast<std::size_t>(flow_.start)][static_cast<std::size_t>(i)];
  }

  /// The terms `t` of a leg in contact where `in_contact`, with its toe at `toe`, pulling with
  /// `pull` at state s; minus_c0 is -(k/m) / l0^2. Written in place: a copy of a struct just
  /// written field by field stalls on its stores. Computed in every lane; `on` says where they
  /// count.
  SLIPWALK_INLINE void set_leg_terms(LegTerms<P, T>& t, const State<T>& s, const T& toe,
                                     const LegPull<T>& pull, const M& in_contact, bool clipped,
                                     const T& minus_c0, const ModelConstants<T>& m) const {
    // A branch on the uniform flag rather than mask logic in every lane (see step_end_fires).
    t.on = clipped ? in_contact && !(pull.ratio < 1.0) : in_contact;
    t.dx = s.x - toe;
    t.y = s.y;
    using detail::multiply_add;
    const T minus_c = minus_c0 * (pull.ratio * pull.ratio * pull.ratio);
    const T minus_c_dx = minus_c * t.dx;
    t.h_xx = multiply_add(minus_c_dx, t.dx, pull.per_length);
    t.h_xy = minus_c_dx * s.y;
    t.h_yy = multiply_add(minus_c * s.y, s.y, pull.per_length);
    for (int j = 0; j < P; ++j) {
      T per_length(0.0);
      switch (parameters_[j]) {
      case Parameter::stiffness: per_length = pull.per_length / m.stiffness; break;
      case Parameter::mass: per_length = -pull.per_length / m.mass; break;
      case Parameter::leg_length: per_length = m.stiffness_per_mass * pull.ratio / m.rest_length; break;
      default: break;
      }
      t.per_length_p[static_cast<std::size_t>(j)] = per_length;
    }
  }

  /// The velocity rows' rates (du, dw) at a stage with legs `legs` and position rows (x, y):
  /// the leading leg's terms where it pulls, the trailing leg's added where it does.
  SLIPWALK_INLINE void rate(const Legs& legs, const Row& x, const Row& y, bool lead_clipped, Row& du,
                            Row& dw) const {
    using detail::multiply_add;
    using detail::select;
    {
      const LegTerms<P, T>& t = legs.lead;
      const Row dx = x - flow_.lead;
      Row u = multiply_add(t.h_xy, y, t.h_xx * dx);
      Row w = multiply_add(t.h_xy, dx, t.h_yy * y);
      add_parameter_terms(t, u, w);
      du = lead_clipped ? select(t.on, u, Row{}) : u; // unclipped, the leading leg always pulls
      dw = lead_clipped ? select(t.on, w, Row{}) : w;
    }
    if (detail::any_of(legs.trail.on)) { // else its terms were not computed at all
      const LegTerms<P, T>& t = legs.trail;
      const Row dx = x - flow_.trail;
      Row u = multiply_add(t.h_xy, y, multiply_add(t.h_xx, dx, du));
      Row w = multiply_add(t.h_xy, dx, multiply_add(t.h_yy, y, dw));
      add_parameter_terms(t, u, w);
      du = select(t.on, u, du);
      dw = select(t.on, w, dw);
    }
    for (int j = 0; j < P; ++j) {
      if (parameters_[j] == Parameter::gravity) dw(2 + j) = dw(2 + j) - T(1.0);
    }
  }

  /// A leg's part of da/dp: d(per_length)/dp (x - x_toe, y).
  SLIPWALK_INLINE static void add_parameter_terms(const LegTerms<P, T>& t, Row& du, Row& dw) {
    for (int j = 0; j < P; ++j) {
      du(2 + j) = detail::multiply_add(t.per_length_p[static_cast<std::size_t>(j)], t.dx, du(2 + j));
      dw(2 + j) = detail::multiply_add(t.per_length_p[static_cast<std::size_t>(j)], t.y, dw(2 + j));
    }
  }

  /// Legs a where m, else b.
  SLIPWALK_INLINE static Legs select_legs(const M& m, const Legs& a, const Legs& b) {
    const auto one = [&](const LegTerms<P, T>& x, const LegTerms<P, T>& y) SLIPWALK_INLINE_LAMBDA {
      using detail::select;
      LegTerms<P, T> r;
      r.on = (m && x.on) || (!m && y.on);
      r.h_xx = select(m, x.h_xx, y.h_xx);
      r.h_xy = select(m, x.h_xy, y.h_xy);
      r.h_yy = select(m, x.h_yy, y.h_yy);
      r.dx = select(m, x.dx, y.dx);
      r.y = select(m, x.y, y.y);
      for (std::size_t j = 0; j < P; ++j) r.per_length_p[j] = select(m, x.per_length_p[j], y.per_length_p[j]);
      return r;
    };
    return {one(a.lead, b.lead), one(a.trail, b.trail)};
  }

  template <class U>
  static TangentRow<double, columns> lane_of(const TangentRow<U, columns>& r, int i) {
    TangentRow<double, columns> out;
    for (int j = 0; j < columns; ++j) out(j) = detail::lane(r(j), i);
    return out;
  }
  template <class U>
  static void set_lane_of(TangentRow<U, columns>& r, int i, const TangentRow<double, columns>& v) {
    for (int j = 0; j < columns; ++j) detail::set_lane(r(j), i, v(j));
  }
  static LegsTerms<P> lane_of(const Legs& legs, int i) {
    const auto one = [&](const LegTerms<P, T>& t) {
      LegTerms<P> out{detail::lane(t.on, i),
                      detail::lane(t.h_xx, i),
                      detail::lane(t.h_xy, i),
                      detail::lane(t.h_yy, i),
                      detail::lane(t.dx, i),
                      detail::lane(t.y, i),
                      {}};
      for (std::size_t j = 0; j < P; ++j) out.per_length_p[j] = detail::lane(t.per_length_p[j], i);
      return out;
    };
    return {one(legs.lead), one(legs.trail)};
  }
  static void set_lane_of(Legs& legs, int i, const LegsTerms<P>& v) {
    const auto one = [&](LegTerms<P, T>& t, const LegTerms<P>& x) {
      detail::set_lane(t.on, i, x.on);
      detail::set_lane(t.h_xx, i, x.h_xx);
      detail::set_lane(t.h_xy, i, x.h_xy);
      detail::set_lane(t.h_yy, i, x.h_yy);
      detail::set_lane(t.dx, i, x.dx);
      detail::set_lane(t.y, i, x.y);
      for (std::size_t j = 0; j < P; ++j) detail::set_lane(t.per_length_p[j], i, x.per_length_p[j]);
    };
    one(legs.lead, v.lead);
    one(legs.trail, v.trail);
  }

  std::array<Parameter, P> parameters_{};
  TangentFlow<P, T> flow_{};
};

} // namespace slipwalk
