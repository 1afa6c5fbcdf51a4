// The model's equations against values worked out by hand: a leg's pull, the right-hand side in
// single and double support, clipping, the energy and the ground reaction force.
#include <catch2/catch.hpp>

#include <cmath>

#include <slipwalk/model.hpp>

using namespace slipwalk;

namespace {

// A leg from the toe at x = 0 to the mass at (0.3, 0.9): l = sqrt(0.9) = 0.9486833 m,
// compressed by 0.0513167 m, so with k = 14000 N/m it pushes with 718.43383 N along
// (0.3, 0.9) / l = (0.3162278, 0.9486833); on m = 80 kg that is (2.839859, 8.519577) m/s^2.
const ModelParameters kModel; // 80 kg, 1 m, 14000 N/m, 9.81 m/s^2
const State<> kState{0.3, 0.9, 1.2, -0.1};

} // namespace

TEST_CASE("A leg's pull is k (l0 - l) / m along the leg", "[model]") {
  const LegPull<double> pull = leg_pull(kState, 0.0, model_constants(kModel), true);
  CHECK(pull.length == Approx(0.9486833).epsilon(1e-7));
  CHECK(pull.ax == Approx(718.43383 / 80.0 * 0.3162278).epsilon(1e-6));
  CHECK(pull.ay == Approx(718.43383 / 80.0 * 0.9486833).epsilon(1e-6));
  // A stretched leg: clipped it pulls not at all, unclipped the spring law goes on (it pulls).
  const State<> far{0.3, 1.0, 0.0, 0.0};
  CHECK(leg_pull(far, 0.0, model_constants(kModel), true).ay == 0.0);
  CHECK(leg_pull(far, 0.0, model_constants(kModel), false).ay < 0.0);
}

TEST_CASE("The right-hand side sums the legs in contact and gravity", "[model]") {
  const ModelConstants<> c = model_constants(kModel);
  const Clipping clip{true, true};
  const Evaluation<> single = evaluate(kState, Contacts<>{0.0, -0.5, false}, c, clip);
  CHECK(single.derivative.x == kState.vx);
  CHECK(single.derivative.y == kState.vy);
  CHECK(single.derivative.vx == Approx(2.839859).epsilon(1e-6));
  CHECK(single.derivative.vy == Approx(8.519577 - 9.81).epsilon(1e-6));
  // A second leg from x = 0.9 mirrors the first: horizontal pulls cancel, vertical ones add.
  const Evaluation<> both = evaluate(kState, Contacts<>{0.6, 0.0, true}, c, clip);
  CHECK(both.derivative.vx == Approx(0.0).margin(1e-12));
  CHECK(both.derivative.vy == Approx(2.0 * 8.519577 - 9.81).epsilon(1e-6));
  CHECK(both.trail_length == Approx(both.lead_length).epsilon(1e-15));
}

TEST_CASE("The energy is kinetic, gravitational and the compressed springs' only", "[model]") {
  const ModelConstants<> c = model_constants(kModel);
  const Evaluation<> e = evaluate(kState, Contacts<>{0.0, 0.0, false}, c, Clipping{true, true});
  // 80 (1.2^2 + 0.1^2) / 2 = 58 J; 80 9.81 0.9 = 706.32 J; 14000 0.0513167^2 / 2 = 18.43383 J.
  CHECK(total_energy(kState, e, false, c) == Approx(58.0 + 706.32 + 18.43383).epsilon(1e-7));
  CHECK(spring_energy(kModel, 1.2) == 0.0);
  CHECK(vlo_potential(kModel, 0.95) == Approx(80 * 9.81 * 0.95 + 0.5 * 14000 * 0.05 * 0.05).epsilon(1e-12));
  CHECK(vlo_horizontal_speed_squared(kModel, 800.0, 0.95, 0.2) ==
        Approx(2.0 * (800.0 - vlo_potential(kModel, 0.95)) / 80.0 - 0.04).epsilon(1e-12));
}

TEST_CASE("The ground pushes along the leg, braking ahead of the mass and propelling behind it", "[model]") {
  const GroundForce behind = ground_reaction(kModel, kState, 0.0);
  CHECK(behind.horizontal == Approx(718.43383 * 0.3162278).epsilon(1e-6));
  CHECK(behind.vertical == Approx(718.43383 * 0.9486833).epsilon(1e-6));
  const GroundForce ahead = ground_reaction(kModel, kState, 0.6);
  CHECK(ahead.horizontal == Approx(-behind.horizontal).epsilon(1e-12));
  CHECK(ground_reaction(kModel, {0.0, 1.1, 0.0, 0.0}, 0.0).vertical == 0.0);
}
