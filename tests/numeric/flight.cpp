// The flight phase of the flight rules against its analytic properties: a vertical hop's apex
// and contact time, energy across flights, events on their guards, and continuity where a
// stride changes from walking to running.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

#include <slipwalk/stride_map.hpp>
#include <slipwalk/walker.hpp>

using namespace slipwalk;

namespace {

/// Every event of a run, with the phase it leads to and the guards' values there.
struct Events {
  struct Record {
    Event event;
    Phase phase;
    double lead_length; ///< [m]
    double energy;      ///< [J]
  };
  std::vector<Record> records;
  template <class W>
  void on_event(const W& w, const Event& e) {
    records.push_back({e, w.phase(), leg_length(e.state, w.lead_toe()), w.energy()});
  }
  std::vector<Record> of(EventKind kind) const {
    std::vector<Record> out;
    for (const Record& r : records) {
      if (r.event.kind == kind) out.push_back(r);
    }
    return out;
  }
};

/// The running gait of the flight rules at 5 m/s (an apex of 1 m): k = 20 kN/m, alpha = 68 deg.
WalkSettings running_settings() {
  WalkSettings s;
  s.model.stiffness = 20000.0;
  s.touchdown_angle = 1.18682;
  s.rules = Rules::flight;
  return s;
}
constexpr double kRunningEnergy = 1784.8; // [J]: m g 1 m + m (5 m/s)^2 / 2

} // namespace

TEST_CASE("A vertical hop keeps its apex height and has the spring-mass bounce's contact time",
          "[numeric][flight]") {
  // Legs at alpha = pi/2, the mass dropped from an apex at y_a = 1.2 m. A linear spring touching
  // down at l0 with speed v0 = sqrt(2 g (y_a - l0)) moves as u = y - y_eq, y_eq = l0 - g / w^2,
  // w = sqrt(k / m): u'' = -w^2 u from u(0) = g / w^2, u'(0) = -v0, so
  // u = R cos(w t + phi) with tan(phi) = v0 w / g. It leaves at u = g / w^2 again, rising, at
  // w t + phi = 2 pi - phi: the contact time is t_c = (2 / w) (pi - atan(v0 w / g)), and the
  // flight between take-off and touchdown lasts 2 v0 / g.
  // The start has vx = 1e-6 m/s, not 0: cos(pi/2) rounds to 6e-17, so the toe lands that far
  // ahead of the mass, and with no forward speed its braking turns vx negative (backward). A
  // leg at the vertical is unstable forward (vx grows ~2.4 times a hop), but from 1e-6 m/s the
  // mass moves 1.4e-5 m forward in four hops, which changes the vertical motion by
  // ~(1.4e-5 / l0)^2: the contact time agrees with the formula to ~1e-11 s.
  WalkSettings s;
  s.touchdown_angle = std::numbers::pi / 2.0;
  s.rules = Rules::flight;
  s.goal = {0, 4};
  const ModelParameters& p = s.model;
  const double apex = 1.2;
  const double vx0 = 1e-6;
  const double energy = p.mass * p.gravity * apex + 0.5 * p.mass * vx0 * vx0;
  Walker walker(s, energy, {apex, 0.0});
  Events events;
  REQUIRE(walker.run(events) == Status::ok);

  const double w = std::sqrt(p.stiffness / p.mass);
  const double v0 = std::sqrt(2.0 * p.gravity * (apex - p.leg_length));
  const double contact = 2.0 / w * (std::numbers::pi - std::atan(v0 * w / p.gravity));
  const std::vector<Events::Record> touchdowns = events.of(EventKind::touchdown);
  const std::vector<Events::Record> takeoffs = events.of(EventKind::takeoff);
  const std::vector<Events::Record> apexes = events.of(EventKind::apex);
  REQUIRE(touchdowns.size() == 4);
  REQUIRE(takeoffs.size() == 4); // the start's take-off at t = 0, then one a hop
  REQUIRE(apexes.size() == 4);
  for (const Events::Record& a : apexes) CHECK(std::fabs(a.event.state.y - apex) < 1e-9);
  for (std::size_t i = 0; i + 1 < touchdowns.size(); ++i) {
    INFO("hop " << i);
    const double t_c = takeoffs[i + 1].event.t - touchdowns[i].event.t;
    CHECK(std::fabs(t_c - contact) < 1e-9);
    const double flight = touchdowns[i + 1].event.t - takeoffs[i + 1].event.t;
    CHECK(std::fabs(flight - 2.0 * v0 / p.gravity) < 1e-9);
    CHECK(touchdowns[i].event.state.vy == Approx(-v0).epsilon(1e-9));
  }
}

TEST_CASE("Energy is conserved to 1e-9 across the flights of a running gait", "[numeric][flight]") {
  WalkSettings s = running_settings(); // the walker's dt, 5e-4 s
  s.goal = {6, 0};
  Walker walker(s, kRunningEnergy, {0.9, 0.0});
  Events events;
  REQUIRE(walker.run(events) == Status::ok);
  CHECK(events.of(EventKind::apex).size() == 6);
  CHECK(walker.max_energy_error() < 1e-9);
  for (const Events::Record& r : events.records) {
    INFO(event_kind_name(r.event.kind) << " at t = " << r.event.t);
    CHECK(std::fabs(r.energy - kRunningEnergy) < 1e-9 * kRunningEnergy);
  }
}

TEST_CASE("Take-off into flight and touchdown from flight lie on their guards", "[numeric][flight]") {
  WalkSettings s = running_settings();
  s.goal = {4, 0};
  Walker walker(s, kRunningEnergy, {0.9, 0.0});
  Events events;
  REQUIRE(walker.run(events) == Status::ok);
  const double l0 = s.model.leg_length;
  const std::vector<Events::Record> takeoffs = events.of(EventKind::takeoff);
  const std::vector<Events::Record> touchdowns = events.of(EventKind::touchdown);
  REQUIRE(takeoffs.size() == 4);
  REQUIRE(touchdowns.size() == 4);
  for (const Events::Record& r : takeoffs) {
    CHECK(r.phase == Phase::flight_before_apex);
    CHECK(std::fabs(r.lead_length - l0) < 1e-12); // the stance leg leaves at rest length
  }
  for (const Events::Record& r : touchdowns) {
    CHECK(r.phase == Phase::single_before_vlo);
    CHECK(std::fabs(r.event.state.y - l0 * std::sin(s.touchdown_angle)) < 1e-15);
    CHECK(std::fabs(r.lead_length - l0) < 1e-12); // the new leg lands at rest length
    CHECK(r.event.state.vy < 0.0);                // falling
  }
  for (const Events::Record& r : events.of(EventKind::apex)) CHECK(r.event.state.vy == 0.0);

  // Located to the step's precision: halving dt moves the take-off by RK4's error, not a step's.
  WalkSettings half = s;
  half.dt = 0.5 * s.dt;
  Walker fine(half, kRunningEnergy, {0.9, 0.0});
  Events fine_events;
  REQUIRE(fine.run(fine_events) == Status::ok);
  const std::vector<Events::Record> fine_takeoffs = fine_events.of(EventKind::takeoff);
  REQUIRE(fine_takeoffs.size() == takeoffs.size());
  for (std::size_t i = 0; i < takeoffs.size(); ++i) {
    CHECK(std::fabs(fine_takeoffs[i].event.t - takeoffs[i].event.t) < 1e-9);
  }
}

TEST_CASE("Where a stride changes from walking to running its next VLO is continuous in the start",
          "[numeric][flight][continuity]") {
  // At 1000 J and alpha = 1.15 a VLO at y0 = 0.94 runs (its stance leg unloads before the swing
  // leg lands) and one at 0.95 walks. Between them, where both happen at once, the stride
  // changes its contact sequence; the map stays continuous there.
  WalkSettings s;
  s.touchdown_angle = 1.15;
  s.rules = Rules::flight;
  const double energy = 1000.0;
  double running = 0.94;
  double walking = 0.95;
  REQUIRE(stride(s, energy, {running, 0.0}).gait() == Gait::running);
  REQUIRE(stride(s, energy, {walking, 0.0}).gait() == Gait::walking);
  while (walking - running > 1e-14) {
    const double mid = 0.5 * (running + walking);
    (stride(s, energy, {mid, 0.0}).gait() == Gait::running ? running : walking) = mid;
  }
  for (double d : {1e-9, 1e-7}) {
    INFO("starts " << d << " m either side of the change");
    const Stride a = stride(s, energy, {running - d, 0.0});
    const Stride b = stride(s, energy, {walking + d, 0.0});
    REQUIRE(a.gait() == Gait::running);
    REQUIRE(b.gait() == Gait::walking);
    CHECK(std::fabs(b.next.y - a.next.y) < 20.0 * d);
    CHECK(std::fabs(b.next.vy - a.next.vy) < 20.0 * d);
    CHECK(std::fabs(b.step_length - a.step_length) < 20.0 * d);
  }
}

TEST_CASE("The running gait at 5 m/s and alpha = 68 deg is a fixed point of the stride map",
          "[numeric][flight][fixed_points]") {
  // Seyfarth et al. (2002) find running self-stable near alpha = 68 deg at 5 m/s for
  // k = 20 kN/m, m = 80 kg, l0 = 1 m. The VLO map of a running gait has a zero eigenvalue: its
  // flight passes through the one-dimensional set of apexes.
  WalkSettings s = running_settings();
  s.dt = 1e-4; // the map's dt
  NewtonOptions differences;
  differences.jacobian = JacobianMethod::differences;
  const FixedPoint g = refine_fixed_point(s, kRunningEnergy, {0.9, 0.0}, differences);
  REQUIRE(g.converged);
  CHECK(g.gait == Gait::running);
  const Stride p = stride(s, kRunningEnergy, g.z);
  REQUIRE(p.status == Status::ok);
  CHECK(p.gait() == Gait::running);
  CHECK(std::fabs(p.next.y - g.z.y) < 1e-10);
  CHECK(std::fabs(p.next.vy - g.z.vy) < 1e-10);
  CHECK(std::fabs(g.z.vy) < 1e-9);                                 // symmetric
  CHECK(g.z.y < s.model.leg_length * std::sin(s.touchdown_angle)); // its VLO is below the touchdown height
  // Eigenvalues: one zero, the other inside the unit circle (-0.16114515 when this was written).
  const double small = std::min(std::abs(g.eig.values[0]), std::abs(g.eig.values[1]));
  const double large = std::max(std::abs(g.eig.values[0]), std::abs(g.eig.values[1]));
  CHECK(small < 1e-6);
  CHECK(std::fabs(g.jacobian.determinant()) < 1e-6);
  CHECK(large == Approx(0.16114515).margin(1e-6));
  CHECK(g.stable);
  // The variational Jacobian's Newton finds the same gait.
  const FixedPoint exact = refine_fixed_point(s, kRunningEnergy, {0.9, 0.0});
  REQUIRE(exact.converged);
  CHECK(std::fabs(exact.z.y - g.z.y) < 1e-10);
  CHECK((exact.jacobian - g.jacobian).cwiseAbs().maxCoeff() < 1e-6);
}

TEST_CASE("The variational Jacobian through take-off, flight and landing matches differences",
          "[numeric][flight][variational]") {
  // dP/dz and dP/dp for every parameter at running strides: the fixed point of 5 m/s and two
  // asymmetric starts beside it.
  WalkSettings s = running_settings();
  s.dt = 1e-4;
  ParameterSet all;
  all.set();
  for (const VloState z : {VloState{0.895651542, 0.0}, VloState{0.88, 0.05}, VloState{0.91, -0.1}}) {
    const StrideDerivatives exact = stride_derivatives(s, kRunningEnergy, z, all);
    const StrideDerivatives differences =
        stride_derivatives(s, kRunningEnergy, z, all, {JacobianMethod::differences, 1e-6});
    REQUIRE(exact.ok);
    REQUIRE(differences.ok);
    REQUIRE(exact.stride.gait() == Gait::running);
    INFO("z = (" << z.y << ", " << z.vy << "): variational\n"
                 << exact.dz << "\ndifferences\n"
                 << differences.dz);
    CHECK((exact.dz - differences.dz).cwiseAbs().maxCoeff() < 1e-6);
    for (Parameter p : kParameters) {
      INFO("d/d" << parameter_name(p));
      const Eigen::Vector2d a = exact.dp.col(index_of(p));
      const Eigen::Vector2d b = differences.dp.col(index_of(p));
      CHECK((a - b).cwiseAbs().maxCoeff() < 1e-6 * std::max(1.0, b.cwiseAbs().maxCoeff()));
    }
  }
}
