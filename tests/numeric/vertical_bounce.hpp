#pragma once
// An analytic event for the walkers: with exactly the energy of the start VLO the mass has
// vx = 0 and bounces vertically on leg 1, y(t) = y_eq + (y0 - y_eq) cos(w t), w = sqrt(k/m),
// y_eq = l0 - m g / k. It touches down when y falls through l0 sin(alpha).
#include <cmath>

#include <slipwalk/walker.hpp>

namespace slipwalk::testing {

struct VerticalBounce {
  WalkSettings settings; ///< run to the first touchdown
  double y0;             ///< [m]
  double energy;         ///< [J]
  double touchdown_time; ///< analytic [s]
};

inline VerticalBounce vertical_bounce() {
  VerticalBounce b{{}, 0.99, 0.0, 0.0};
  b.settings.touchdown_angle = std::asin(0.95);
  b.settings.goal.steps = 1;
  const ModelParameters& p = b.settings.model;
  b.energy = vlo_potential(p, b.y0);
  const double w = std::sqrt(p.stiffness / p.mass);
  const double y_eq = p.leg_length - p.mass * p.gravity / p.stiffness;
  const double h = p.leg_length * std::sin(b.settings.touchdown_angle);
  b.touchdown_time = std::acos((h - y_eq) / (b.y0 - y_eq)) / w;
  return b;
}

} // namespace slipwalk::testing
