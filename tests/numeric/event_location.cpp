// Located events against analytic crossings.
#include <catch2/catch.hpp>

#include <cmath>

#include <slipwalk/events.hpp>
#include <slipwalk/walker.hpp>

#include "vertical_bounce.hpp"

using namespace slipwalk;
using slipwalk::testing::vertical_bounce;
using slipwalk::testing::VerticalBounce;

TEST_CASE("find_crossing converges to the root of a cubic to machine precision", "[numeric][events]") {
  const auto g = [](double t) { return (0.3 - t) * (1.0 + t * t); };
  const double root = find_crossing(g, 0.0, g(0.0), 1.0, g(1.0));
  CHECK(std::fabs(root - 0.3) < 1e-15);
  CHECK(g(root) <= 0.0); // the returned end is on the crossed side
}

TEST_CASE("find_crossing: a guard already zero at the start fires there", "[numeric][events]") {
  const auto g = [](double t) { return -t; };
  CHECK(find_crossing(g, 0.0, 0.0, 1.0, -1.0) == 0.0);
}

TEST_CASE("Hermite interpolant reproduces a cubic exactly", "[numeric][events]") {
  // x(t) = t^3 - t, y(t) = 2 t^2: both ends' values and slopes determine the cubic.
  const auto at = [](double t) { return State<>{t * t * t - t, 2 * t * t, 3 * t * t - 1, 4 * t}; };
  const auto slope = [](double t) { return State<>{3 * t * t - 1, 4 * t, 6 * t, 4.0}; };
  const HermiteStep step{at(0.5), slope(0.5), at(1.25), slope(1.25), 0.75};
  for (double tau : {0.0, 0.1, 0.37, 0.75}) {
    CHECK(step.at(tau).x == Approx(at(0.5 + tau).x).margin(1e-14));
    CHECK(step.at(tau).y == Approx(at(0.5 + tau).y).margin(1e-14));
  }
}

namespace {

struct FirstTouchdown {
  double t = -1.0;
  void on_event(const Walker&, const Event& e) {
    if (e.kind == EventKind::touchdown && t < 0.0) t = e.t;
  }
};

} // namespace

TEST_CASE("The located touchdown of the walker matches the analytic crossing to 1e-10 s",
          "[numeric][events][walker]") {
  VerticalBounce bounce = vertical_bounce();
  const double analytic = bounce.touchdown_time;
  for (double dt : {1e-3, 5e-4, 1e-4}) {
    bounce.settings.dt = dt;
    Walker walker(bounce.settings, bounce.energy, {bounce.y0, 0.0});
    FirstTouchdown touchdown;
    CHECK(walker.run(touchdown) == Status::ok);
    INFO("dt = " << dt << ": located " << touchdown.t << " s, analytic " << analytic << " s");
    CHECK(std::fabs(touchdown.t - analytic) < 1e-10);
  }
}
