#pragma once
/// \file
/// The classical fourth-order Runge-Kutta step, generic in the state type.
#include <slipwalk/detail/inline.hpp>

namespace slipwalk {

/// One classical RK4 step of length `h` [s] for the autonomous system s' = f(s).
///
/// `k1` must be f(s): the caller has it already (it is the derivative at the end of the previous
/// step, which the event locator needs as well), so each step costs three new evaluations here
/// plus the one the caller makes at the step's end. S needs `S + S` and `double * S`; the order
/// of operations is fixed, so a scalar state and a pack of lanes round identically.
template <class System, class S>
SLIPWALK_INLINE S rk4_step(System&& f, const S& s, const S& k1, double h) {
  const double half = 0.5 * h;
  const S k2 = f(s + half * k1);
  const S k3 = f(s + half * k2);
  const S k4 = f(s + h * k3);
  return s + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

} // namespace slipwalk
