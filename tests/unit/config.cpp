// Experiment files: strict reading, errors with lines, and a canonical text that reads back exactly.
#include <catch2/catch.hpp>

#include <string>

#include <slipwalk/io/config.hpp>
#include <slipwalk/io/error.hpp>

using namespace slipwalk;

namespace {

std::string error_of(const std::string& text) {
  try {
    parse_scan_config(text, "test.toml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

} // namespace

TEST_CASE("A configuration overrides only what it names", "[config]") {
  const ScanSpec s =
      parse_scan_config("rules = \"seed\"\ndt = 5e-4\n[model]\nmass = 70\n[energy]\ncount = 4\n", "t");
  CHECK(s.rules == Rules::seed);
  CHECK(s.dt == 5e-4);
  CHECK(s.model.mass == 70.0);
  CHECK(s.model.stiffness == 14000.0);
  CHECK(s.grid.energy.count == 4);
  CHECK(s.grid.energy.min == 800.0);
}

TEST_CASE("to_toml reads back to the same spec bit for bit", "[config]") {
  ScanSpec s;
  s.grid.alpha.min = 1.0 / 3.0;
  s.model.gravity = 9.80665;
  s.survival_steps = 7;
  s.locate_events = false;
  const ScanSpec back = parse_scan_config(to_toml(s), "t");
  CHECK(back.grid.alpha.min == s.grid.alpha.min);
  CHECK(back.grid.alpha.max == s.grid.alpha.max);
  CHECK(back.model.gravity == s.model.gravity);
  CHECK(back.survival_steps == 7);
  CHECK(!back.locate_events);
  CHECK(to_toml(back) == to_toml(s));
}

TEST_CASE("Configuration errors name the problem and its line", "[config]") {
  CHECK(error_of("dt = 1e-3\nstrids = 2\n") == "test.toml:2: unknown key strids");
  CHECK(error_of("[model]\nmas = 80\n") == "test.toml:2: unknown key model.mas");
  CHECK(error_of("dt = \"fast\"\n") == "test.toml:1: dt must be a number");
  CHECK(error_of("[energy]\ncount = 2.5\n") == "test.toml:2: energy.count must be an integer");
  CHECK(error_of("locate_events = 1\n") == "test.toml:1: locate_events must be true or false");
  CHECK(error_of("rules = \"fancy\"\n") ==
        "test.toml:1: unknown rule set 'fancy' (choose physical, seed or flight)");
  const std::string malformed = error_of("dt = 1e-3\n[model\nmass = 80\n");
  CHECK(malformed.rfind("test.toml:2: malformed TOML", 0) == 0);
}

TEST_CASE("Any scan parameter is fixed or an axis in the experiment file, and reads back", "[config]") {
  const ScanSpec s = parse_scan_config(
      "energy = 839\ny0_absolute = true\n[vy0]\nmin = -0.5\nmax = 0.5\ncount = 40\n"
      "[stiffness]\nmin = 1e4\nmax = 3e4\ncount = 5\n[y0]\nmin = 0.9\nmax = 1.0\n",
      "t");
  CHECK(s.grid.energy.min == 839.0);
  CHECK(s.grid.energy.max == 839.0);
  CHECK(s.grid.energy.count == 1);
  CHECK(s.grid.y0_absolute);
  REQUIRE(s.grid.extra_axis(Parameter::vy0));
  CHECK(s.grid.extra_axis(Parameter::vy0)->count == 40);
  CHECK(s.grid.extra_axis(Parameter::vy0)->min == -0.5);
  REQUIRE(s.grid.extra_axis(Parameter::stiffness));
  CHECK(s.grid.extra_axis(Parameter::stiffness)->max == 3e4);
  CHECK(!s.grid.extra_axis(Parameter::mass));
  CHECK(s.grid.size() == 1 * 30 * 25 * 40 * 5);
  const ScanSpec back = parse_scan_config(to_toml(s), "t");
  CHECK(to_toml(back) == to_toml(s));
  CHECK(back.grid.extra_axis(Parameter::vy0)->max == 0.5);
  CHECK(back.grid.y0_absolute);
  // A fixed vy0 is a number; the seed's text has none.
  CHECK(parse_scan_config("vy0 = 0.125\n", "t").grid.vy0 == 0.125);
  CHECK(to_toml(ScanSpec{}).find("vy0") == std::string::npos);
  CHECK(error_of("[mass]\nmin = 1\nmax = 2\ncont = 3\n") == "test.toml:4: unknown key mass.cont");
}
