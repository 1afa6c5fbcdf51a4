// The table of guards on its own: its shape, each guard's time derivatives against differences
// of its values along the flow, and the side a guard at zero is judged to move to.
#include <catch2/catch.hpp>

#include <cmath>
#include <set>

#include <slipwalk/guards.hpp>
#include <slipwalk/rk4.hpp>

using namespace slipwalk;

TEST_CASE("Every phase has one transition guard under either rule set", "[guards]") {
  for (Rules rules : {Rules::physical, Rules::seed}) {
    std::set<Phase> next;
    for (Phase p : kPhases) {
      int transitions = 0;
      for (const GuardRule& r : kGuardRules) {
        if (!active(r, p, rules) || !r.transition) continue;
        ++transitions;
        next.insert(r.next);
        CHECK(r.next != p);
      }
      CHECK(transitions == 1);
    }
    CHECK(next.size() == kPhases.size()); // the cycle visits every phase
  }
  for (std::size_t i = 0; i < kGuardRules.size(); ++i) {
    CHECK(static_cast<std::size_t>(kGuardRules[i].guard) == i); // rule_of indexes by value
    CHECK((kGuardRules[i].transition == (kGuardRules[i].status == Status::running)));
  }
  CHECK(!active(rule_of(Guard::flight), Phase::single_after_vlo, Rules::seed));
  CHECK(active(rule_of(Guard::flight), Phase::single_after_vlo, Rules::physical));
}

TEST_CASE("Each guard's time derivatives are those of its value along the flow", "[guards]") {
  // A state in double support with both legs compressed and the mass moving: every guard is
  // smooth there. The flow is integrated by RK4 with a step h small enough that its error
  // (h^5) is far below the differences' own (h^2).
  const ModelConstants<> c = model_constants(ModelParameters{});
  const Mode<> mode{{0.35, -0.4, true}, false, false, 0.93, 800.0, 0.0, c};
  const Clipping clip{false, false};
  const State<> s{0.0, 0.92, 1.1, -0.15};
  const auto f = [&](const State<>& x) { return evaluate(x, mode.contacts, c, clip).derivative; };
  const auto along = [&](Guard g, double t) {
    const State<> x = t == 0.0 ? s : rk4_step(f, s, f(s), t);
    return guard_value(g, x, evaluate(x, mode.contacts, c, clip), mode);
  };
  const double h = 1e-4;
  for (const GuardRule& r : kGuardRules) {
    const GuardRates rates = guard_rates(r.guard, s, evaluate(s, mode.contacts, c, clip), mode);
    const double g_minus = along(r.guard, -h);
    const double g_zero = along(r.guard, 0.0);
    const double g_plus = along(r.guard, h);
    INFO(r.name << ": dg/dt " << rates.first << ", d2g/dt2 " << rates.second);
    CHECK(rates.first == Approx((g_plus - g_minus) / (2.0 * h)).epsilon(1e-6).margin(1e-9));
    if (r.guard != Guard::backward) { // see guard_rates: its second derivative is not needed
      CHECK(rates.second == Approx((g_plus - 2.0 * g_zero + g_minus) / (h * h)).epsilon(1e-4).margin(1e-5));
    }
  }
}

TEST_CASE("A guard at zero moves to the side of its first non-zero derivative", "[guards]") {
  CHECK(zero_guard_direction({-1.0, 5.0}) == -1);
  CHECK(zero_guard_direction({2.0, -5.0}) == 1);
  CHECK(zero_guard_direction({0.0, -3.0}) == -1);
  CHECK(zero_guard_direction({0.0, 3.0}) == 1);
  CHECK(zero_guard_direction({0.0, 0.0}) == 0);
}
