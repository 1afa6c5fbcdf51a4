// RK4's global error falls as dt^4, on a harmonic oscillator with its exact solution.
#include <catch2/catch.hpp>

#include <cmath>

#include <slipwalk/model.hpp>
#include <slipwalk/rk4.hpp>

using slipwalk::State;

namespace {

// x'' = -w^2 x from x = 1, v = 0: x(t) = cos(w t). The state's y, vy carry a second copy
// with a different frequency, so all four components are exercised.
constexpr double kOmegaX = 13.2;
constexpr double kOmegaY = 18.7;

State<> oscillator(const State<>& s) {
  return {s.vx, s.vy, -kOmegaX * kOmegaX * s.x, -kOmegaY * kOmegaY * s.y};
}

double error_at_one_second(double dt) {
  State<> s{1.0, 1.0, 0.0, 0.0};
  const int steps = static_cast<int>(std::lround(1.0 / dt));
  for (int i = 0; i < steps; ++i) s = slipwalk::rk4_step(oscillator, s, oscillator(s), dt);
  return std::max(std::fabs(s.x - std::cos(kOmegaX)), std::fabs(s.y - std::cos(kOmegaY)));
}

} // namespace

TEST_CASE("RK4 global error falls as dt^4", "[numeric][rk4]") {
  double previous = error_at_one_second(1e-3);
  for (double dt : {5e-4, 2.5e-4}) {
    const double error = error_at_one_second(dt);
    const double order = std::log2(previous / error);
    INFO("dt = " << dt << ", error = " << error << ", observed order = " << order);
    CHECK(order == Approx(4.0).margin(0.1));
    previous = error;
  }
}

TEST_CASE("RK4 is exact on a quadratic trajectory (constant acceleration)", "[numeric][rk4]") {
  const auto falling = [](const State<>& s) { return State<>{s.vx, s.vy, 0.0, -9.81}; };
  State<> s{0.0, 1.0, 1.5, 2.0};
  for (int i = 0; i < 100; ++i) s = slipwalk::rk4_step(falling, s, falling(s), 0.01);
  CHECK(s.x == Approx(1.5).epsilon(1e-14));
  CHECK(s.y == Approx(1.0 + 2.0 - 0.5 * 9.81).epsilon(1e-13));
  CHECK(s.vy == Approx(2.0 - 9.81).epsilon(1e-13));
}
