// Energy: conserved along each phase to RK4 accuracy, and across touchdown and take-off.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include <slipwalk/walker.hpp>

using namespace slipwalk;

namespace {

// The seed's stable example gait: E = 839 J, alpha = 1.068, y0 = 0.995.
WalkSettings stable_example(double dt, int steps) {
  WalkSettings s;
  s.touchdown_angle = 1.068;
  s.dt = dt;
  s.goal.steps = steps;
  return s;
}

struct TransitionEnergies {
  const ModelParameters* p;
  std::vector<double> touchdown_leg_excess; ///< |l_new - l0| at each touchdown [m]
  std::vector<double> takeoff_leg_excess;   ///< |l_trail - l0| at each take-off [m]
  std::vector<double> jump;                 ///< |E after - E before| / E at each transition
  std::vector<double> touchdown_gain;       ///< E after - E before at each touchdown [J]

  void on_event(const Walker& w, const Event& e) {
    const State<>& s = e.state;
    const auto length = [&](double toe) { return std::hypot(s.x - toe, s.y); };
    const double after = w.energy(); // with the contacts after the reset
    if (e.kind == EventKind::touchdown) {
      // Before the reset only the old stance leg (now trailing) was in contact.
      const double before = mechanical_energy(*p, s) + spring_energy(*p, length(w.trail_toe()));
      touchdown_leg_excess.push_back(std::fabs(length(w.lead_toe()) - p->leg_length));
      jump.push_back(std::fabs(after - before) / before);
      touchdown_gain.push_back(after - before);
    } else if (e.kind == EventKind::takeoff) {
      const double before = after + spring_energy(*p, length(e.toe));
      takeoff_leg_excess.push_back(std::fabs(length(e.toe) - p->leg_length));
      jump.push_back(std::fabs(after - before) / before);
    }
  }
};

} // namespace

TEST_CASE("Touchdown places a leg of length l0 and take-off releases one: no energy jumps",
          "[numeric][energy]") {
  const WalkSettings settings = stable_example(1e-3, 10);
  Walker walker(settings, 839.0, {0.995, 0.0});
  TransitionEnergies observer{&settings.model, {}, {}, {}, {}};
  REQUIRE(walker.run(observer) == Status::ok);
  REQUIRE(observer.touchdown_leg_excess.size() == 10);
  REQUIRE(observer.takeoff_leg_excess.size() == 9);
  for (double excess : observer.touchdown_leg_excess) CHECK(excess < 1e-10);
  for (double excess : observer.takeoff_leg_excess) CHECK(excess < 1e-10);
  for (double jump : observer.jump) CHECK(jump < 1e-14);
}

TEST_CASE("Energy is conserved over ten steps and its error falls as dt^4", "[numeric][energy]") {
  std::vector<double> errors;
  for (double dt : {2e-3, 1e-3, 5e-4}) {
    Walker walker(stable_example(dt, 10), 839.0, {0.995, 0.0});
    REQUIRE(walker.run() == Status::ok);
    errors.push_back(walker.max_energy_error());
  }
  INFO("largest relative energy errors at dt = 2, 1, 0.5 ms: " << errors[0] << ", " << errors[1] << ", "
                                                               << errors[2]);
  CHECK(errors[1] < 1e-9);
  CHECK(std::log2(errors[0] / errors[1]) > 3.5);
  CHECK(std::log2(errors[1] / errors[2]) > 3.5);
}

TEST_CASE("Unlocated touchdown places a compressed leg and the walker gains energy", "[numeric][energy]") {
  // The seed's way: events taken at the end of the first step past their guard. Each touchdown
  // then adds the new leg's spring energy k (l0 - l)^2 / 2 > 0, which is the seed's energy gain.
  WalkSettings settings = stable_example(1e-3, 10);
  settings.locate_events = false;
  Walker walker(settings, 839.0, {0.995, 0.0});
  TransitionEnergies observer{&settings.model, {}, {}, {}, {}};
  REQUIRE(walker.run(observer) == Status::ok);
  REQUIRE(observer.touchdown_leg_excess.size() == 10);
  for (std::size_t i = 0; i < observer.touchdown_gain.size(); ++i) {
    const double l = settings.model.leg_length - observer.touchdown_leg_excess[i]; // compressed
    const double spring = spring_energy(settings.model, l);
    CHECK(observer.touchdown_leg_excess[i] > 1e-6);
    CHECK(observer.touchdown_gain[i] == Approx(spring).epsilon(1e-6));
  }
  const double gain = (walker.energy() - 839.0) / 839.0;
  INFO("relative energy change over ten steps, unlocated: " << gain);
  CHECK(gain > 1e-6); // a gain, four orders above the located error (< 1e-9, above)
}
