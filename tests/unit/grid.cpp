// The seed's grid as its two example gaits pin it down, and the flat index.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include <slipwalk/grid.hpp>

using slipwalk::Grid;

TEST_CASE("The default grid is the seed grid", "[grid]") {
  const Grid g;
  CHECK(g.size() == 30000);
  for (int i = 0; i < 40; ++i) CHECK(g.energy.value(i) == 800.0 + i);
  CHECK(g.alpha.value(0) == Approx(std::numbers::pi / 2 - std::numbers::pi / 5).epsilon(1e-15));
  // The examples: alpha_6 = 1.068 with y0_24 = 0.995, alpha_14 = 1.236 with y0_4 = 0.953.
  CHECK(g.alpha.value(6) == Approx(1.068).margin(5e-4));
  CHECK(g.y0(6, 24, 1.0) == Approx(0.995).margin(5e-4));
  CHECK(g.alpha.value(14) == Approx(1.236).margin(5e-4));
  CHECK(g.y0(14, 4, 1.0) == Approx(0.953).margin(5e-4));
  CHECK(g.energy.value(39) == 839.0);
  CHECK(g.energy.value(12) == 812.0);
}

TEST_CASE("y0 spans l0 sin(alpha) to l0 and starts exactly at the touchdown height", "[grid]") {
  const Grid g;
  for (int j = 0; j < g.alpha.count; ++j) {
    const double h = 1.0 * std::sin(g.alpha.value(j));
    CHECK(g.y0(j, 0, 1.0) == h);
    CHECK(g.y0(j, 24, 1.0) < 1.0);
    CHECK(g.y0(j, 24, 1.0) == Approx(h + 24.0 / 25.0 * (1.0 - h)).epsilon(1e-15));
  }
}

TEST_CASE("Flat index round-trips in C order over energy then alpha then y0_index", "[grid]") {
  const Grid g;
  std::int64_t n = 0;
  for (int i = 0; i < g.energy.count; ++i) {
    for (int j = 0; j < g.alpha.count; ++j) {
      for (int k = 0; k < g.y0_fraction.count; ++k, ++n) {
        REQUIRE(g.flat({i, j, k}) == n);
        const auto back = g.unflat(n);
        REQUIRE((back.energy == i && back.alpha == j && back.y0 == k));
      }
    }
  }
}

TEST_CASE("Extra axes follow y0 in the flat index, in the registry's scan order", "[grid]") {
  Grid g;
  g.energy.count = 2;
  g.alpha.count = 3;
  g.y0_fraction.count = 2;
  g.extra_axis(slipwalk::Parameter::stiffness) = slipwalk::Axis{10000.0, 20000.0, 4};
  g.extra_axis(slipwalk::Parameter::gravity) = slipwalk::Axis{9.0, 10.0, 5};
  REQUIRE(g.size() == 2 * 3 * 2 * 4 * 5);
  for (std::int64_t n = 0; n < g.size(); ++n) {
    const slipwalk::GridIndex i = g.unflat(n);
    REQUIRE(g.flat(i) == n);
    // Gravity varies fastest, then stiffness, then y0.
    const int k = i.extra[std::size_t(slipwalk::extra_index(slipwalk::Parameter::stiffness))];
    const int gravity = i.extra[std::size_t(slipwalk::extra_index(slipwalk::Parameter::gravity))];
    REQUIRE(gravity == n % 5);
    REQUIRE(k == (n / 5) % 4);
    REQUIRE(i.y0 == (n / 20) % 2);
    const slipwalk::ModelParameters m = g.model_at(i, {});
    REQUIRE(m.stiffness == 10000.0 + k * 2500.0);
    REQUIRE(m.gravity == 9.0 + gravity * 0.2);
    REQUIRE(m.mass == 80.0);
  }
  // A product of counts beyond 2^50 is no size at all.
  g.extra_axis(slipwalk::Parameter::vy0) = slipwalk::Axis{0.0, 1.0, 1 << 30};
  g.extra_axis(slipwalk::Parameter::mass) = slipwalk::Axis{1.0, 2.0, 1 << 30};
  CHECK(!g.checked_size());
}
