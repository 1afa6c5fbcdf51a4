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
/// functions here are templates on the number type so that one definition serves the scalar
/// walker and the lockstep batch of the scan (where T is a pack of lanes); both then perform the
/// same IEEE operations in the same order and give bit-identical results.
#include <cmath>
#include <string>

namespace slipwalk {

/// Fixed parameters of the model; defaults are the seed's.
struct ModelParameters {
  double mass = 80.0;         ///< m [kg]
  double leg_length = 1.0;    ///< l0, rest length of each leg [m]
  double stiffness = 14000.0; ///< k, leg spring stiffness [N/m]
  double gravity = 9.81;      ///< g [m/s^2]
};

/// A problem with the parameters in one line, or an empty string when they are valid.
inline std::string validate(const ModelParameters& p) {
  const auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!positive(p.mass)) return "mass must be positive and finite";
  if (!positive(p.stiffness)) return "stiffness must be positive and finite";
  if (!positive(p.leg_length)) return "leg length must be positive and finite";
  if (!(p.gravity >= 0.0 && std::isfinite(p.gravity))) return "gravity must be non-negative and finite";
  return {};
}

/// Position and velocity of the point mass; also used for its time derivative.
template <class T = double>
struct State {
  T x;  ///< horizontal position [m]
  T y;  ///< height above the ground [m]
  T vx; ///< horizontal velocity [m/s]
  T vy; ///< vertical velocity [m/s]
};

template <class T>
State<T> operator+(const State<T>& a, const State<T>& b) {
  return {a.x + b.x, a.y + b.y, a.vx + b.vx, a.vy + b.vy};
}

template <class T>
State<T> operator*(double h, const State<T>& a) {
  return {h * a.x, h * a.y, h * a.vx, h * a.vy};
}

namespace detail {
inline double sqrt_of(double v) { return std::sqrt(v); }
inline double max_of(double a, double b) { return a > b ? a : b; }
} // namespace detail

/// Constants of the right-hand side, derived once from ModelParameters.
struct LegConstants {
  explicit LegConstants(const ModelParameters& p)
      : rest_length(p.leg_length), stiffness_per_mass(p.stiffness / p.mass), gravity(p.gravity) {}
  double rest_length;        ///< l0 [m]
  double stiffness_per_mass; ///< k / m [1/s^2]
  double gravity;            ///< g [m/s^2]
};

/// Acceleration a leg with its toe at `toe` [m] gives the mass, and the leg's length [m].
/// F / (m l) = (k/m) (l0 / l - 1): one square root and one division.
template <class T>
struct LegPull {
  T ax;     ///< [m/s^2]
  T ay;     ///< [m/s^2]
  T length; ///< l [m]
};

/// With `clip` the force of a leg longer than l0 is zero (a leg pushes, never pulls). Without it
/// the spring law continues smoothly past l0: right for a leg whose unloading is a located
/// event, since only the discarded overshoot of the step that contains the event sees a
/// stretched leg, and a smooth right-hand side there keeps that step's interpolant, and so
/// the located root, accurate to O(dt^4). Clipped, the kink would cost it two orders.
template <class T, class Toe>
LegPull<T> leg_pull(const State<T>& s, const Toe& toe, const LegConstants& c, bool clip) {
  using detail::max_of;
  using detail::sqrt_of;
  const T d = s.x - toe;
  const T length = sqrt_of(d * d + s.y * s.y);
  T per_length = c.stiffness_per_mass * (c.rest_length / length - 1.0);
  if (clip) per_length = max_of(per_length, 0.0);
  return {per_length * d, per_length * s.y, length};
}

/// Total energy [J] of the mass with the given leg lengths; a leg longer than l0 stores nothing.
inline double spring_energy(const ModelParameters& p, double length) {
  const double compression = p.leg_length - length;
  return compression > 0.0 ? 0.5 * p.stiffness * compression * compression : 0.0;
}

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
  const double force = detail::max_of(p.stiffness * (p.leg_length - length), 0.0);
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
