// The walker's phase machine: guards' signs on both sides of their events, resets, rule sets.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include <slipwalk/grid.hpp>
#include <slipwalk/walker.hpp>

using namespace slipwalk;

namespace {

struct Sample {
  State<> s;
  Phase phase;
};

struct Recorder {
  std::vector<Sample> steps;
  std::vector<std::pair<Event, std::size_t>> events; ///< with the index of the step they end

  void on_step(const Walker& w) { steps.push_back({w.state(), w.phase()}); }
  void on_event(const Walker&, const Event& e) { events.push_back({e, steps.size()}); }
};

WalkSettings example(double alpha, Rules rules = Rules::physical) {
  WalkSettings s;
  s.touchdown_angle = alpha;
  s.rules = rules;
  s.dt = 5e-4;
  s.goal.steps = 6;
  return s;
}

} // namespace

TEST_CASE("Each guard is positive before its event and negative after it", "[walker][guards]") {
  const WalkSettings settings = example(1.068);
  const double l0 = settings.model.leg_length;
  const double h = l0 * std::sin(settings.touchdown_angle);
  Walker walker(settings, 839.0, {0.995, 0.0});
  Recorder r;
  REQUIRE(walker.run(r) == Status::ok);

  int checked[3] = {0, 0, 0};
  double previous_toe = 0.0;
  for (const auto& [e, i] : r.events) {
    // steps[i - 1] is the last step end before the event, steps[i] the event itself and
    // steps[i + 1] the first full step after it.
    if (i == 0 || i + 1 >= r.steps.size()) continue;
    const State<>& before = r.steps[i - 1].s;
    const State<>& after = r.steps[i + 1].s;
    switch (e.kind) {
    case EventKind::touchdown:
      CHECK(before.y - h > 0.0);
      CHECK(after.y - h < 0.0);
      CHECK(e.toe > e.state.x);    // the new foot lands ahead of the mass
      CHECK(e.toe > previous_toe); // and ahead of the other foot
      previous_toe = e.toe;
      ++checked[0];
      break;
    case EventKind::takeoff:
      CHECK(l0 - std::hypot(before.x - e.toe, before.y) > 0.0);
      CHECK(l0 - std::hypot(after.x - e.toe, after.y) < 0.0);
      CHECK(r.steps[i + 1].phase == Phase::single_before_vlo);
      ++checked[1];
      break;
    case EventKind::vlo:
      CHECK(e.toe - before.x > 0.0);
      CHECK(e.toe - after.x < 0.0);
      CHECK(std::fabs(e.state.x - e.toe) < 1e-12);
      ++checked[2];
      break;
    default: break;
    }
  }
  CHECK(checked[0] == 5); // the sixth touchdown ends the run
  CHECK(checked[1] == 5);
  CHECK(checked[2] == 5);
}

TEST_CASE("A VLO below the touchdown height: the seed rules touch down at once and physical waits",
          "[walker][rules]") {
  for (Rules rules : {Rules::physical, Rules::seed}) {
    WalkSettings settings = example(1.2, rules);
    settings.goal = {0, 1};
    const double h = settings.model.leg_length * std::sin(settings.touchdown_angle);
    Walker walker(settings, 830.0, {h - 0.01, 0.0});
    Recorder r;
    INFO("rules " << rules_name(rules));
    REQUIRE(walker.run(r) == Status::ok); // the goal is one touchdown: it happened
    const auto touchdown = std::find_if(r.events.begin(), r.events.end(),
                                        [](const auto& e) { return e.first.kind == EventKind::touchdown; });
    REQUIRE(touchdown != r.events.end());
    if (rules == Rules::seed) {
      CHECK(touchdown->first.t == 0.0);
    } else {
      // It must rise above l0 sin(alpha) and fall through it first.
      CHECK(touchdown->first.t > 0.0);
      const auto above = std::find_if(r.steps.begin(), r.steps.begin() + touchdown->second,
                                      [&](const Sample& s) { return s.s.y > h; });
      CHECK(above != r.steps.begin() + touchdown->second);
      CHECK(touchdown->first.state.vy < 0.0);
    }
  }
}

TEST_CASE("A start exactly on the touchdown level is the limit of starts above it", "[walker][guards]") {
  // At y0 = l0 sin(alpha) the touchdown guard is zero. Its first derivative (vy = 0) is too, so
  // its second, the vertical acceleration (k/m)(l0 - y0) - g, decides: at alpha_20 the stance
  // leg is too little compressed to hold the mass, it sinks and touches down at t = 0 with a
  // leg of exactly l0; at alpha_10 it is thrown up, and touches down only after it has risen
  // and fallen through the level. A start 1e-9 m higher does the same either way.
  const Grid grid;
  for (const int j : {20, 10}) {
    WalkSettings settings = example(grid.alpha.value(j));
    settings.goal = {0, 1};
    const ModelParameters& p = settings.model;
    const double y0 = grid.y0(j, 0, p.leg_length);
    REQUIRE(y0 == p.leg_length * std::sin(settings.touchdown_angle));
    const double acceleration = p.stiffness / p.mass * (p.leg_length - y0) - p.gravity;
    INFO("alpha_" << j << ": vertical acceleration at the start " << acceleration << " m/s^2");
    REQUIRE(acceleration != 0.0);
    double touchdown_time[2] = {-1.0, -1.0};
    for (int above = 0; above < 2; ++above) {
      Walker walker(settings, 830.0, {y0 + above * 1e-9, 0.0});
      Recorder r;
      REQUIRE(walker.run(r) == Status::ok); // its one touchdown happened
      for (const auto& [e, i] : r.events) {
        if (e.kind != EventKind::touchdown) continue;
        touchdown_time[above] = e.t;
        CHECK(std::hypot(e.toe - e.state.x, e.state.y) == Approx(p.leg_length).margin(1e-12));
      }
    }
    if (acceleration < 0.0) {
      CHECK(touchdown_time[0] == 0.0);
      CHECK(touchdown_time[1] < 1e-3); // within the first step
    } else {
      CHECK(touchdown_time[0] > 0.1);
      CHECK(touchdown_time[1] == Approx(touchdown_time[0]).margin(1e-6));
    }
  }
}

TEST_CASE("Below the potential energy of the VLO there is no start", "[walker]") {
  WalkSettings settings = example(1.1);
  const double y0 = 0.97;
  Walker walker(settings, vlo_potential(settings.model, y0) - 1e-6, {y0, 0.0});
  Recorder r;
  CHECK(walker.run(r) == Status::invalid_energy);
  CHECK(walker.time() == 0.0);
  REQUIRE(r.events.size() == 2);
  CHECK(r.events[0].first.kind == EventKind::start);
  CHECK(r.events[1].first.kind == EventKind::end);
}

TEST_CASE("A stance leg that unloads is flight under the physical rules and the seed rules let it fly",
          "[walker][rules]") {
  // E = 800 J, alpha_8 = 1.1100, y0_13 = 0.9499 of the seed grid: the walker is thrown off its leg
  // after the first VLO.
  const Grid grid;
  WalkSettings physical = example(grid.alpha.value(8));
  physical.goal = {2, 0};
  const double l0 = physical.model.leg_length;
  const double y0 = grid.y0(8, 13, l0);
  Walker a(physical, 800.0, {y0, 0.0});
  Recorder ra;
  REQUIRE(a.run(ra) == Status::flight);
  const State<>& end = ra.events.back().first.state;
  CHECK(std::hypot(end.x - a.lead_toe(), end.y) == Approx(l0).margin(1e-12)); // unloaded right there
  // The seed rules clip the force at zero instead: the same walker flies on, its stance leg
  // longer than l0 (no force), past the moment the physical run ended.
  WalkSettings seed = physical;
  seed.rules = Rules::seed;
  Walker b(seed, 800.0, {y0, 0.0});
  struct Airborne {
    double after = 0.0; ///< the physical run's end
    double l0 = 1.0;
    bool flew = false;
    void on_step(const Walker& w) {
      const bool single = w.phase() != Phase::double_support;
      if (single && w.time() > after && std::hypot(w.state().x - w.lead_toe(), w.state().y) > l0 + 1e-6)
        flew = true;
    }
  } airborne{a.time(), l0, false};
  b.run(airborne);
  CHECK(b.status() != Status::flight);
  CHECK(b.time() > a.time());
  CHECK(airborne.flew);
}

TEST_CASE("Step lengths are the distances between successive stance toes", "[walker]") {
  Walker walker(example(1.068), 839.0, {0.995, 0.0});
  Recorder r;
  REQUIRE(walker.run(r) == Status::ok);
  double toe = 0.0;
  for (const auto& [e, i] : r.events) {
    if (e.kind != EventKind::vlo) continue;
    CHECK(e.step_length == Approx(e.toe - toe).margin(1e-15));
    CHECK(e.step_length > 0.0);
    toe = e.toe;
  }
}
