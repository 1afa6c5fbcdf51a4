// One walk in detail: the same VLOs as the scan, legs numbered by identity, and a sampled
// trajectory that obeys the physics (energy, momentum, the walking gait's force and energy
// patterns).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include <slipwalk/scan.hpp>
#include <slipwalk/trajectory.hpp>

using namespace slipwalk;

namespace {

// The seed's stable example gait over `steps` touchdowns.
WalkSpec stable_example(int steps) {
  WalkSpec spec;
  spec.energy = 839.0;
  spec.touchdown_angle = 1.068;
  spec.start = {0.995, 0.0};
  spec.steps = steps;
  return spec;
}

std::vector<const TrajectoryEvent*> of_kind(const WalkResult& r, EventKind kind) {
  std::vector<const TrajectoryEvent*> found;
  for (const TrajectoryEvent& e : r.events) {
    if (e.event.kind == kind) found.push_back(&e);
  }
  return found;
}

} // namespace

TEST_CASE("The VLOs and failures of a walk are those of the scan for the same configuration to the bit",
          "[trajectory]") {
  ScanSpec scan;
  scan.grid.energy = {805.0, 841.0, 4};
  scan.grid.alpha = {1.0, 1.3, 5};
  scan.grid.y0_fraction = {0.0, 1.0, 4};
  scan.survival_steps = 0;
  ScanResults results(scan);
  run_scan(scan, 0, results.size, results);

  int completed = 0;
  int failed = 0;
  for (std::int64_t n = 0; n < results.size; ++n) {
    if (results.status[n] == Status::invalid_energy) continue;
    const GridIndex g = scan.grid.unflat(n);
    WalkSpec spec;
    spec.energy = scan.grid.energy.value(g.energy);
    spec.touchdown_angle = scan.grid.alpha.value(g.alpha);
    spec.start = {scan.grid.y0(g.alpha, g.y0, scan.model.leg_length), 0.0};
    spec.dt = scan.dt;
    // The scan's two strides end at the second VLO, which comes before the third touchdown.
    spec.steps = scan.strides + 1;
    REQUIRE(validate(spec).empty());
    const WalkResult walk = run_walk(spec, false);
    const std::vector<const TrajectoryEvent*> vlos = of_kind(walk, EventKind::vlo);
    INFO("configuration " << n << ", scan status " << status_name(results.status[n]));
    REQUIRE(static_cast<int>(vlos.size()) == results.strides_completed[n]);
    for (const TrajectoryEvent* e : vlos) {
      const std::int64_t v = n * (scan.strides + 1) + e->event.count;
      CHECK(e->event.state.y == results.y_vlo[v]);
      CHECK(e->event.state.vy == results.vy_vlo[v]);
      CHECK(e->event.t == results.t_vlo[v]);
      CHECK(e->event.step_length == results.step_length[n * scan.strides + e->event.count - 1]);
    }
    if (results.status[n] == Status::ok) {
      ++completed;
    } else {
      // It failed before the second VLO: the walk fails the same way at the same time.
      CHECK(walk.status == results.status[n]);
      CHECK(walk.end_time == results.t_end[n]);
      ++failed;
    }
  }
  CHECK(completed > 5);
  CHECK(failed > 5);
}

TEST_CASE("validate(WalkSpec) names each bad field", "[trajectory][validate]") {
  CHECK(validate(stable_example(10)).empty());
  const auto problem = [](auto change) {
    WalkSpec s = stable_example(10);
    change(s);
    return validate(s);
  };
  using Catch::Matchers::Contains;
  CHECK_THAT(problem([](WalkSpec& s) { s.dt = 0.0; }), Contains("dt must be positive"));
  CHECK_THAT(problem([](WalkSpec& s) { s.dt = std::nan(""); }), Contains("dt must be positive"));
  CHECK_THAT(problem([](WalkSpec& s) { s.touchdown_angle = 0.0; }), Contains("alpha must lie in (0, pi/2]"));
  CHECK_THAT(problem([](WalkSpec& s) { s.touchdown_angle = 1.6; }), Contains("alpha must lie in (0, pi/2]"));
  CHECK(problem([](WalkSpec& s) { s.touchdown_angle = std::acos(0.0); }).empty()); // pi/2 itself is allowed
  CHECK_THAT(problem([](WalkSpec& s) { s.start.y = 1.01; }), Contains("start height y must lie in (0, l0]"));
  CHECK_THAT(problem([](WalkSpec& s) { s.start.y = 0.0; }), Contains("start height y must lie in (0, l0]"));
  CHECK(problem([](WalkSpec& s) { s.start.y = 1.0; }).empty());
  CHECK_THAT(problem([](WalkSpec& s) { s.start.vy = INFINITY; }), Contains("vy must be finite"));
  CHECK_THAT(problem([](WalkSpec& s) { s.energy = 700.0; }), Contains("below the 781.051"));
  CHECK_THAT(problem([](WalkSpec& s) { s.energy = NAN; }), Contains("energy must be finite"));
  CHECK_THAT(problem([](WalkSpec& s) { s.model.mass = -80.0; }), Contains("mass must be positive"));
  CHECK_THAT(problem([](WalkSpec& s) { s.model.leg_length = 0.0; }), Contains("leg length must be positive"));
  CHECK_THAT(problem([](WalkSpec& s) { s.steps = 0; }), Contains("steps must be at least 1 and at most"));
  CHECK_THAT(problem([](WalkSpec& s) { s.sample_every = 0; }), Contains("every must be at least 1"));
  // The energy exactly at the start's potential is a start with vx = 0; one ulp below is not.
  WalkSpec s = stable_example(10);
  s.energy = vlo_potential(s.model, s.start.y);
  CHECK(validate(s).empty());
  s.energy = std::nextafter(s.energy, 0.0);
  CHECK_THAT(validate(s), Contains("its potential energy"));
  s.start.vy = 0.5;
  s.energy = vlo_potential(s.model, s.start.y) + 0.5 * s.model.mass * 0.25 - 1e-9;
  CHECK_THAT(validate(s), Contains("m vy^2 / 2"));
}

TEST_CASE("Events alternate the legs and each touchdown places the new toe ahead", "[trajectory]") {
  const WalkSpec spec = stable_example(6);
  const WalkResult r = run_walk(spec, false);
  REQUIRE(r.status == Status::ok);
  CHECK(r.samples.empty());
  REQUIRE(r.events.size() == 1 + 6 + 5 + 5 + 1);
  CHECK(r.events.front().event.kind == EventKind::start);
  CHECK(r.events.front().leg == 1);
  CHECK(r.events.back().event.kind == EventKind::end);
  const double reach = spec.model.leg_length * std::cos(spec.touchdown_angle);
  int stance_leg = 1;
  double last_toe = 0.0;
  for (const TrajectoryEvent& e : r.events) {
    switch (e.event.kind) {
    case EventKind::touchdown:
      CHECK(e.leg == 3 - stance_leg); // the swing leg lands
      CHECK(e.event.toe == Approx(e.event.state.x + reach).epsilon(1e-15));
      CHECK(e.event.toe > last_toe);
      last_toe = e.event.toe;
      stance_leg = e.leg;
      break;
    case EventKind::takeoff: CHECK(e.leg == 3 - stance_leg); break; // the old stance leg leaves
    case EventKind::vlo: CHECK(e.leg == stance_leg); break;
    default: break;
    }
    CHECK(std::fabs(e.energy_error) < 1e-11);
  }
}

TEST_CASE("A sampled trajectory conserves energy and obeys the impulse-momentum law",
          "[trajectory][physics]") {
  const WalkSpec spec = stable_example(6);
  const WalkResult r = run_walk(spec, true);
  REQUIRE(r.status == Status::ok);
  REQUIRE(r.samples.size() > 3000);
  CHECK(r.samples.front().t == 0.0);
  CHECK(r.samples.back().t == r.end_time);
  const ModelParameters& p = spec.model;
  for (const TrajectorySample& s : r.samples) {
    const double total = s.energy.kinetic + s.energy.gravitational + s.energy.spring;
    CHECK(std::fabs(total - spec.energy) / spec.energy < 1e-11);
    for (int leg = 0; leg < 2; ++leg) {
      if (std::isnan(s.toe[leg])) {
        CHECK(s.force[leg].vertical == 0.0); // a swinging leg carries nothing
        CHECK(s.force[leg].horizontal == 0.0);
      } else {
        CHECK(s.force[leg].vertical >= 0.0); // the ground pushes, never pulls
      }
    }
    CHECK(std::isnan(s.toe[0]) + std::isnan(s.toe[1]) == (s.phase == Phase::double_support ? 0 : 1));
  }
  // Between successive VLOs the ground's impulse less gravity's is the change of momentum:
  // m (v2 - v1) = integral of (F - m g) dt, by the trapezoidal rule over the samples (events
  // are samples, so the kinks of the force at touchdown and take-off fall on sample points).
  const std::vector<const TrajectoryEvent*> vlos = of_kind(r, EventKind::vlo);
  REQUIRE(vlos.size() == 5);
  for (std::size_t v = 0; v + 1 < vlos.size(); ++v) {
    const double t1 = vlos[v]->event.t;
    const double t2 = vlos[v + 1]->event.t;
    double impulse_x = 0.0;
    double impulse_y = 0.0;
    for (std::size_t i = 1; i < r.samples.size(); ++i) {
      const TrajectorySample& a = r.samples[i - 1];
      const TrajectorySample& b = r.samples[i];
      if (a.t < t1 || b.t > t2) continue;
      const double h = b.t - a.t;
      impulse_x +=
          0.5 * h *
          (a.force[0].horizontal + a.force[1].horizontal + b.force[0].horizontal + b.force[1].horizontal);
      impulse_y +=
          0.5 * h * (a.force[0].vertical + a.force[1].vertical + b.force[0].vertical + b.force[1].vertical);
    }
    const State<>& s1 = vlos[v]->event.state;
    const State<>& s2 = vlos[v + 1]->event.state;
    const double weight_impulse = p.mass * p.gravity * (t2 - t1);
    INFO("stride " << v + 1 << " to " << v + 2);
    CHECK(impulse_x == Approx(p.mass * (s2.vx - s1.vx)).margin(1e-4 * weight_impulse));
    CHECK(impulse_y - weight_impulse == Approx(p.mass * (s2.vy - s1.vy)).margin(1e-4 * weight_impulse));
  }
}

TEST_CASE(
    "The stable example walks: a double-humped vertical force, braking then propulsion, and "
    "kinetic and potential energy out of phase",
    "[trajectory][physics]") {
  const WalkSpec spec = stable_example(4);
  const WalkResult r = run_walk(spec, true);
  REQUIRE(r.status == Status::ok);
  // Leg 2's stance: from the first touchdown (leg 2 lands) to the second take-off (leg 2 leaves).
  const std::vector<const TrajectoryEvent*> touchdowns = of_kind(r, EventKind::touchdown);
  const std::vector<const TrajectoryEvent*> takeoffs = of_kind(r, EventKind::takeoff);
  REQUIRE(touchdowns[0]->leg == 2);
  REQUIRE(takeoffs[1]->leg == 2);
  const double land = touchdowns[0]->event.t;
  const double leave = takeoffs[1]->event.t;
  std::vector<double> vertical;
  std::vector<double> horizontal;
  std::vector<double> t;
  for (const TrajectorySample& s : r.samples) {
    if (s.t < land || s.t > leave) continue;
    vertical.push_back(s.force[1].vertical);
    horizontal.push_back(s.force[1].horizontal);
    t.push_back(s.t);
  }
  int maxima = 0;
  int minima = 0;
  for (std::size_t i = 1; i + 1 < vertical.size(); ++i) {
    maxima += vertical[i] > vertical[i - 1] && vertical[i] >= vertical[i + 1];
    minima += vertical[i] < vertical[i - 1] && vertical[i] <= vertical[i + 1];
  }
  CHECK(maxima == 2);
  CHECK(minima == 1);
  const double weight = spec.model.mass * spec.model.gravity;
  CHECK(*std::max_element(vertical.begin(), vertical.end()) >
        weight); // each hump carries more than the weight
  // The leg brakes while its toe is ahead of the mass and pushes once the mass has passed it.
  const double midstance = of_kind(r, EventKind::vlo)[0]->event.t;
  for (std::size_t i = 1; i + 1 < t.size(); ++i) {
    if (t[i] < midstance) CHECK(horizontal[i] < 0.0);
    if (t[i] > midstance) CHECK(horizontal[i] > 0.0);
  }
  // Walking's energy exchange: the mass is highest, and slowest, at midstance.
  double ke_mean = 0.0;
  double pe_mean = 0.0;
  for (const TrajectorySample& s : r.samples) {
    ke_mean += s.energy.kinetic / r.samples.size();
    pe_mean += s.energy.gravitational / r.samples.size();
  }
  double cov = 0.0;
  double ke_var = 0.0;
  double pe_var = 0.0;
  for (const TrajectorySample& s : r.samples) {
    cov += (s.energy.kinetic - ke_mean) * (s.energy.gravitational - pe_mean);
    ke_var += (s.energy.kinetic - ke_mean) * (s.energy.kinetic - ke_mean);
    pe_var += (s.energy.gravitational - pe_mean) * (s.energy.gravitational - pe_mean);
  }
  CHECK(cov / std::sqrt(ke_var * pe_var) < -0.9);
}

TEST_CASE("Sampling every n-th step keeps every event and leaves the numbers alone", "[trajectory]") {
  WalkSpec spec = stable_example(3);
  const WalkResult all = run_walk(spec, true);
  spec.sample_every = 50;
  const WalkResult some = run_walk(spec, true);
  REQUIRE(some.status == all.status);
  CHECK(some.end_time == all.end_time);
  CHECK(some.samples.size() < all.samples.size() / 40);
  // Every event's time is a sample's.
  for (const TrajectoryEvent& e : some.events) {
    const bool sampled = std::any_of(some.samples.begin(), some.samples.end(),
                                     [&](const TrajectorySample& s) { return s.t == e.event.t; });
    CHECK(sampled);
  }
  // Each sparse sample is one of the full trajectory's, to the bit.
  std::size_t j = 0;
  for (const TrajectorySample& s : some.samples) {
    while (j < all.samples.size() && all.samples[j].t < s.t) ++j;
    REQUIRE(j < all.samples.size());
    CHECK(all.samples[j].t == s.t);
    CHECK(all.samples[j].state.y == s.state.y);
    CHECK(all.samples[j].force[1].vertical == s.force[1].vertical);
  }
}
