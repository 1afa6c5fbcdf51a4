// Results continuous in the start: the seed grid's first row of heights, y0 = l0 sin(alpha),
// where the touchdown guard starts at exactly zero, against starts 1e-9 m above it.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include <slipwalk/grid.hpp>
#include <slipwalk/walker.hpp>

using namespace slipwalk;

namespace {

struct Outcome {
  Status status;
  int steps;
  int strides;
  std::vector<VloState> vlos;
};

struct Vlos {
  std::vector<VloState>* out;
  void on_event(const Walker&, const Event& e) {
    if (e.kind == EventKind::vlo) out->push_back({e.state.y, e.state.vy});
  }
};

Outcome walk(const WalkSettings& settings, double energy, double y0) {
  Outcome o;
  Walker w(settings, energy, {y0, 0.0});
  Vlos observer{&o.vlos};
  o.status = w.run(observer);
  o.steps = w.steps();
  o.strides = w.strides();
  return o;
}

bool same_outcome(const Outcome& a, const Outcome& b) {
  return a.status == b.status && a.steps == b.steps && a.strides == b.strides &&
         a.vlos.size() == b.vlos.size();
}

/// The largest difference of the VLO heights and vertical velocities of two like outcomes.
double vlo_difference(const Outcome& a, const Outcome& b) {
  double largest = 0.0;
  for (std::size_t i = 0; i < a.vlos.size(); ++i) {
    largest =
        std::max({largest, std::fabs(a.vlos[i].y - b.vlos[i].y), std::fabs(a.vlos[i].vy - b.vlos[i].vy)});
  }
  return largest;
}

} // namespace

TEST_CASE("On the seed grid's touchdown level every start walks as the starts just above it",
          "[numeric][continuity]") {
  // The seed scan's stride runs: 2 strides at dt = 1 ms, from y0 = l0 sin(alpha) and from
  // y0 + eps. Where the mass rises at the start, the outcome is Lipschitz in y0: 1e-9 m above,
  // the VLOs agree to 1e-6. Where it sinks, a start eps above touches down after
  // t = sqrt(2 eps / |ay|) (the guard y - l0 sin(alpha) starts with zero slope), so the VLOs
  // differ by O(sqrt(eps)): continuous, with an infinite slope. There the test checks that
  // the difference falls as sqrt(eps) (100 times less from 1e-9 to 1e-13) and that 1e-15 m
  // above it is below 1e-6: the start on the level is the limit. Under the seed rules a start on
  // the level touches down at once whichever way the mass moves (their level test y <= l0
  // sin(alpha)), so where it rises the two differ by that rule, and only there.
  const Grid grid;
  for (Rules rules : {Rules::physical, Rules::seed}) {
    int walked = 0;
    int compared = 0;
    int seed_level = 0;
    for (int i = 0; i < grid.energy.count; ++i) {
      for (int j = 0; j < grid.alpha.count; ++j) {
        WalkSettings settings;
        settings.touchdown_angle = grid.alpha.value(j);
        settings.rules = rules;
        settings.dt = 1e-3;
        settings.goal = {2, 0};
        const ModelParameters& p = settings.model;
        const double energy = grid.energy.value(i);
        const double y0 = grid.y0(j, 0, p.leg_length);
        const bool sinking = p.stiffness / p.mass * (p.leg_length - y0) < p.gravity;
        const Outcome on = walk(settings, energy, y0);
        const Outcome above = walk(settings, energy, y0 + 1e-9);
        INFO("rules " << rules_name(rules) << ", E = " << energy << ", alpha_" << j
                      << (sinking ? ", sinking" : ", rising") << ": on the level " << status_name(on.status)
                      << " after " << on.steps << " steps, 1e-9 m above " << status_name(above.status)
                      << " after " << above.steps);
        walked += on.status == Status::ok;
        if (rules == Rules::seed && !sinking) {
          seed_level += !(same_outcome(on, above) && vlo_difference(on, above) < 1e-6);
          continue;
        }
        ++compared;
        REQUIRE(same_outcome(on, above));
        if (!sinking) {
          CHECK(vlo_difference(on, above) < 1e-6);
          continue;
        }
        const Outcome nearer = walk(settings, energy, y0 + 1e-13);
        const Outcome nearest = walk(settings, energy, y0 + 1e-15);
        REQUIRE(same_outcome(on, nearer));
        REQUIRE(same_outcome(on, nearest));
        const double far = vlo_difference(on, above);
        const double near = vlo_difference(on, nearer);
        INFO("VLO differences " << far << " at 1e-9 m, " << near << " at 1e-13 m");
        CHECK(near <= 0.02 * far + 1e-12);
        CHECK(vlo_difference(on, nearest) < 1e-6);
      }
    }
    INFO("rules " << rules_name(rules) << ": " << walked << " of the row walk 2 strides; " << compared
                  << " compared; " << seed_level << " differ by the seed's level test");
    CHECK(walked > 100);
    CHECK(compared >= (rules == Rules::physical ? grid.energy.count * grid.alpha.count : 100));
  }
}
