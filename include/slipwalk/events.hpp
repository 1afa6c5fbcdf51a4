#pragma once
/// \file
/// Event location inside one integration step: the step's cubic Hermite interpolant (the seed's
/// "third degree interpolation") and a bracketing root finder on a guard along it.
#include <limits>

#include <slipwalk/model.hpp>

namespace slipwalk {

/// The weights of the cubic Hermite interpolant on an interval of length h at fraction u of it:
/// of the start's value, the start's slope, the end's value and the end's slope.
struct HermiteWeights {
  double start;
  double start_slope;
  double end;
  double end_slope;
};

inline HermiteWeights hermite_weights(double u, double h) {
  const double u2 = u * u;
  const double u3 = u2 * u;
  return {2.0 * u3 - 3.0 * u2 + 1.0, h * (u3 - 2.0 * u2 + u), -2.0 * u3 + 3.0 * u2, h * (u3 - u2)};
}

/// Cubic Hermite interpolant of one step of length `h` [s] from the states and derivatives at
/// both ends. It matches the states and slopes at both ends, so along an RK4 step its error is
/// O(h^4): well below RK4's own error per unit time.
struct HermiteStep {
  State<> start;
  State<> start_derivative;
  State<> end;
  State<> end_derivative;
  double h;

  /// The interpolated state at `tau` [s] after the step's start, 0 <= tau <= h.
  State<> at(double tau) const {
    const HermiteWeights w = hermite_weights(tau / h, h);
    return w.start * start + w.start_slope * start_derivative + w.end * end + w.end_slope * end_derivative;
  }
};

/// Root of the continuous function g on [a, b] by the Illinois variant of regula falsi.
///
/// Precondition: g_a = g(a) >= 0 >= g_b = g(b) (a guard positive before its event and not
/// positive after it). Returns the end of the final bracket on the crossed side, so g is not
/// positive there: the event has happened at the returned time. The bracket shrinks to
/// `tolerance`, by default a few ulps of its first width; Illinois halves the retained end's value when one
/// end is kept twice in a row, so convergence is superlinear even where plain regula falsi would stall.
template <class G>
double find_crossing(G&& g, double a, double g_a, double b, double g_b, double tolerance = 0.0) {
  if (g_a <= 0.0) return a;
  if (g_b == 0.0) return b;
  if (!(tolerance > 0.0)) tolerance = 4.0 * std::numeric_limits<double>::epsilon() * (b - a);
  int kept_side = 0; // +1: the positive end was kept last time, -1: the crossed end
  for (int iteration = 0; iteration < 100 && b - a > tolerance; ++iteration) {
    double c = b - g_b * (b - a) / (g_b - g_a);
    if (!(c > a && c < b)) c = 0.5 * (a + b); // rounding put the secant on an end
    const double g_c = g(c);
    if (g_c > 0.0) {
      a = c;
      g_a = g_c;
      if (kept_side == -1) g_b *= 0.5;
      kept_side = -1;
    } else {
      b = c;
      g_b = g_c;
      if (g_c == 0.0) break;
      if (kept_side == +1) g_a *= 0.5;
      kept_side = +1;
    }
  }
  return b;
}

} // namespace slipwalk
