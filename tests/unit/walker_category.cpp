// The walker factory's category decides the execution path: a factory that derives from
// Rk4Walkers keeps the lockstep lanes (its own call is never made, and the results are the
// walker's bit for bit), one without a category runs its walkers one at a time by its own call,
// with the same results.
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <vector>

#include <slipwalk/scan.hpp>
#include <slipwalk/stride_map.hpp>

using namespace slipwalk;

namespace {

/// Counts the walkers it makes, and says it makes plain RK4 walkers (the inherited category).
struct CountedRk4Walkers : Rk4Walkers {
  std::atomic<int>* made;
  Walker operator()(const WalkSettings& s, double energy, VloState start) const {
    ++*made;
    return Walker(s, energy, start);
  }
};

/// The same walkers, and no category: they may be anything, so they run as themselves.
struct CountedWalkers {
  std::atomic<int>* made;
  Walker operator()(const WalkSettings& s, double energy, VloState start) const {
    ++*made;
    return Walker(s, energy, start);
  }
};

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

/// A few configurations around the seed scan's stable gaits, which walk both strides and the
/// survival test, and some that fail.
ScanSpec small_scan() {
  ScanSpec spec;
  spec.grid.energy = {805.0, 815.0, 2};
  spec.grid.alpha = {1.15, 1.25, 3};
  spec.grid.y0_fraction = {0.0, 1.0, 4};
  return spec;
}

} // namespace

TEST_CASE("The lockstep category is a capability: inherited, seen through references", "[walker_category]") {
  STATIC_REQUIRE(supports_lockstep<Rk4Walkers>);
  STATIC_REQUIRE(supports_lockstep<const Rk4Walkers&>);
  STATIC_REQUIRE(supports_lockstep<CountedRk4Walkers>);
  STATIC_REQUIRE_FALSE(supports_lockstep<CountedWalkers>);
}

TEST_CASE("A scan takes the lanes for a lockstep factory and the factory's walkers otherwise",
          "[walker_category]") {
  const ScanSpec spec = small_scan();
  const std::int64_t n = spec.grid.size();
  ScanResults reference(spec);
  for (std::int64_t i = 0; i < n; ++i) run_configuration(spec, i, reference);
  REQUIRE(std::count(reference.status.begin(), reference.status.end(), Status::ok) > 0);
  REQUIRE(std::count(reference.status.begin(), reference.status.end(), Status::ok) < n);

  std::atomic<int> made{0};
  ScanResults lanes(spec);
  REQUIRE(run_scan(spec, 0, n, lanes, {1, {}}, CountedRk4Walkers{{}, &made}));
  CHECK(made == 0);
  ScanResults alone(spec);
  REQUIRE(run_scan(spec, 0, n, alone, {1, {}}, CountedWalkers{&made}));
  CHECK(made >= n);
  for (const ScanResults* r : {&lanes, &alone}) {
    CHECK(r->status == reference.status);
    CHECK(r->steps_survived == reference.steps_survived);
    CHECK(r->integration_steps == reference.integration_steps);
    CHECK(same_bits(r->y_vlo, reference.y_vlo));
    CHECK(same_bits(r->vy_vlo, reference.vy_vlo));
    CHECK(same_bits(r->step_length, reference.step_length));
  }
}

TEST_CASE("A stride and Newton take the lanes for a lockstep factory", "[walker_category]") {
  WalkSettings settings;
  settings.touchdown_angle = 1.068;
  settings.dt = 1e-4;
  const double energy = 839.0;
  const VloState z{0.994, 0.0}; // near the gait at 0.9944 m
  std::atomic<int> made{0};
  const Stride lanes = stride(settings, energy, z, CountedRk4Walkers{{}, &made});
  CHECK(made == 0);
  const Stride alone = stride(settings, energy, z, CountedWalkers{&made});
  CHECK(made == 1);
  REQUIRE(lanes.status == Status::ok);
  CHECK(alone.status == Status::ok);
  CHECK(std::memcmp(&lanes.next, &alone.next, sizeof lanes.next) == 0);

  // Newton's variational Jacobian needs the lanes: a wrapped factory keeps it.
  STATIC_REQUIRE(variational_newton<CountedRk4Walkers>(NewtonOptions{}));
  STATIC_REQUIRE_FALSE(variational_newton<CountedWalkers>(NewtonOptions{}));
  const FixedPoint wrapped = refine_fixed_point(settings, energy, z, {}, CountedRk4Walkers{{}, &made});
  const FixedPoint plain = refine_fixed_point(settings, energy, z, {});
  CHECK(made == 1);
  REQUIRE(plain.converged);
  CHECK(wrapped.converged);
  CHECK(std::memcmp(&wrapped.z, &plain.z, sizeof plain.z) == 0);
}
