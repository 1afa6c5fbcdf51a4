// The lockstep batch on its own: walkers that enter their lanes in different phases and with
// different models end exactly as they do alone, with their tangents where they carry one, at
// one lane, at 4 and 8 and at the build's lane count.
#include <catch2/catch.hpp>

#include <cstring>
#include <optional>
#include <set>
#include <type_traits>
#include <vector>

#include <slipwalk/grid.hpp>
#include <slipwalk/lockstep.hpp>
#include <slipwalk/variational.hpp>

using namespace slipwalk;

namespace {

struct Vlos {
  std::vector<Event> events;
  template <class W>
  void on_event(const W&, const Event& e) {
    events.push_back(e);
  }
};

template <class W>
struct Job {
  W walker;
  Vlos observer;
  int index;
};

/// The walker with a tangent in two parameters, so that the parameters' terms run in the lanes.
using TangentWalker = BasicWalker<Sensitivity<2>>;

template <class W>
W make_walker(const WalkSettings& s, double energy, VloState z) {
  if constexpr (std::is_same_v<W, Walker>) {
    return Walker(s, energy, z);
  } else {
    return W(s, energy, z, Sensitivity<2>({Parameter::stiffness, Parameter::alpha}));
  }
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool same_state(const State<>& a, const State<>& b) {
  return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.vx, b.vx) && same_bits(a.vy, b.vy);
}

/// Nine walkers near the stable gait at E = 807 J, alpha_17 of the seed grid, each with its own
/// stiffness and energy, advanced alone by 35 i RK4 steps: the lanes receive them in single
/// support before and after the VLO and in double support. `running`: near the running gait of
/// the flight rules at 1784.8 J, k = 20 kN/m, alpha = 1.18682, received in stance and in flight
/// (the odd ones stopped before or after an apex).
template <class W>
std::vector<Job<W>> walkers_in_every_phase(std::set<Phase>& phases, bool running) {
  const Grid grid;
  std::vector<Job<W>> jobs;
  for (int i = 0; i < 9; ++i) {
    WalkSettings s;
    s.model.stiffness = (running ? 19600.0 : 13600.0) + 100.0 * i;
    s.touchdown_angle = running ? 1.18682 : grid.alpha.value(17);
    s.rules = running ? Rules::flight : Rules::physical;
    s.dt = 1e-3;
    s.goal = {0, 6};
    const double energy = (running ? 1784.8 : 807.0) + 0.25 * i;
    jobs.push_back({make_walker<W>(s, energy, {running ? 0.9 : 0.968, 0.0}), {}, i});
    Job<W>& job = jobs.back();
    for (int k = 0; k < 35 * i && job.walker.status() == Status::running; ++k) job.walker.step(job.observer);
    // A flight is one step or two (to the apex, then to the landing): some are stopped in it.
    const Phase in_flight = i % 4 == 1 ? Phase::flight_before_apex : Phase::flight_after_apex;
    while (running && i % 2 == 1 && job.walker.phase() != in_flight &&
           job.walker.status() == Status::running) {
      job.walker.step(job.observer);
    }
    phases.insert(job.walker.phase());
  }
  return jobs;
}

template <int L, class W = Walker>
void check_lockstep_matches_single_runs(bool running = false) {
  std::set<Phase> phases;
  std::vector<Job<W>> batch = walkers_in_every_phase<W>(phases, running);
  if (running) {
    CHECK(phases.count(Phase::flight_before_apex) == 1);
    CHECK(phases.count(Phase::flight_after_apex) == 1);
    CHECK(phases.count(Phase::single_before_vlo) + phases.count(Phase::single_after_vlo) > 0);
  } else {
    REQUIRE(phases.size() == kStancePhases); // every phase the lanes step
  }
  std::vector<Job<W>> alone = batch;
  for (Job<W>& job : alone) job.walker.run(job.observer);

  std::size_t next = 0;
  std::vector<std::optional<Job<W>>> done(batch.size());
  Lockstep<L, Job<W>>::run(
      [&](std::optional<Job<W>>& job) {
        if (next == batch.size()) return false;
        job.emplace(batch[next++]);
        return true;
      },
      [&](Job<W>& job) { done[job.index] = job; });
  int ok = 0;
  for (std::size_t i = 0; i < alone.size(); ++i) {
    INFO("walker " << i << ", " << L << " lanes");
    REQUIRE(done[i]);
    const W& a = alone[i].walker;
    const W& b = done[i]->walker;
    CHECK(a.status() == b.status());
    CHECK(same_bits(a.time(), b.time()));
    CHECK(same_state(a.state(), b.state()));
    CHECK(a.steps() == b.steps());
    CHECK(a.strides() == b.strides());
    CHECK(same_bits(a.max_energy_error(), b.max_energy_error()));
    CHECK(a.integration_steps() == b.integration_steps());
    if constexpr (!std::is_same_v<W, Walker>) {
      const auto ta = a.tangent().state();
      const auto tb = b.tangent().state();
      for (int r = 0; r < ta.rows(); ++r) {
        for (int c = 0; c < ta.cols(); ++c) CHECK(same_bits(ta(r, c), tb(r, c)));
      }
      CHECK(ta.cwiseAbs().maxCoeff() > 0.0);
    }
    const std::vector<Event>& ea = alone[i].observer.events;
    const std::vector<Event>& eb = done[i]->observer.events;
    REQUIRE(ea.size() == eb.size());
    for (std::size_t k = 0; k < ea.size(); ++k) {
      CHECK(ea[k].kind == eb[k].kind);
      CHECK(same_bits(ea[k].t, eb[k].t));
      CHECK(same_state(ea[k].state, eb[k].state));
    }
    ok += a.status() == Status::ok;
  }
  CHECK(ok == 9); // each walked its six steps
}

} // namespace

TEST_CASE("Walkers entering the lanes in every phase, each with its own model, end as alone", "[lockstep]") {
  // 1 lane; with SIMD packs 4 and 8, each native or emulated depending on the machine, and the
  // scan's kLanes.
  check_lockstep_matches_single_runs<1>();
#if SLIPWALK_SIMD
  check_lockstep_matches_single_runs<4>();
  check_lockstep_matches_single_runs<8>();
  if constexpr (kLanes != 4 && kLanes != 8) check_lockstep_matches_single_runs<kLanes>();
#endif
}

TEST_CASE("Running walkers entering the lanes in stance and in flight end as alone", "[lockstep][flight]") {
  // A walker in flight flies on its own and re-enters its lane where it lands.
  check_lockstep_matches_single_runs<1>(true);
  check_lockstep_matches_single_runs<1, TangentWalker>(true);
#if SLIPWALK_SIMD
  check_lockstep_matches_single_runs<4>(true);
  check_lockstep_matches_single_runs<4, TangentWalker>(true);
  if constexpr (kLanes != 4) check_lockstep_matches_single_runs<kLanes>(true);
#endif
}

TEST_CASE("Walkers with a tangent in the lanes end with the tangent they have alone",
          "[lockstep][variational]") {
  check_lockstep_matches_single_runs<1, TangentWalker>();
#if SLIPWALK_SIMD
  check_lockstep_matches_single_runs<4, TangentWalker>();
  check_lockstep_matches_single_runs<8, TangentWalker>();
  if constexpr (kLanes != 4 && kLanes != 8) check_lockstep_matches_single_runs<kLanes, TangentWalker>();
#endif
}
