#pragma once
/// \file
/// The bipedal spring-mass walking model (Geyer, Seyfarth & Blickhan 2006), as in the seed report.
///
/// A point mass m at (x, y) rests on up to two massless spring legs of rest length l0 and
/// stiffness k whose toes x_t stand on level ground (y = 0). Angles are in radians from the
/// horizontal; units are SI throughout.
///
///   leg i:    d_i = x - x_ti,   l_i = sqrt(d_i^2 + y^2)
///             F_i = k (l0 - l_i), clipped at 0 (a leg pushes, never pulls)      seed Eqs. (5)-(6)
///   motion:   m x'' = sum_i F_i d_i / l_i
///             m y'' = sum_i F_i y / l_i - m g                                  seed Eqs. (1)-(4)
///   energy:   E = m (vx^2 + vy^2) / 2 + m g y + sum_i k (l0 - l_i)^2 / 2 over compressed legs
///
/// The sum runs over the legs in contact: one in single support, two in double support. The
/// functions here are templates on the number type so that one definition serves the single
/// walker and the lockstep batch of the scan (where T is a pack of lanes, each lane a walker
/// with its own model); both then perform the same IEEE operations in the same order and give
/// bit-identical results.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include <slipwalk/detail/inline.hpp>
#include <slipwalk/detail/lanes.hpp>

namespace slipwalk {

/// Fixed parameters of the model; defaults are the seed's.
struct ModelParameters {
  double mass = 80.0;         ///< m [kg]
  double leg_length = 1.0;    ///< l0, rest length of each leg [m]
  double stiffness = 14000.0; ///< k, leg spring stiffness [N/m]
  double gravity = 9.81;      ///< g [m/s^2]
};

/// Position and velocity of the point mass; also used for its time derivative.
template <class T = double>
struct State {
  T x;  ///< horizontal position [m]
  T y;  ///< height above the ground [m]
  T vx; ///< horizontal velocity [m/s]
  T vy; ///< vertical velocity [m/s]
};

template <class T>
SLIPWALK_INLINE State<T> operator+(const State<T>& a, const State<T>& b) {
  return {a.x + b.x, a.y + b.y, a.vx + b.vx, a.vy + b.vy};
}

template <class T>
SLIPWALK_INLINE State<T> operator*(double h, const State<T>& a) {
  return {h * a.x, h * a.y, h * a.vx, h * a.vy};
}

/// The model's constants as the right-hand side, the guards and the energy read them: T is
/// double, or a pack of lanes in which each lane is a walker with a model of its own.
template <class T = double>
struct ModelConstants {
  T mass;               ///< m [kg]
  T rest_length;        ///< l0 [m]
  T stiffness;          ///< k [N/m]
  T stiffness_per_mass; ///< k / m [1/s^2]
  T gravity;            ///< g [m/s^2]
};

inline ModelConstants<> model_constants(const ModelParameters& p) {
  return {p.mass, p.leg_length, p.stiffness, p.stiffness / p.mass, p.gravity};
}

/// Length [m] of a leg from the mass at `s` to its toe at `toe` [m].
template <class T, class Toe>
SLIPWALK_INLINE T leg_length(const State<T>& s, const Toe& toe) {
  using std::sqrt; // for packs of lanes, argument-dependent lookup finds their own
  const T d = s.x - toe;
  return sqrt(d * d + s.y * s.y);
}

/// dl/dt [m/s] of that leg, of length `length` [m]: (d vx + y vy) / l with d = x - x_toe.
inline double leg_rate(const State<>& s, double toe, double length) {
  return ((s.x - toe) * s.vx + s.y * s.vy) / length;
}

/// Acceleration a leg with its toe at `toe` [m] gives the mass, and the leg's length [m].
/// F / (m l) = (k/m) (l0 / l - 1): one square root and one division.
template <class T>
struct LegPull {
  T ax;         ///< [m/s^2]
  T ay;         ///< [m/s^2]
  T length;     ///< l [m]
  T ratio;      ///< l0 / l
  T per_length; ///< (k/m) (l0 / l - 1), zero where clipped [1/s^2]
};

/// With `clip` the force of a leg longer than l0 is zero (a leg pushes, never pulls). Without it
/// the spring law continues smoothly past l0: right for a leg whose unloading is a located
/// event, since only the discarded overshoot of the step that contains the event sees a
/// stretched leg, and a smooth right-hand side there keeps that step's interpolant, and so
/// the located root, accurate to O(dt^4). Clipped, the kink would cost it two orders.
template <class T, class Toe>
SLIPWALK_INLINE LegPull<T> leg_pull(const State<T>& s, const Toe& toe, const ModelConstants<T>& c,
                                    bool clip) {
  using std::max; // for packs of lanes, argument-dependent lookup finds their own
  const T d = s.x - toe;
  const T length = leg_length(s, toe);
  const T ratio = c.rest_length / length;
  T per_length = c.stiffness_per_mass * (ratio - 1.0);
  if (clip) per_length = max(per_length, T(0.0));
  return {per_length * d, per_length * s.y, length, ratio, per_length};
}

/// Which legs' forces are clipped at zero (see leg_pull).
struct Clipping {
  bool lead;
  bool trail;
};

/// The legs in contact: the stance (leading) leg always, the trailing leg in double support.
template <class T = double, class M = bool>
struct Contacts {
  T lead_toe;       ///< [m]
  T trail_toe;      ///< [m], meaningful in double support
  M double_support; ///< both legs on the ground
};

/// Derivative of the state and the leg lengths it used: the guards and the energy need them.
template <class T = double>
struct Evaluation {
  State<T> derivative;
  T lead_length;  ///< [m]
  T trail_length; ///< [m], double support only
};

enum class Leg : std::int8_t { lead, trail };

/// An observer of the legs' pulls that observes nothing (see evaluate).
struct NoLegs {
  template <class T>
  SLIPWALK_INLINE void operator()(Leg, const LegPull<T>&) const {}
};

/// The right-hand side with contacts `c` (seed Eqs. 1-4). Where no walker (no lane) is in double
/// support the trailing leg's square root and division, half the cost, are skipped; where some
/// are, every lane computes it and the others add zero, as the single walker does too.
/// `on_leg(Leg, pull)` sees each leg's pull as it is computed: the variational walker takes the
/// derivative of the right-hand side from them, without a second square root.
template <class T, class M, class OnLeg = NoLegs>
SLIPWALK_INLINE Evaluation<T> evaluate(const State<T>& s, const Contacts<T, M>& c, const ModelConstants<T>& m,
                                       Clipping clip, OnLeg&& on_leg = {}) {
  const LegPull<T> lead = leg_pull(s, c.lead_toe, m, clip.lead);
  on_leg(Leg::lead, lead);
  if (detail::none_of(c.double_support)) {
    return {{s.vx, s.vy, lead.ax + T(0.0), lead.ay + T(0.0) - m.gravity}, lead.length, T(0.0)};
  }
  const LegPull<T> trail = leg_pull(s, c.trail_toe, m, clip.trail);
  on_leg(Leg::trail, trail);
  return {{s.vx, s.vy, lead.ax + detail::select(c.double_support, trail.ax, T(0.0)),
           lead.ay + detail::select(c.double_support, trail.ay, T(0.0)) - m.gravity},
          lead.length,
          trail.length};
}

/// Energy [J] in a spring of stiffness k [N/m] and rest length l0 [m] at `length` [m]; a leg
/// longer than l0 stores nothing.
template <class T>
SLIPWALK_INLINE T spring_energy(const T& stiffness, const T& rest_length, const T& length) {
  const T compression = rest_length - length;
  return detail::select(compression > 0.0, 0.5 * stiffness * compression * compression, T(0.0));
}

/// Total energy [J] at `s` with the leg lengths of `e`: kinetic, gravitational, and the springs
/// of the legs in contact.
template <class T, class M>
SLIPWALK_INLINE T total_energy(const State<T>& s, const Evaluation<T>& e, const M& double_support,
                               const ModelConstants<T>& m) {
  const T kinetic = 0.5 * m.mass * (s.vx * s.vx + s.vy * s.vy);
  const T energy =
      kinetic + m.mass * m.gravity * s.y + spring_energy(m.stiffness, m.rest_length, e.lead_length);
  return energy +
         detail::select(double_support, spring_energy(m.stiffness, m.rest_length, e.trail_length), T(0.0));
}

/// Energy [J] in one leg of the model at `length` [m].
inline double spring_energy(const ModelParameters& p, double length) {
  return spring_energy(p.stiffness, p.leg_length, length);
}

/// Kinetic and gravitational energy [J] of the mass at `s`.
inline double mechanical_energy(const ModelParameters& p, const State<>& s) {
  return 0.5 * p.mass * (s.vx * s.vx + s.vy * s.vy) + p.mass * p.gravity * s.y;
}

/// Force of the ground on the mass through a leg with its toe at `toe` [m]: the ground reaction
/// force [N], pushing along the leg, zero for a leg longer than l0. Horizontal is negative
/// (braking) while the toe is ahead of the mass, positive (propulsion) behind it.
struct GroundForce {
  double horizontal; ///< [N]
  double vertical;   ///< [N]
};

inline GroundForce ground_reaction(const ModelParameters& p, const State<>& s, double toe) {
  const double d = s.x - toe;
  const double length = std::sqrt(d * d + s.y * s.y);
  const double force = std::max(p.stiffness * (p.leg_length - length), 0.0);
  return {force * d / length, force * s.y / length};
}

/// Potential energy [J] at a vertical leg orientation: gravity plus the vertical leg's spring.
inline double vlo_potential(const ModelParameters& p, double height) {
  return p.mass * p.gravity * height + spring_energy(p, height);
}

/// Squared horizontal speed [m^2/s^2] at a VLO of height `height` [m] and vertical velocity
/// `vertical_velocity` [m/s] with total energy `energy` [J] (seed Eq. 7 with vy allowed).
/// Negative where the energy is below what the state needs: there is no such start.
inline double vlo_horizontal_speed_squared(const ModelParameters& p, double energy, double height,
                                           double vertical_velocity) {
  return 2.0 * (energy - vlo_potential(p, height)) / p.mass - vertical_velocity * vertical_velocity;
}

} // namespace slipwalk
