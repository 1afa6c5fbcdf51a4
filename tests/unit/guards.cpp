// The table of guards on its own: its shape, each guard's time derivatives against differences
// of its values along the flow, the side a guard at zero is judged to move to, and the lanes'
// reduced check of a step's end against the walker's.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <set>
#include <vector>

#include <slipwalk/detail/lanes.hpp>
#include <slipwalk/guards.hpp>
#include <slipwalk/rk4.hpp>

using namespace slipwalk;

TEST_CASE("Every phase a rule set reaches has one transition guard, and the cycle visits them all",
          "[guards]") {
  for (Rules rules : kRuleSets) {
    INFO("rules " << rules_name(rules));
    // The phases reached from the start's, by the transitions and the resets of the others.
    std::set<Phase> reached{Phase::single_after_vlo};
    for (std::size_t pass = 0; pass < kPhases.size(); ++pass) {
      for (const GuardRule& r : kGuardRules) {
        for (Phase p : std::set<Phase>(reached)) {
          if (active(r, p, rules) && r.event != EventKind::end) reached.insert(r.next);
        }
      }
    }
    std::set<Phase> next; // of the transitions and the other resets
    for (Phase p : reached) {
      int transitions = 0;
      for (const GuardRule& r : kGuardRules) {
        if (!active(r, p, rules) || r.event == EventKind::end) continue;
        next.insert(r.next);
        CHECK(r.next != p);
        transitions += r.transition;
      }
      CHECK(transitions == 1);
    }
    CHECK(next == reached); // the cycle visits every phase reached
    CHECK(reached.size() == (rules == Rules::flight ? kPhases.size() : kStancePhases));
  }
  for (std::size_t i = 0; i < kGuardRules.size(); ++i) {
    CHECK(static_cast<std::size_t>(kGuardRules[i].guard) == i); // rule_of indexes by value
    // A row either ends the run with a status or resets and goes on.
    CHECK(((kGuardRules[i].event == EventKind::end) == (kGuardRules[i].status != Status::running)));
    CHECK((!kGuardRules[i].transition || kGuardRules[i].event != EventKind::end)); // transitions reset
  }
  CHECK(!active(rule_of(Guard::flight), Phase::single_after_vlo, Rules::seed));
  CHECK(active(rule_of(Guard::flight), Phase::single_after_vlo, Rules::physical));
  // Under the flight rules a single stance leg that unloads takes off, and above l0 is no failure.
  CHECK(!active(rule_of(Guard::flight), Phase::single_after_vlo, Rules::flight));
  CHECK(active(rule_of(Guard::liftoff), Phase::single_after_vlo, Rules::flight));
  CHECK(active(rule_of(Guard::lead_unloads), Phase::double_support, Rules::flight));
  for (Phase p : kPhases) CHECK(!active(rule_of(Guard::jumped), p, Rules::flight));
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
    // See guard_rates: backward's second derivative is not needed, and apex's is that of flight,
    // where it is active (ay constant), not of this stance flow.
    if (r.guard != Guard::backward && r.guard != Guard::apex) {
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

TEST_CASE("The lanes' step check fires and arms exactly where the walker's does", "[guards][lockstep]") {
  // step_end_fires (the lockstep lanes') against check_step_end (the walker's) at step ends in
  // every phase, under every rule set, armed or not, with each guard's value on either side of
  // zero, at zero, and NaN; in one walker and in a pack of kLanes lanes (lane by lane).
  const ModelConstants<> c = model_constants(ModelParameters{});
  const double l0 = c.rest_length;
  std::vector<State<>> ends;
  std::vector<Evaluation<>> evaluations;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // x against the leading toe at 0.3 (vlo, vlo_in_double_support), y against the touchdown
  // height 0.9 and 0 and l0 (touchdown, fell, jumped), vx (backward), leg lengths against l0
  // (takeoff, flight).
  const std::vector<double> xs{0.2, 0.3, 0.4, nan};
  const std::vector<double> ys{0.95, 0.9, 0.85, -0.1, 0.0, 1.0, 1.1, nan};
  const std::vector<double> vxs{1.0, 0.0, -1.0, nan};
  const std::vector<double> lengths{0.9, l0, 1.1, nan};
  for (double x : xs) {
    for (double y : ys) {
      for (double vx : vxs) {
        for (double lead : lengths) {
          for (double trail : lengths) {
            ends.push_back({x, y, vx, -0.2});
            evaluations.push_back({{vx, -0.2, 0.0, 0.0}, lead, trail});
          }
        }
      }
    }
  }
  const auto mode_in = [&](Phase p) {
    return Mode<>{{0.3, -0.4, p == Phase::double_support},
                  p == Phase::single_before_vlo,
                  p == Phase::single_after_vlo,
                  0.9,
                  800.0,
                  0.0,
                  c};
  };
  using Pack = detail::Lanes<kLanes>::Pack;
  using Mask = detail::Lanes<kLanes>::Mask;
  const auto pack = [](auto&& of_lane) {
    Pack p{};
    for (int i = 0; i < kLanes; ++i) detail::set_lane(p, i, of_lane(i));
    return p;
  };
  const auto mask = [](auto&& of_lane) {
    Mask m{};
    for (int i = 0; i < kLanes; ++i) detail::set_lane(m, i, of_lane(i));
    return m;
  };
  int fired = 0;
  int cases = 0;
  for (Rules rules : kRuleSets) {
    for (Phase p : kPhases) {
      if (in_flight(p)) continue; // never stepped: no lane holds a walker in flight
      for (bool armed : {false, true}) {
        const Mode<> mode = mode_in(p);
        // Near the timeout for some: t + dt - last VLO against max_stride_time.
        const auto flow_at = [&](std::size_t n) {
          return Flow<>{n % 3 == 0 ? 5.0 : 1.0, ends[n], evaluations[n].derivative, armed, 0.0};
        };
        for (std::size_t n = 0; n < ends.size(); ++n) {
          const Flow<> flow = flow_at(n);
          const StepCheck<bool> walker =
              check_step_end(flow, mode, ends[n], evaluations[n], rules, 1e-4, 5.0);
          const StepFires<bool> lanes = step_end_fires(flow, mode, ends[n], evaluations[n], rules, 1e-4, 5.0);
          INFO("phase " << static_cast<int>(p) << ", rules " << static_cast<int>(rules) << ", armed " << armed
                        << ", end " << n);
          CHECK(lanes.any == walker.any);
          CHECK(lanes.armed == walker.armed);
          CHECK(lanes.timeout == walker.timeout);
          fired += walker.any;
          ++cases;
        }
        // The same ends, kLanes at a time, as lanes of one pack (the mode's lanes alike).
        const Mode<Pack, Mask> modes{{Pack(0.3), Pack(-0.4), Mask(p == Phase::double_support)},
                                     Mask(p == Phase::single_before_vlo),
                                     Mask(p == Phase::single_after_vlo),
                                     Pack(0.9),
                                     Pack(800.0),
                                     Pack(0.0),
                                     {Pack(c.mass), Pack(c.rest_length), Pack(c.stiffness),
                                      Pack(c.stiffness_per_mass), Pack(c.gravity)}};
        for (std::size_t first = 0; first + kLanes <= ends.size(); first += kLanes) {
          const auto at = [&](auto field) { return pack([&](int i) { return field(first + i); }); };
          const State<Pack> end{
              at([&](std::size_t n) { return ends[n].x; }), at([&](std::size_t n) { return ends[n].y; }),
              at([&](std::size_t n) { return ends[n].vx; }), at([&](std::size_t n) { return ends[n].vy; })};
          const Evaluation<Pack> e{end, at([&](std::size_t n) { return evaluations[n].lead_length; }),
                                   at([&](std::size_t n) { return evaluations[n].trail_length; })};
          const Flow<Pack, Mask> flow{at([&](std::size_t n) { return flow_at(n).t; }), end, end,
                                      mask([&](int) { return armed; }), Pack(0.0)};
          const StepFires<Mask> lanes = step_end_fires(flow, modes, end, e, rules, 1e-4, 5.0);
          for (int i = 0; i < kLanes; ++i) {
            const std::size_t n = first + static_cast<std::size_t>(i);
            const StepCheck<bool> walker =
                check_step_end(flow_at(n), mode, ends[n], evaluations[n], rules, 1e-4, 5.0);
            INFO("lane " << i << " of end " << n);
            CHECK(detail::lane(lanes.any, i) == walker.any);
            CHECK(detail::lane(lanes.armed, i) == walker.armed);
            CHECK(detail::lane(lanes.timeout, i) == walker.timeout);
          }
        }
      }
    }
  }
  // Both outcomes occur: the cases test something.
  CHECK(fired > 0);
  CHECK(fired < cases);
}
